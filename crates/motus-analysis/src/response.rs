//! The steady, forced response of a damped oscillator (§6.12), derived from one linear
//! equation `x'' + α x' + β x = h(t)` whose forcing holds one sinusoid `Q_s sin(Ω t) +
//! Q_c cos(Ω t)` (and perhaps a constant).
//!
//! With `P(λ) = λ² + α λ + β` the characteristic polynomial, the steady state answers the
//! forcing `e^(iΩt)` with `1/P(iΩ)`, `P(iΩ) = β - Ω² + i α Ω`. Hence, in the chapter's
//! `p² = β`, `2ζp = α`, `ξ = Ω/p`, `X_s = Q/p²`:
//! - amplitude `H = Q/|P(iΩ)|` (6.90d), phase lag `λ = arg P(iΩ)` (6.95b), magnification
//!   `H/X_s` (6.95c);
//! - the damped resonance: `|P(iΩ)|²` is least where its derivative in `Ω` vanishes, solved by
//!   the polynomial solver: `Ω*² = β - α²/2`, `ξ* = Ω*/p` (6.95e), and the peak magnification
//!   there (6.95f), when `β - α²/2 > 0`;
//! - the transmissibility `T_R = sqrt(β² + α²Ω²)/|P(iΩ)|` (6.96c): spring and damper forces
//!   `k x + c x'` over the force amplitude, per unit mass.

use motus_expr::{Expr, Func, Symbol};

use crate::closed_form::{Names, Shape, vanishes};
use crate::poly::{coefficients, real_roots};
use crate::sign::{Condition, Sign};
use crate::stability::{Class, classify};
use crate::system::Ctx;

/// The forced response of one damped (or undamped) oscillator, in the model's symbols.
#[derive(Clone, Debug)]
pub struct ForcedResponse {
    pub coordinate: Symbol,
    /// `p = sqrt(β)`, the natural circular frequency.
    pub natural_frequency: Expr,
    /// Whether `p` is real: `β > 0` (proved or at the values); otherwise `p`, `ζ`, `X_s` and
    /// `ξ` are not printed.
    pub real_natural_frequency: bool,
    /// `ζ = α/(2p)` (6.85).
    pub damping_ratio: Expr,
    /// `Ω`, the forcing frequency.
    pub forcing_frequency: Expr,
    /// `Q`, the amplitude of the forcing per unit mass (6.89).
    pub force_amplitude: Expr,
    /// `X_s = Q/p²` (6.90b).
    pub static_deflection: Expr,
    /// `ξ = Ω/p` (6.90b).
    pub frequency_ratio: Expr,
    /// `H` (6.90d).
    pub amplitude: Expr,
    /// `λ`, the lag of the steady state behind the forcing (6.95b).
    pub phase: Expr,
    /// `α = H/X_s` (6.95c).
    pub magnification: Expr,
    /// `ξ*` (6.95e), where it exists (`ζ < sqrt(2)/2`).
    pub damped_resonance: Option<Expr>,
    /// `α*` (6.95f), likewise.
    pub peak_magnification: Option<Expr>,
    /// `T_R` (6.96c).
    pub transmissibility: Expr,
    /// The steady-state motion (the particular solution), `x_σ(t)`.
    pub steady_state: Expr,
    /// The class of the free motion, (6.105) with `α, β`.
    pub class: Option<Class>,
    /// Where `ξ*` and `α*` exist, when decided at the parameter values (`ζ < sqrt(2)/2`).
    pub resonance_condition: Option<Condition>,
    /// The signs of `α`, `β` taken at the parameter values that the class rests on.
    pub class_condition: Option<Condition>,
    /// The names the text gives these quantities: the chapter's, with a suffix where the
    /// model uses one (those of the closed form's where-list).
    pub labels: Labels,
    /// The steady state in those names, `H*sin(Omega*t - lambda)` (6.95a) for a sine forcing,
    /// `H*cos(Omega*t - lambda)` for a cosine, when it is one of these (checked against
    /// `steady_state`).
    pub steady_state_named: Option<String>,
}

/// The printed names of a forced response's quantities (the JSON's `response.names`).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Labels {
    pub natural_frequency: String,
    pub damping_ratio: String,
    /// The forcing frequency's own name when it is one symbol (`w`), else `Omega`.
    pub forcing_frequency: String,
    pub force_amplitude: String,
    pub static_deflection: String,
    pub frequency_ratio: String,
    pub amplitude: String,
    pub phase: String,
    pub transmissibility: String,
}

/// The forced response, when the equations are one linear oscillator with a sinusoidal forcing.
pub(crate) fn forced_response(ctx: &mut Ctx<'_>) -> Option<ForcedResponse> {
    let sys = ctx.sys;
    if sys.coordinates.len() != 1 {
        return None;
    }
    let q = sys.coordinates[0];
    let t = sys.time;
    let lin = crate::linear::linear_part(ctx, &sys.rhs, &sys.coordinates).ok()??;
    let alpha = ctx.normal(&-&lin.p[0][0]);
    let beta = ctx.normal(&-&lin.k[0][0]);
    let h = ctx.normal(&lin.h[0]);
    // the forcing's sinusoid: Q_s sin(Ω t) + Q_c cos(Ω t) + K
    let clusters = crate::closed_form::forcing_clusters(ctx, &h, t)?;
    let trig: Vec<_> = clusters.iter().filter(|c| c.shape == Shape::Trig).collect();
    if trig.len() != 1 || !trig[0].a.is_zero() || trig[0].mult != 1 {
        return None;
    }
    let omega = ctx.simplify(&trig[0].b);
    let others_constant = clusters.iter().all(|c| c.shape == Shape::Trig || (c.a.is_zero() && c.mult == 1));
    if !others_constant {
        return None;
    }
    let w = Expr::sym(Symbol::new("Ω·"));
    let at = |e: &Expr, tv: &Expr| e.subs(t, tv);
    // coefficients from the value and derivatives at t = 0: h = Q_s sin + Q_c cos + K
    let h1 = h.diff(t).ok()?;
    let h2 = h1.diff(t).ok()?;
    let qc = ctx.normal(&(-at(&h2, &Expr::zero()) / Expr::powi(omega.clone(), 2)));
    let qs = ctx.normal(&(at(&h1, &Expr::zero()) / &omega));
    let k0 = ctx.normal(&(at(&h, &Expr::zero()) - &qc));
    let te = Expr::sym(t);
    let wt = Expr::mul(vec![omega.clone(), te.clone()]);
    let rebuilt = &qs * Expr::sin(wt.clone()) + &qc * Expr::cos(wt.clone()) + &k0;
    if !ctx.equivalent(&rebuilt, &h) {
        return None;
    }
    let q_amp = ctx.simplify(&Expr::sqrt(Expr::powi(qs.clone(), 2) + Expr::powi(qc.clone(), 2)));
    // |P(iΩ)|² as a polynomial in Ω
    let re_p = &beta - Expr::powi(omega.clone(), 2);
    let im_p = &alpha * &omega;
    let mod2 = ctx.normal(&(Expr::powi(re_p.clone(), 2) + Expr::powi(im_p.clone(), 2)));
    let modulus = Expr::sqrt(mod2.clone());
    let p = ctx.simplify(&Expr::sqrt(beta.clone()));
    let zeta = ctx.simplify(&(&alpha / (Expr::int(2) * &p)));
    let xs = ctx.simplify(&(&q_amp / &beta));
    let xi = ctx.simplify(&(&omega / &p));
    let amplitude = ctx.simplify(&(&q_amp / &modulus));
    let phase = ctx.simplify(&Expr::call(Func::Atan2, vec![im_p.clone(), re_p.clone()]));
    let magnification = ctx.simplify(&(&beta / &modulus));
    let transmissibility =
        ctx.simplify(&(Expr::sqrt(Expr::powi(beta.clone(), 2) + Expr::powi(im_p.clone(), 2)) / &modulus));
    // the damped resonance: d|P(iW)|²/dW = 0
    let mut cond = Condition::default();
    let mod2_w = ctx.normal(&(Expr::powi(&beta - Expr::powi(w.clone(), 2), 2) + Expr::powi(&alpha * &w, 2)));
    let wsym = w.as_sym().expect("symbol");
    let dmod = ctx.normal(&mod2_w.diff(wsym).ok()?);
    let mut resonance = None;
    if !ctx.is_zero(&alpha)
        && let Some(c) = coefficients(ctx, &dmod, wsym, 4)
        && let Some(roots) = real_roots(ctx, &c)
    {
        // the positive root
        for r in roots {
            if ctx.decide(&r.value).sign() == Some(Sign::Positive) {
                cond.extend(&r.condition);
                resonance = Some(r.value);
                break;
            }
        }
    }
    let (damped_resonance, peak_magnification) = match resonance {
        Some(ws) => {
            let xi_star = ctx.simplify(&(&ws / &p));
            let m2 = mod2_w.subs(wsym, &ws);
            let m2 = ctx.normal(&m2);
            let peak = ctx.simplify(&(&beta / Expr::sqrt(m2)));
            (Some(xi_star), Some(peak))
        }
        None => (None, None),
    };
    // the steady state: Im/Re parts of (Q_s - i Q_c… ) / P(iΩ), written out
    let c1 = ctx.simplify(&((&qs * &re_p + &qc * &im_p) / &mod2));
    let c2 = ctx.simplify(&((&qc * &re_p - &qs * &im_p) / &mod2));
    // a constant force moves the rest point by K/β (none without one: not 0/0 when β = 0)
    let k_part = if ctx.is_zero(&k0) { Expr::zero() } else { ctx.simplify(&(&k0 / &beta)) };
    let steady_state = Expr::add(vec![c1 * Expr::sin(wt.clone()), c2 * Expr::cos(wt), k_part]);
    let (da, db) = (ctx.decide(&alpha), ctx.decide(&beta));
    let mut class_cond = Condition::default();
    let class = match (da.sign(), db.sign()) {
        (Some(a), Some(b)) => {
            ctx.record(&mut class_cond, &alpha, da);
            ctx.record(&mut class_cond, &beta, db);
            Some(classify(a, b))
        }
        _ => None,
    };
    let mut names = Names::new(ctx);
    let labels = Labels {
        natural_frequency: names.fresh("p"),
        damping_ratio: names.fresh("zeta"),
        forcing_frequency: match omega.as_sym() {
            Some(w) => w.to_string(),
            None => names.fresh("Omega"),
        },
        force_amplitude: names.fresh("Q"),
        static_deflection: names.fresh("X_s"),
        frequency_ratio: names.fresh("xi"),
        amplitude: names.fresh("H"),
        phase: names.fresh("lambda"),
        transmissibility: names.fresh("T_R"),
    };
    let steady_state_named =
        named_steady_state(ctx, &labels, [&qs, &qc, &k0], &omega, &amplitude, &phase, &steady_state);
    let real_natural_frequency = db.sign() == Some(Sign::Positive);
    Some(ForcedResponse {
        coordinate: q,
        natural_frequency: p,
        real_natural_frequency,
        damping_ratio: zeta,
        forcing_frequency: omega,
        force_amplitude: q_amp,
        static_deflection: xs,
        frequency_ratio: xi,
        amplitude,
        phase,
        magnification,
        damped_resonance,
        peak_magnification,
        transmissibility,
        steady_state,
        class,
        resonance_condition: cond.into_option(),
        class_condition: class_cond.into_option(),
        labels,
        steady_state_named,
    })
}

/// `H*sin(Omega*t - lambda)` or `H*cos(Omega*t - lambda)` in `labels`' names, when the forcing
/// `[Q_s, Q_c, K]` is one sine or one cosine, and it is `steady` with `H`, `lambda` and
/// `Omega` substituted.
fn named_steady_state(
    ctx: &mut Ctx<'_>,
    labels: &Labels,
    [qs, qc, k0]: [&Expr; 3],
    omega: &Expr,
    amplitude: &Expr,
    phase: &Expr,
    steady: &Expr,
) -> Option<String> {
    if !ctx.is_zero(k0) {
        return None;
    }
    let shape = match (ctx.is_zero(qs), ctx.is_zero(qc)) {
        (false, true) => "sin",
        (true, false) => "cos",
        _ => return None,
    };
    let t = ctx.sys.time;
    let (h, lambda, w) = (&labels.amplitude, &labels.phase, &labels.forcing_frequency);
    let text = format!("{h}*{shape}({w}*{t} - {lambda})");
    let mut e = motus_expr::parse(&text).ok()?;
    e = e.subs(Symbol::new(h), amplitude).subs(Symbol::new(lambda), phase);
    e = e.subs(Symbol::new(w), omega);
    let scale = Expr::powi(steady.clone(), 2) + Expr::one();
    vanishes(ctx, &(e - steady), &scale).then_some(text)
}
