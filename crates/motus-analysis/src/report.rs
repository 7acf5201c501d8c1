//! The text and JSON forms of an [`Analysis`].
//!
//! JSON: `{"equilibria": [{"values": {"<coord>": "<expr or number>"}, "class": "<class>"|null,
//! "condition": "<condition>"|null, "alpha": "<expr>"|null, "beta": "<expr>"|null,
//! "eigenvalues": [[re, im], …], "frequency": "<expr>"|null, "stiffness": [["<expr>", …], …],
//! "damping": [[…], …], "class_notes": ["…", …]}], "closed_form": {"<coord>":
//! "<expr in t>"}|null, "named": {"solutions": {"<coord>": "<expr in t and the names>"},
//! "where": [{"name": "<name>", "value": "<expr>", "about": "<what it is>"}, …]}|null,
//! "closed_form_details": {"characteristic_roots": [{"re", "im", "multiplicity"}], "when":
//! "<condition>"|null, "with": [{"name", "value"}]} (only with a closed form), "response":
//! {…, "real_natural_frequency", "names": {the text's names of each quantity}}|null}`. `named` is the closed form in the chapter's named quantities
//! (`where` in order: each value uses the parameters, the initial values and earlier names);
//! the response's `steady_state_named` is `H*sin(Omega*t - lambda)` in the same names. An equilibrium's `condition` joins its
//! existence condition and the signs its class rests on; `otherwise`: `[class, condition]` on
//! the other side of the one sign taken at the values, or null; `frequency` lists several
//! frequencies separated by `, `. `first_integral` (one autonomous coordinate, (6.98c)):
//! `{"coordinate", "factor": q, "p", "v_squared", "turning_points": [a, b]|null,
//! "period": tau|null, "no_period": "<why>"|null}|null`; `no_first_integral`: why there is
//! none, present only when asked for (`--period`). `separable_integral` (only when (6.98a)
//! does not apply and `x'' = f(x)*g(x')` does): `{"coordinate", "f", "g", "h": H, "phi": Phi,
//! "constant": C, "turning_points", "period", "no_period"}` of `H(x') = Phi(x) + C`. `notes` (last): the report's notes, as the
//! text prints them (a "not analysed: …" reason among them). An equilibrium also has
//! `exists_if` (when it has a condition of existence) and `alpha_beta_names` (with `alpha`):
//! everything the text prints is in the JSON (tests/analyze_json.rs walks the text).

use std::collections::BTreeMap;
use std::fmt::Write;

use serde::ser::{Serialize, Serializer};

use crate::equilibria::format_number;
use crate::{Analysis, Class, Condition, Equilibrium};

#[derive(serde::Serialize)]
struct JsonEquilibrium {
    values: BTreeMap<String, String>,
    class: Option<&'static str>,
    condition: Option<String>,
    alpha: Option<String>,
    beta: Option<String>,
    eigenvalues: Vec<[f64; 2]>,
    frequency: Option<String>,
    /// Where the frequencies are real, when decided at the values.
    frequency_condition: Option<String>,
    /// The class on the other side of the one sign taken at the values, and when.
    otherwise: Option<[String; 2]>,
    /// The linearisation `χ'' = D χ' + K χ` there: `K = d(q'')/dq`, `D = d(q'')/dq'` by rows
    /// (in the mass-matrix form `M(q_E)^-1` times `f`'s), as the text prints them.
    stiffness: Vec<Vec<String>>,
    damping: Vec<Vec<String>>,
    /// The notes the text prints under the equilibrium (how the class was decided).
    class_notes: Vec<String>,
    /// When it exists (also joined into `condition`), as the text's `exists if:`.
    #[serde(skip_serializing_if = "Option::is_none")]
    exists_if: Option<String>,
    /// The names the text gives `alpha`, `beta` (`alpha_1` when the model has an `alpha`).
    #[serde(skip_serializing_if = "Option::is_none")]
    alpha_beta_names: Option<[String; 2]>,
}

/// A characteristic root `re + im*i` and its multiplicity.
#[derive(serde::Serialize)]
struct JsonRoot {
    re: String,
    im: String,
    multiplicity: usize,
}

/// A parameter eliminated on a boundary case (`with: c = 2*sqrt(k_s*m)`).
#[derive(serde::Serialize)]
struct JsonSubstitution {
    name: String,
    value: String,
}

/// What the text prints under the closed form: its characteristic roots, the condition of its
/// case (`when:`) and the substitutions of a boundary case (`with:`).
#[derive(serde::Serialize)]
struct JsonClosedFormDetails {
    characteristic_roots: Vec<JsonRoot>,
    when: Option<String>,
    with: Vec<JsonSubstitution>,
}

#[derive(serde::Serialize)]
struct JsonResponse<'a> {
    coordinate: String,
    natural_frequency: String,
    damping_ratio: String,
    forcing_frequency: String,
    force_amplitude: String,
    static_deflection: String,
    frequency_ratio: String,
    amplitude: String,
    phase: String,
    magnification: String,
    damped_resonance: Option<String>,
    peak_magnification: Option<String>,
    transmissibility: String,
    steady_state: String,
    steady_state_named: Option<String>,
    class: Option<&'static str>,
    condition: Option<String>,
    /// `"not a steady state: the free motion is unstable"` when it is.
    not_steady: Option<&'static str>,
    /// Whether the natural frequency is real (the text prints none otherwise).
    real_natural_frequency: bool,
    /// The names the text gives the quantities above (`p`, `zeta`, `X_s`, …).
    names: &'a crate::response::Labels,
}

#[derive(serde::Serialize)]
struct JsonDefinition {
    name: String,
    value: String,
    about: &'static str,
}

#[derive(serde::Serialize)]
struct JsonNamed {
    solutions: BTreeMap<String, String>,
    #[serde(rename = "where")]
    definitions: Vec<JsonDefinition>,
}

#[derive(serde::Serialize)]
struct JsonFirstIntegral {
    coordinate: String,
    factor: String,
    p: String,
    v_squared: String,
    turning_points: Option<[f64; 2]>,
    period: Option<f64>,
    no_period: Option<String>,
}

/// The separable first integral `H(x') = Phi(x) + C` of `x'' = f(x)*g(x')`.
#[derive(serde::Serialize)]
struct JsonSeparable {
    coordinate: String,
    f: String,
    g: String,
    h: String,
    phi: String,
    constant: String,
    turning_points: Option<[f64; 2]>,
    period: Option<f64>,
    no_period: Option<String>,
}

/// The period by quadrature when `2*q*F` has no elementary antiderivative.
#[derive(serde::Serialize)]
struct JsonQuadrature {
    turning_points: Option<[f64; 2]>,
    period: Option<f64>,
    no_period: Option<String>,
}

#[derive(serde::Serialize)]
struct JsonAnalysis<'a> {
    equilibria: Vec<JsonEquilibrium>,
    closed_form: Option<BTreeMap<String, String>>,
    named: Option<JsonNamed>,
    #[serde(skip_serializing_if = "Option::is_none")]
    closed_form_details: Option<JsonClosedFormDetails>,
    response: Option<JsonResponse<'a>>,
    first_integral: Option<JsonFirstIntegral>,
    #[serde(skip_serializing_if = "Option::is_none")]
    no_first_integral: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    period_by_quadrature: Option<JsonQuadrature>,
    #[serde(skip_serializing_if = "Option::is_none")]
    separable_integral: Option<JsonSeparable>,
    /// The report's notes (what could not be done and why).
    notes: Vec<String>,
}

fn joined(e: &Equilibrium) -> Option<String> {
    let mut c = Condition::default();
    if let Some(x) = &e.exists_if {
        c.extend(x);
    }
    if let Some(x) = &e.condition {
        c.extend(x);
    }
    c.into_option().map(|c| c.to_string())
}

fn frequency(e: &Equilibrium) -> Option<String> {
    if e.frequencies.is_empty() {
        None
    } else {
        Some(e.frequencies.iter().map(|w| entry(e, w)).collect::<Vec<_>>().join(", "))
    }
}

/// An entry of an equilibrium's linearisation as text: a decimal when it was linearised
/// numerically (its numbers are rounded decimals, which print as fractions otherwise).
fn entry(e: &Equilibrium, x: &motus_expr::Expr) -> String {
    use num_traits::ToPrimitive;
    match x.as_num().and_then(ToPrimitive::to_f64) {
        Some(v) if e.numeric => crate::format_number(v),
        _ => x.to_string(),
    }
}

/// A matrix of entries as text, row by row.
fn entries(e: &Equilibrium, m: &[Vec<motus_expr::Expr>]) -> Vec<Vec<String>> {
    m.iter().map(|r| r.iter().map(|x| entry(e, x)).collect()).collect()
}

impl Analysis {
    fn json(&self) -> JsonAnalysis<'_> {
        let equilibria = self
            .equilibria
            .iter()
            .map(|e| JsonEquilibrium {
                values: e.values.iter().map(|(q, v)| (q.to_string(), v.text())).collect(),
                class: e.class.map(|c| c.as_str()),
                condition: joined(e),
                alpha: e.alpha.as_ref().map(|a| entry(e, a)),
                beta: e.beta.as_ref().map(|b| entry(e, b)),
                eigenvalues: e.eigenvalues.iter().map(|z| [z.re, z.im]).collect(),
                frequency: frequency(e),
                frequency_condition: e.frequency_condition.as_ref().map(ToString::to_string),
                otherwise: e.otherwise.as_ref().map(|(c, when)| [c.to_string(), when.to_string()]),
                stiffness: entries(e, &e.stiffness),
                damping: entries(e, &e.damping),
                class_notes: e.notes.clone(),
                exists_if: e.exists_if.as_ref().map(ToString::to_string),
                alpha_beta_names: e
                    .alpha
                    .as_ref()
                    .map(|_| [self.alpha_beta_names.0.clone(), self.alpha_beta_names.1.clone()]),
            })
            .collect();
        let closed_form = self
            .closed_form
            .as_ref()
            .map(|cf| cf.solutions.iter().map(|(q, x)| (q.to_string(), x.to_string())).collect());
        let named = self.closed_form.as_ref().and_then(|cf| cf.named.as_ref()).map(|n| JsonNamed {
            solutions: n.solutions.iter().map(|(q, x)| (q.to_string(), x.clone())).collect(),
            definitions: n
                .definitions
                .iter()
                .map(|d| JsonDefinition {
                    name: d.name.to_string(),
                    value: d.value.to_string(),
                    about: d.about,
                })
                .collect(),
        });
        let closed_form_details = self.closed_form.as_ref().map(|cf| JsonClosedFormDetails {
            characteristic_roots: cf
                .roots
                .iter()
                .map(|r| JsonRoot {
                    re: r.re.to_string(),
                    im: r.im.to_string(),
                    multiplicity: r.multiplicity,
                })
                .collect(),
            when: cf.condition.as_ref().map(ToString::to_string),
            with: cf
                .substitutions
                .iter()
                .map(|(p, v)| JsonSubstitution { name: p.to_string(), value: v.to_string() })
                .collect(),
        });
        let response = self.response.as_ref().map(|r| JsonResponse {
            coordinate: r.coordinate.to_string(),
            natural_frequency: r.natural_frequency.to_string(),
            damping_ratio: r.damping_ratio.to_string(),
            forcing_frequency: r.forcing_frequency.to_string(),
            force_amplitude: r.force_amplitude.to_string(),
            static_deflection: r.static_deflection.to_string(),
            frequency_ratio: r.frequency_ratio.to_string(),
            amplitude: r.amplitude.to_string(),
            phase: r.phase.to_string(),
            magnification: r.magnification.to_string(),
            damped_resonance: r.damped_resonance.as_ref().map(ToString::to_string),
            peak_magnification: r.peak_magnification.as_ref().map(ToString::to_string),
            transmissibility: r.transmissibility.to_string(),
            steady_state: r.steady_state.to_string(),
            steady_state_named: r.steady_state_named.clone(),
            class: r.class.map(|c| c.as_str()),
            condition: {
                let mut c = Condition::default();
                for x in [&r.resonance_condition, &r.class_condition].into_iter().flatten() {
                    c.extend(x);
                }
                c.into_option().map(|c| c.to_string())
            },
            not_steady: (r.class == Some(Class::Unstable))
                .then_some("not a steady state: the free motion is unstable"),
            real_natural_frequency: r.real_natural_frequency,
            names: &r.labels,
        });
        let (first_integral, no_first_integral) = match &self.first_integral {
            None => (None, None),
            Some(Err(why)) => (None, Some(why.clone())),
            Some(Ok(fi)) => (
                Some(JsonFirstIntegral {
                    coordinate: fi.coordinate.to_string(),
                    factor: fi.factor.to_string(),
                    p: fi.p.to_string(),
                    v_squared: fi.v_squared.to_string(),
                    turning_points: fi.motion.as_ref().ok().map(|m| [m.turning_points.0, m.turning_points.1]),
                    period: fi.motion.as_ref().ok().map(|m| m.period),
                    no_period: fi.motion.as_ref().err().cloned(),
                }),
                None,
            ),
        };
        let period_by_quadrature = self.period_by_quadrature.as_ref().map(|m| JsonQuadrature {
            turning_points: m.as_ref().ok().map(|m| [m.turning_points.0, m.turning_points.1]),
            period: m.as_ref().ok().map(|m| m.period),
            no_period: m.as_ref().err().cloned(),
        });
        let separable_integral = self.separable_integral.as_ref().map(|si| JsonSeparable {
            coordinate: si.coordinate.to_string(),
            f: si.f.to_string(),
            g: si.g.to_string(),
            h: si.h.to_string(),
            phi: si.phi.to_string(),
            constant: si.constant.to_string(),
            turning_points: si.motion.as_ref().ok().map(|m| [m.turning_points.0, m.turning_points.1]),
            period: si.motion.as_ref().ok().map(|m| m.period),
            no_period: si.motion.as_ref().err().cloned(),
        });
        let notes = self.notes.clone();
        JsonAnalysis {
            equilibria,
            closed_form,
            named,
            closed_form_details,
            response,
            first_integral,
            no_first_integral,
            period_by_quadrature,
            separable_integral,
            notes,
        }
    }

    /// The analysis as text, for reading and diffing.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = self.write_text(&mut s);
        s
    }

    fn write_text(&self, s: &mut String) -> std::fmt::Result {
        writeln!(s, "equilibria:")?;
        if self.equilibria.is_empty() {
            writeln!(s, "  none")?;
        }
        if self.equilibria.iter().any(|e| e.alpha.is_some()) {
            let (alpha, beta) = &self.alpha_beta_names;
            let q = self.coordinates.first().map(ToString::to_string).unwrap_or_default();
            writeln!(
                s,
                "  ({alpha}, {beta}: the small motion chi = {q} - {q}_E about each obeys chi'' + {alpha}*chi' + {beta}*chi = 0 (6.102))"
            )?;
        }
        for e in &self.equilibria {
            let values: Vec<String> = e.values.iter().map(|(q, v)| format!("{q} = {}", v.text())).collect();
            writeln!(s, "  {}", values.join(", "))?;
            if let Some(c) = &e.exists_if {
                writeln!(s, "    exists if: {c}")?;
            }
            if let (Some(a), Some(b)) = (&e.alpha, &e.beta) {
                let (alpha, beta) = &self.alpha_beta_names;
                writeln!(s, "    {alpha} = {}, {beta} = {}", entry(e, a), entry(e, b))?;
            } else if !e.stiffness.is_empty() {
                let rows = |m: &Vec<Vec<motus_expr::Expr>>| {
                    entries(e, m).iter().map(|r| format!("[{}]", r.join(", "))).collect::<Vec<_>>().join(", ")
                };
                writeln!(s, "    d(q'')/dq = [{}]", rows(&e.stiffness))?;
                writeln!(s, "    d(q'')/dq' = [{}]", rows(&e.damping))?;
            }
            match (e.class, &e.condition, &e.otherwise) {
                (None, _, _) => writeln!(s, "    class: not decided")?,
                (Some(c), None, _) => writeln!(s, "    class: {c}")?,
                (Some(c), Some(when), None) => writeln!(s, "    class: {c} when {when}")?,
                (Some(c), Some(when), Some((other, other_when))) => {
                    writeln!(s, "    class: {c} when {when}; {other} when {other_when}")?
                }
            }
            match (frequency(e), &e.frequency_condition) {
                (Some(f), Some(c)) => writeln!(s, "    frequency: {f} (real when {c})")?,
                (Some(f), None) => writeln!(s, "    frequency: {f}")?,
                (None, _) => {}
            }
            if !e.eigenvalues.is_empty() {
                let ev: Vec<String> = e.eigenvalues.iter().map(|z| format_complex(z.re, z.im)).collect();
                writeln!(s, "    eigenvalues: {}", ev.join(", "))?;
            }
            for n in &e.notes {
                writeln!(s, "    note: {n}")?;
            }
        }
        match &self.closed_form {
            None => writeln!(s, "closed form: none")?,
            Some(cf) => {
                writeln!(s, "closed form:")?;
                match &cf.named {
                    Some(named) => {
                        for (q, x) in &named.solutions {
                            writeln!(s, "  {q}(t) = {x}")?;
                        }
                        writeln!(s, "  where:")?;
                        for d in &named.definitions {
                            writeln!(s, "    {} = {}    # {}", d.name, d.value, d.about)?;
                        }
                    }
                    None => {
                        for (q, x) in &cf.solutions {
                            writeln!(s, "  {q}(t) = {x}")?;
                        }
                    }
                }
                let roots: Vec<String> = cf
                    .roots
                    .iter()
                    .map(|r| {
                        let z = if r.im.is_zero() {
                            r.re.to_string()
                        } else {
                            format!("{} + ({})*i", r.re, r.im)
                        };
                        if r.multiplicity > 1 { format!("{z} (x{})", r.multiplicity) } else { z }
                    })
                    .collect();
                writeln!(s, "  characteristic roots: {}", roots.join(", "))?;
                if let Some(c) = &cf.condition {
                    writeln!(s, "  when: {c}")?;
                }
                for (p, v) in &cf.substitutions {
                    writeln!(s, "  with: {p} = {v}")?;
                }
            }
        }
        if let Some(r) = &self.response {
            self.write_response(s, r)?;
        }
        match &self.first_integral {
            None => {}
            Some(Err(why)) => writeln!(s, "first integral: none ({why})")?,
            Some(Ok(fi)) => {
                let x = fi.coordinate;
                writeln!(s, "first integral (6.98c), q({x})*{x}'^2 = p({x}):")?;
                let v_squared = powers_of_ten(&fi.v_squared).unwrap_or_else(|| fi.v_squared.to_string());
                writeln!(s, "  {x}'^2 = {v_squared}")?;
                if !fi.factor.is_one() {
                    writeln!(s, "  q = {}, p = {}", fi.factor, fi.p)?;
                }
                write_motion(s, &x.to_string(), &fi.motion)?;
            }
        }
        if let Some(si) = &self.separable_integral {
            let x = si.coordinate;
            writeln!(
                s,
                "first integral (separable, {x}'' = f({x})*g({x}')): integral({x}'/g({x}'), {x}') = integral(f({x}), {x}) + C, H({x}') = Phi({x}) + C:"
            )?;
            writeln!(s, "  {} = {} + C", si.h, si.phi)?;
            writeln!(s, "  f = {}, g = {}, C = {}", si.f, si.g, si.constant)?;
            write_motion(s, &x.to_string(), &si.motion)?;
        }
        if let Some(m) = &self.period_by_quadrature {
            let x = self.coordinates.first().map(ToString::to_string).unwrap_or_default();
            writeln!(s, "period by quadrature of (6.98c) (2*q*F has no elementary antiderivative):")?;
            write_motion(s, &x, m)?;
        }
        if !self.notes.is_empty() {
            writeln!(s, "notes:")?;
            for n in &self.notes {
                writeln!(s, "  {n}")?;
            }
        }
        Ok(())
    }
}

impl Analysis {
    fn write_response(&self, s: &mut String, r: &crate::ForcedResponse) -> std::fmt::Result {
        let l = &r.labels;
        if r.class == Some(Class::Unstable) {
            // an unstable free motion grows: the particular solution is no steady state
            let when = r.class_condition.as_ref().map(|c| format!(" when {c}")).unwrap_or_default();
            writeln!(
                s,
                "forced response of {}: not a steady state: the free motion is unstable{when}",
                r.coordinate
            )?;
            return Ok(());
        }
        writeln!(s, "forced response of {}:", r.coordinate)?;
        if r.real_natural_frequency {
            writeln!(s, "  natural frequency {} = {}", l.natural_frequency, r.natural_frequency)?;
            writeln!(s, "  damping ratio {} = {}", l.damping_ratio, r.damping_ratio)?;
        } else {
            writeln!(s, "  natural frequency: none (the stiffness is not positive)")?;
        }
        let omega = if l.forcing_frequency == r.forcing_frequency.to_string() {
            l.forcing_frequency.clone()
        } else {
            format!("{} = {}", l.forcing_frequency, r.forcing_frequency)
        };
        writeln!(s, "  forcing frequency {omega}, amplitude {} = {}", l.force_amplitude, r.force_amplitude)?;
        if r.real_natural_frequency {
            writeln!(
                s,
                "  static deflection {} = {}, frequency ratio {} = {}",
                l.static_deflection, r.static_deflection, l.frequency_ratio, r.frequency_ratio
            )?;
        }
        writeln!(s, "  amplitude {} = {}", l.amplitude, r.amplitude)?;
        writeln!(s, "  phase lag {} = {}", l.phase, r.phase)?;
        if r.real_natural_frequency {
            writeln!(s, "  magnification = {}", r.magnification)?;
        }
        match (&r.damped_resonance, &r.peak_magnification) {
            (Some(x), Some(a)) => {
                writeln!(s, "  damped resonance {}* = {x}", l.frequency_ratio)?;
                writeln!(s, "  peak magnification = {a}")?;
                if let Some(c) = &r.resonance_condition {
                    writeln!(s, "  when: {c}")?;
                }
            }
            _ => writeln!(s, "  damped resonance: none")?,
        }
        writeln!(s, "  transmissibility {} = {}", l.transmissibility, r.transmissibility)?;
        match &r.steady_state_named {
            Some(named) => writeln!(s, "  steady state: {named} = {}", r.steady_state)?,
            None => writeln!(s, "  steady state: {}", r.steady_state)?,
        }
        match (r.class, &r.class_condition) {
            (Some(c), Some(when)) => writeln!(s, "  free motion: {c} when {when}")?,
            (Some(c), None) => writeln!(s, "  free motion: {c}")?,
            (None, _) => {}
        }
        Ok(())
    }
}

/// The turning points and the period of a first integral, or why there are none.
fn write_motion(s: &mut String, x: &str, motion: &Result<crate::Oscillation, String>) -> std::fmt::Result {
    match motion {
        Ok(m) => {
            let (a, b) = m.turning_points;
            writeln!(s, "  turning points: {x} = {}, {x} = {}", format_number(a), format_number(b))?;
            writeln!(s, "  period (6.99g): tau = {}", format_number(m.period))
        }
        Err(why) => writeln!(s, "  period: none ({why})"),
    }
}

/// A complex number as the report prints an eigenvalue: `re`, `re + im*i` or `re - |im|*i`.
pub fn format_complex(re: f64, im: f64) -> String {
    if im == 0.0 {
        format_number(re)
    } else if im > 0.0 {
        format!("{} + {}*i", format_number(re), format_number(im))
    } else {
        format!("{} - {}*i", format_number(re), format_number(-im))
    }
}

impl Serialize for Analysis {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.json().serialize(serializer)
    }
}

/// A constant integer with six or more trailing zeros as `d*10^k` (`10^16` for the
/// relativistic tube's `s'^2 = (1e8)^2`, where the exact digits are unreadable); it reads back
/// as the same number. `None` for anything else.
fn powers_of_ten(e: &motus_expr::Expr) -> Option<String> {
    let r = e.as_num()?;
    if !r.is_integer() {
        return None;
    }
    let digits = r.numer().to_string();
    let (sign, digits) = digits.strip_prefix('-').map_or(("", digits.as_str()), |d| ("-", d));
    let mantissa = digits.trim_end_matches('0');
    let k = digits.len() - mantissa.len();
    if k < 6 || mantissa.is_empty() {
        return None;
    }
    Some(if mantissa == "1" { format!("{sign}10^{k}") } else { format!("{sign}{mantissa}*10^{k}") })
}
