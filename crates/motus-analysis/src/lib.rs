//! motus-analysis: what the derived equations of motion mean (no IO).
//!
//! Given second-order equations `q_i'' = f_i(q, q', t)` (from [`motus_mechanics::derive`]),
//! [`analyze_system`] reports
//!
//! 1. the **relative equilibria** `f(q_E, 0) = 0` (6.100) ([`equilibria`](crate::Equilibrium)):
//!    exactly where a formula applies (at-rest equations linear in the coordinates; one
//!    coordinate at a time polynomial up to a biquadratic, or a polynomial in `sin q`, `cos q`
//!    giving families such as `q = n π` and `cos q = r` with its existence condition),
//!    numerically at the parameter values otherwise (all roots in a range, deduplicated).
//!    Equations that depend on `t` have none;
//! 2. the **linearisation** about each: the Jacobian of the first-order system, the chapter's
//!    `α = -∂f/∂q'`, `β = -∂f/∂q` of (6.102) for one coordinate, the eigenvalues, the class of
//!    the table after (6.105) in the chapter's words ([`Class`]), and the small-oscillation
//!    frequency;
//! 3. the **closed-form solution** ([`closed_form()`]) of linear equations with constant
//!    coefficients, one coordinate or several coupled, with the initial values (symbolic
//!    where the model writes them as expressions); for a damped oscillator and Foucault's
//!    pendulum also in the chapter's named quantities with a `where:` list ([`Named`]);
//! 4. the **forced response** ([`ForcedResponse`]) of one damped oscillator with a sinusoidal
//!    forcing: `H`, `λ`, the magnification, `ξ*`, `α*`, `T_R` of §6.12.
//! 5. the **first integral** ([`first_integral()`]) of one autonomous coordinate
//!    `x'' = F(x) + G(x)*x'^2` (6.98a)–(6.98d) in closed form, the turning points and the
//!    period (6.99g) for the initial state ([`quadrature`]); where `x''` is not of that form
//!    but a product `f(x)*g(x')`, the separable first integral `H(x') = Φ(x) + C`
//!    ([`separable_first_integral`]) with its turning points and period.
//!
//! ## Symbolic first, numbers where a decision needs them
//!
//! Everything is computed with the exact normal form of motus-expr. A decision that depends on
//! a sign — the class (signs of `α`, `β`), the case of a solution (the discriminant of (6.86c),
//! `1 - η²` of (6.77b)), the existence of an equilibrium — is **proved** when the normal form
//! and the assumptions (positive parameters) settle it, and otherwise **taken at the
//! parameter values** and recorded as a [`Condition`] on the parameters: the slider of §6.9.2
//! is `infinitesimally stable` under `k_s/m - omega^2 > 0`, which is "stable iff `ω < p`".
//! When the values sit on a boundary (critical damping, `η = 1`, resonance `Ω = p`), the closed
//! form is that of the boundary case, with one parameter eliminated and the substitution
//! reported. Roots with no formula (a cubic, an equilibrium equation in `q` and `sin q`) are
//! found numerically at the values. Every closed form is checked by substitution into the
//! equations and the initial values before it is reported.
//!
//! Output ([`Analysis::to_text`], and JSON through `serde`) is deterministic: expressions in
//! motus's text syntax, numbers with 10 significant digits.

mod closed_form;
mod equilibria;
mod error;
mod first_integral;
mod integrate;
mod linalg;
mod linear;
mod poly;
mod positivity;
pub mod quadrature;
mod report;
mod response;
mod separable;
mod sign;
pub mod spectrum;
mod stability;
mod system;

use std::collections::BTreeMap;

pub use closed_form::{ClosedForm, Definition, Named, Root, Unavailable, closed_form};
pub use equilibria::{MAX_EQUILIBRIUM_CANDIDATES, Value, format_number};
pub use error::AnalysisError;
pub use first_integral::{FirstIntegral, Oscillation, first_integral, period_by_quadrature};
pub use integrate::antiderivative;
pub use report::format_complex;
pub use response::ForcedResponse;
pub use separable::{SeparableIntegral, separable_first_integral};
pub use sign::{Condition, Constraint, Relation, Sign};
pub use stability::{Class, classify};
pub use system::{System, number};

use motus_expr::{Expr, Symbol};
use num_complex::Complex64;

use crate::equilibria::{Ranges, equilibria};
use crate::system::Ctx;

/// Options of an analysis.
#[derive(Clone, Debug)]
pub struct Options {
    /// Search ranges `(coordinate, low, high)` for equilibria found numerically. Without one,
    /// an angle (a coordinate the equations hold only in `sin`, `cos`) is searched in
    /// `[-π, π]`, any other coordinate in `[-R, R]`, `R` ten times the largest parameter or
    /// initial value (at least 10).
    pub ranges: Vec<(Symbol, f64, f64)>,
    /// Parameters replaced by expressions before the analysis (`omega = sqrt(k_s/m)`).
    pub set: Vec<(Symbol, Expr)>,
    /// Grid points of the numeric root search in one coordinate.
    pub samples: usize,
    /// Report why there is no first integral (6.98c) when there is none (`--period`); it is
    /// reported whenever there is one.
    pub period: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options { ranges: Vec::new(), set: Vec::new(), samples: 4000, period: false }
    }
}

/// A relative equilibrium and its infinitesimal stability.
#[derive(Clone, Debug)]
pub struct Equilibrium {
    /// The value of each free coordinate.
    pub values: Vec<(Symbol, Value)>,
    /// When it exists (`1 - r^2 >= 0` for `cos q = r`, a nonzero denominator); `None`: always.
    pub exists_if: Option<Condition>,
    /// The class of (6.105), `None` when it cannot be decided (no parameter values, singular
    /// coordinates).
    pub class: Option<Class>,
    /// The signs taken at the parameter values that the class rests on; `None`: proved.
    pub condition: Option<Condition>,
    /// The class on the other side of the one sign taken at the values, with its condition
    /// (`unstable when k_s/m - omega^2 < 0`), for one coordinate.
    pub otherwise: Option<(Class, Condition)>,
    /// `α`, `β` of (6.102), for one coordinate.
    pub alpha: Option<Expr>,
    pub beta: Option<Expr>,
    /// `∂f_i/∂q_j` and `∂f_i/∂q_j'` there: the linearised equations `χ'' = D χ' + K χ`.
    pub stiffness: Vec<Vec<Expr>>,
    pub damping: Vec<Vec<Expr>>,
    /// The eigenvalues of the first-order Jacobian at the parameter values.
    pub eigenvalues: Vec<Complex64>,
    /// The circular frequencies of small oscillations about it.
    pub frequencies: Vec<Expr>,
    /// Where they are real, when decided at the parameter values; `None`: proved.
    pub frequency_condition: Option<Condition>,
    pub notes: Vec<String>,
    /// Linearised in floating point, the equilibrium having been found numerically: the
    /// matrices, `α`, `β` and the frequencies are numbers rounded to 10 significant digits.
    pub numeric: bool,
}

/// Everything [`analyze_system`] finds.
#[derive(Clone, Debug)]
pub struct Analysis {
    pub coordinates: Vec<Symbol>,
    pub equilibria: Vec<Equilibrium>,
    pub closed_form: Option<ClosedForm>,
    pub response: Option<ForcedResponse>,
    /// The first integral (6.98c), the turning points and the period (6.99g) of one
    /// autonomous coordinate; `Err`: why there is none (kept only when asked for).
    pub first_integral: Option<Result<FirstIntegral, String>>,
    /// The turning points and the period (6.99g) by quadrature of the energy relation, when
    /// `2*q*F` has no elementary antiderivative ([`period_by_quadrature`]); `Err`: why not.
    pub period_by_quadrature: Option<Result<Oscillation, String>>,
    /// The separable first integral `H(x') = Φ(x) + C` of `x'' = f(x)*g(x')`, when (6.98a)
    /// does not apply and it does ([`separable_first_integral`]).
    pub separable_integral: Option<SeparableIntegral>,
    /// What could not be done and why, what was done numerically.
    pub notes: Vec<String>,
    /// The names the text gives the chapter's `α`, `β` of (6.102): `alpha`, `beta`, or with a
    /// suffix (`alpha_1`) when the model uses the name.
    pub alpha_beta_names: (String, String),
}

/// Analyse a system of equations ([`System::from_equations`], [`System::from_mass_matrix`];
/// the facade `motus::analysis` builds them from a model file).
pub fn analyze_system(system: &System, options: &Options) -> Result<Analysis, AnalysisError> {
    refuse_switched(system)?;
    let sys = system.with_substitutions(&options.set)?;
    let mut ranges = BTreeMap::new();
    for (q, lo, hi) in &options.ranges {
        if !sys.coordinates.contains(q) {
            return Err(AnalysisError::RangeNotCoordinate(*q));
        }
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(AnalysisError::BadRange {
                coordinate: *q,
                low: lo.to_string(),
                high: hi.to_string(),
            });
        }
        ranges.insert(*q, (*lo, *hi));
    }
    // one more than the limit, to tell a search that found too many from one that found 64
    let ranges = Ranges { ranges, samples: options.samples, max_candidates: MAX_EQUILIBRIUM_CANDIDATES + 1 };
    if sys.coordinates.is_empty() {
        return Ok(Analysis {
            coordinates: Vec::new(),
            equilibria: Vec::new(),
            closed_form: None,
            response: None,
            first_integral: None,
            period_by_quadrature: None,
            separable_integral: None,
            notes: vec![
                "no free coordinate: the motion is prescribed (only the reactions are solved for), so there is nothing to analyse"
                    .to_owned(),
            ],
            alpha_beta_names: ("alpha".to_owned(), "beta".to_owned()),
        });
    }
    let mut ctx = Ctx::new(&sys);
    let mut notes = Vec::new();
    let t = sys.time;
    let time_dependent =
        sys.rhs.iter().chain(sys.mass_matrix.iter().flatten().flatten()).any(|f| ctx.normal(f).contains(t));
    let mut out = Vec::new();
    if time_dependent {
        notes.push(format!("the equations depend on `{t}`: there are no relative equilibria"));
    } else {
        let mut candidates = equilibria(&mut ctx, &ranges, &mut notes);
        if candidates.len() > MAX_EQUILIBRIUM_CANDIDATES {
            // coupled coordinates: each candidate is a linearisation of the whole system, and a
            // chain's 2^n are all alike: refused. One coordinate (a spring `sin(x^2)/x` with a
            // root at every `sqrt(k*pi)`): the first ones are listed, each cheap, and said to be
            // the first
            if sys.mass_matrix.is_some() {
                return Err(AnalysisError::TooManyEquilibria {
                    limit: MAX_EQUILIBRIUM_CANDIDATES,
                    stopped_at: candidates.len(),
                });
            }
            candidates.truncate(MAX_EQUILIBRIUM_CANDIDATES);
            notes.push(format!(
                "the search for equilibria stopped at {MAX_EQUILIBRIUM_CANDIDATES}: there may be more"
            ));
        }
        for found in candidates {
            let point: Vec<(Symbol, Expr)> =
                found.values.iter().filter_map(|(q, v)| v.representative().map(|r| (*q, r))).collect();
            let lin = match numeric_point(&ctx, &found.values) {
                Some(at) => match stability::linearize_numeric(&mut ctx, &at)? {
                    Some(lin) => lin,
                    None => stability::linearize(&mut ctx, &point)?,
                },
                None => stability::linearize(&mut ctx, &point)?,
            };
            out.push(Equilibrium {
                values: found.values,
                exists_if: found.exists_if.into_option(),
                class: lin.class,
                condition: lin.condition.into_option(),
                otherwise: lin.otherwise,
                alpha: lin.alpha,
                beta: lin.beta,
                stiffness: lin.stiffness,
                damping: lin.damping,
                eigenvalues: lin.eigenvalues,
                frequencies: lin.frequencies,
                frequency_condition: lin.frequency_condition.into_option(),
                notes: lin.notes,
                numeric: lin.numeric,
            });
        }
        if out.is_empty() && sys.coordinates.len() > equilibria::MAX_NUMERIC_COORDINATES {
            notes.push(format!(
                "no relative equilibrium found symbolically; a numeric search is made in at most {} coordinates",
                equilibria::MAX_NUMERIC_COORDINATES
            ));
        } else if out.is_empty() {
            notes.push("no relative equilibrium: f(q, 0) = 0 has no solution".to_owned());
        }
    }
    // closed forms, the forced response and first integrals read explicit equations
    // `q'' = f`; the mass-matrix form is kept for coupled chains, which are nonlinear
    let (closed, response, first_integral, by_quadrature, separable) = if sys.mass_matrix.is_some() {
        notes.push(
            "no closed form: the equations are in the mass-matrix form M*q'' = f (coupled accelerations), which the closed forms do not solve"
                .to_owned(),
        );
        (
            None,
            None,
            options.period.then(|| {
                Err("the equations are in the mass-matrix form (several coupled coordinates)".to_owned())
            }),
            None,
            None,
        )
    } else {
        let closed = match closed_form(&sys) {
            Ok(cf) => Some(cf),
            Err(u) => {
                notes.push(format!("no closed form: {u}"));
                None
            }
        };
        let response = response::forced_response(&mut ctx);
        let (first_integral, separable) = match first_integral(&sys) {
            Ok(fi) => (Some(Ok(fi)), None),
            // (6.98a) first, so its models keep their report; the separable form after
            Err(why) => match separable_first_integral(&sys) {
                Ok(s) => (None, Some(s)),
                Err(separable_why) => (options.period.then(|| Err(neither(&why, &separable_why))), None),
            },
        };
        let by_quadrature = if matches!(first_integral, Some(Ok(_))) || separable.is_some() {
            None
        } else {
            period_by_quadrature(&sys)
        };
        (closed, response, first_integral, by_quadrature, separable)
    };
    let mut names = closed_form::Names::new(&ctx);
    let alpha_beta_names = (names.fresh("alpha"), names.fresh("beta"));
    Ok(Analysis {
        coordinates: sys.coordinates.clone(),
        equilibria: out,
        closed_form: closed,
        response,
        first_integral,
        period_by_quadrature: by_quadrature,
        separable_integral: separable,
        notes,
        alpha_beta_names,
    })
}

/// The equations linearised about the rest point `point` (`q = point`, `q' = 0`), keeping the
/// time dependence: `f(point, 0, t) + ∂f/∂q (q - point) + ∂f/∂q' q'`, the small-motion
/// equations of Example 6.15 ((6.93a)). Coordinates not in `point` are expanded about zero.
pub fn linearized(system: &System, point: &[(Symbol, Expr)]) -> Result<System, AnalysisError> {
    if system.mass_matrix.is_some() {
        return Err(AnalysisError::MassMatrixForm);
    }
    let mut ctx = Ctx::new(system);
    let coords = system.coordinates.clone();
    let at = |e: &Expr| {
        let mut out = e.clone();
        for q in &coords {
            out = out.subs(q.derivative(), &Expr::zero());
            let v = point.iter().find(|(s, _)| s == q).map(|(_, v)| v.clone()).unwrap_or_else(Expr::zero);
            out = out.subs(*q, &v);
        }
        out
    };
    let (k, p) = linear::jacobian(&mut ctx, &system.rhs, &coords)?;
    let mut rhs = Vec::new();
    for (i, f) in system.rhs.iter().enumerate() {
        let mut terms = vec![at(f)];
        for (j, q) in coords.iter().enumerate() {
            let v = point.iter().find(|(s, _)| s == q).map(|(_, v)| v.clone()).unwrap_or_else(Expr::zero);
            terms.push(at(&k[i][j]) * (Expr::sym(*q) - v));
            terms.push(at(&p[i][j]) * Expr::sym(q.derivative()));
        }
        rhs.push(ctx.simplify(&Expr::add(terms)));
    }
    Ok(System { rhs, ..system.clone() })
}

/// The point as numbers when one of its coordinates was found numerically (a root at the
/// parameter values: the linearisation is then numeric too), `None` otherwise. A root found at
/// an integer (the `phi2 = 0` of a force polynomial in `phi2`) is substituted exactly: cheap,
/// and the linearisation keeps its parameters.
fn numeric_point(ctx: &Ctx<'_>, values: &[(Symbol, Value)]) -> Option<Vec<(Symbol, f64)>> {
    let inexact = |v: &Value| matches!(v, Value::Number(x) if x.fract() != 0.0 || x.abs() > 1e15);
    if !values.iter().any(|(_, v)| inexact(v)) {
        return None;
    }
    let number = |v: &Value| match v {
        Value::Number(x) => Some(Some(*x)),
        other => other.representative().map(|r| ctx.value(&r)),
    };
    values.iter().filter_map(|(q, v)| number(v).map(|x| x.map(|x| (*q, x)))).collect()
}

/// A switched force (issue 15 item 4) is refused: a closed form or a linearisation holds on one
/// side of the switch only. (`sign` and `abs` are split into their cases by the equilibrium
/// search instead.)
/// Why neither first integral applies, in one line: (6.98a)'s reason alone where the separable
/// form fails for the same one (time, several coordinates).
fn neither(why: &str, separable_why: &str) -> String {
    if separable_why.contains("depends on `")
        || separable_why.starts_with("a separable first integral is formed")
    {
        why.to_owned()
    } else {
        format!("{why}; {separable_why}: no first integral of these forms found")
    }
}

fn refuse_switched(system: &System) -> Result<(), AnalysisError> {
    use motus_expr::{Func, Kind};
    let rows = system.mass_matrix.iter().flatten().flatten();
    for (i, e) in system.rhs.iter().enumerate().chain(rows.map(|e| (0, e))) {
        let mut found = None;
        e.visit(&mut |x| {
            if found.is_none()
                && let Kind::Call(f @ (Func::Step | Func::Min | Func::Max | Func::If), _) = x.kind()
            {
                found = Some((*f, x.clone()));
            }
        });
        if let Some((func, call)) = found {
            let coordinate = system.coordinates.get(i).copied().unwrap_or(system.time);
            return Err(AnalysisError::Switched {
                coordinate,
                call: call.to_string(),
                func: func.to_string(),
            });
        }
    }
    Ok(())
}
