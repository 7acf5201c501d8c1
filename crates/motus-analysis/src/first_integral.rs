//! First integrals of one autonomous coordinate (§6.13.1): `x'' = F(x) + G(x)*x'^2` is
//! (6.98a) `q(x)*x'' + q'(x)/2*x'^2 = g(x)` with the integrating factor `q = exp(-2∫G dx)` and
//! `g = q*F`, so (6.98c) `q(x)*x'^2 = 2∫g dx + C = p(x)`, the constant from the initial state;
//! (6.98d) `v(x)^2 = p(x)/q(x)`. Both integrals are taken in closed form by [`crate::integrate`]
//! and the result is checked: `d(v^2)/dx = 2*F + 2*G*v^2` by the normal form and numerically,
//! and `v^2(x0) = x0'^2`. Then the turning points and the period (6.99g) ([`crate::quadrature`]).

use std::collections::BTreeMap;

use motus_expr::{Expr, Func, Symbol};

use crate::integrate::{antiderivative, log_derivative_factor};
use crate::quadrature::{self, NoPeriod};
use crate::system::{Ctx, System};

/// The first integral of a one-coordinate equation and what follows from it at the initial
/// state.
#[derive(Clone, Debug)]
pub struct FirstIntegral {
    pub coordinate: Symbol,
    /// `q(x)` of (6.98a), the integrating factor `exp(-2∫G dx)` (1 without an `x'^2` term).
    pub factor: Expr,
    /// `p(x)` of (6.98c), its constant fixed by the initial state.
    pub p: Expr,
    /// `v(x)^2 = p(x)/q(x)` (6.98d).
    pub v_squared: Expr,
    /// The turning points `a < b` around the initial state and the period (6.99g), or why not.
    pub motion: Result<Oscillation, String>,
}

/// An oscillation between two turning points.
#[derive(Clone, Debug, PartialEq)]
pub struct Oscillation {
    pub turning_points: (f64, f64),
    pub period: f64,
}

/// Sample points for the numeric checks around `x0` (positive ones included, for `log`).
fn samples(x0: f64) -> Vec<f64> {
    let s = x0.abs().max(1.0);
    [0.13, -0.29, 0.41, -0.07, 0.73].iter().flat_map(|d| [x0 + d * s, x0 * (1.0 + d)]).collect()
}

/// `x'' = F(x) + G(x)*x'^2` reduced: the integrating factor `q` and `g = 2*q*F`, with the
/// initial state.
struct Reduced {
    x: Symbol,
    big_f: Expr,
    big_g: Expr,
    factor: Expr,
    g: Expr,
    x0: Expr,
    v0: Expr,
    points: Vec<f64>,
}

fn reduced(ctx: &mut Ctx<'_>, system: &System) -> Result<Reduced, String> {
    if system.coordinates.len() != 1 {
        return Err(format!(
            "a first integral (6.98c) is formed for one coordinate; this model has {}",
            system.coordinates.len()
        ));
    }
    let x = system.coordinates[0];
    let w = x.derivative();
    let f = ctx.normal(&system.rhs[0]);
    if f.contains(system.time) {
        return Err(format!("{x}'' depends on `{}`: no first integral of (6.98a)", system.time));
    }
    let big_f = ctx.normal(&f.subs(w, &Expr::zero()));
    let big_g = ctx.normal(&((&f - &big_f) / Expr::powi(Expr::sym(w), 2)));
    if big_g.contains(w) || big_g.contains_undefined() || big_f.contains_undefined() {
        return Err(format!(
            "{x}'' is not of the form F({x}) + G({x})*{x}'^2 of (6.98a) (it depends on {x}' otherwise, e.g. damping)"
        ));
    }
    let x0 = system.initial_value(x);
    let v0 = system.initial_value(w);
    let values = ctx.values.clone();
    let x0_value = ctx.value(&x0).unwrap_or(0.0);
    let points = samples(x0_value);
    let factor = if big_g.is_zero() {
        Expr::one()
    } else {
        let minus_2g = ctx.normal(&(Expr::int(-2) * &big_g));
        match antiderivative(&mut ctx.norm, &minus_2g, x, &values, &points) {
            Some(exponent) => ctx.normal(&Expr::call1(Func::Exp, exponent)),
            None => {
                let readable = ctx.simplify(&minus_2g);
                log_derivative_factor(&mut ctx.norm, &minus_2g, &readable, x, &values, &points).ok_or_else(|| {
                    format!("no elementary antiderivative found for -2*G = {readable} (the integrating factor of (6.98a))")
                })?
            }
        }
    };
    let g = ctx.normal(&(Expr::int(2) * &big_f * &factor));
    Ok(Reduced { x, big_f, big_g, factor, g, x0, v0, points })
}

/// The first integral of `system` when it has one coordinate and `x''` is `F(x) + G(x)*x'^2`;
/// otherwise why not, in one line.
pub fn first_integral(system: &System) -> Result<FirstIntegral, String> {
    let mut ctx = Ctx::new(system);
    let Reduced { x, big_f, big_g, factor, g, x0, v0, points } = reduced(&mut ctx, system)?;
    let values = ctx.values.clone();
    let big_p = antiderivative(&mut ctx.norm, &g, x, &values, &points)
        .ok_or_else(|| format!("no elementary antiderivative found for 2*q*F = {}", ctx.simplify(&g)))?;
    let p = &big_p - big_p.subs(x, &x0) + Expr::powi(v0.clone(), 2) * factor.subs(x, &x0);
    let v_squared = ctx.normal(&(&p / &factor));
    check(&mut ctx, x, &v_squared, &big_f, &big_g, &x0, &v0, &points)?;
    let motion = oscillation(&ctx, x, &v_squared, &x0).map_err(|e| e.to_string());
    Ok(FirstIntegral {
        coordinate: x,
        factor: ctx.simplify(&factor),
        p: ctx.simplify(&p),
        v_squared: ctx.simplify(&v_squared),
        motion,
    })
}

/// `d(v^2)/dx = 2*F + 2*G*v^2` and `v^2(x0) = v0^2`, exactly and numerically.
#[allow(clippy::too_many_arguments)]
fn check(
    ctx: &mut Ctx<'_>,
    x: Symbol,
    v2: &Expr,
    big_f: &Expr,
    big_g: &Expr,
    x0: &Expr,
    v0: &Expr,
    points: &[f64],
) -> Result<(), String> {
    let failed = || "the first integral did not check (d(v^2)/dx = 2*F + 2*G*v^2)".to_owned();
    let residual = v2.diff(x).map_err(|_| failed())? - Expr::int(2) * big_f - Expr::int(2) * big_g * v2;
    if !ctx.is_zero(&residual) || !ctx.is_zero(&(v2.subs(x, x0) - Expr::powi(v0.clone(), 2))) {
        return Err(failed());
    }
    let residual_terms =
        [v2.diff(x).map_err(|_| failed())?, Expr::int(2) * big_f + Expr::int(2) * big_g * v2];
    let mut compared = 0;
    for &at in points {
        let extra = BTreeMap::from([(x, at)]);
        if let (Some(a), Some(b)) =
            (ctx.value_with(&residual_terms[0], &extra), ctx.value_with(&residual_terms[1], &extra))
        {
            if (a - b).abs() > 1e-9 * (1.0 + a.abs().max(b.abs())) {
                return Err(failed());
            }
            compared += 1;
        }
    }
    if compared == 0 && !ctx.values.is_empty() {
        return Err(
            "the first integral could not be checked numerically (undefined at every sample)".to_owned()
        );
    }
    Ok(())
}

fn oscillation(ctx: &Ctx<'_>, x: Symbol, v2: &Expr, x0: &Expr) -> Result<Oscillation, NoPeriod> {
    let Some(x0) = ctx.value(x0) else {
        return Err(NoPeriod::Quadrature("the parameters or the initial state have no values".to_owned()));
    };
    if !v2.contains(x) {
        return Err(NoPeriod::Uniform);
    }
    let v = |at: f64| ctx.value_with(v2, &BTreeMap::from([(x, at)]));
    let (a, b) = quadrature::turning_points(&v, x0)?;
    let period = quadrature::period(&v, a, b)?;
    Ok(Oscillation { turning_points: (a, b), period })
}

/// When `q` is elementary but `2*q*F` has no elementary antiderivative, the turning points and
/// the period (6.99g) from the energy relation evaluated by quadrature:
/// `v(x)^2 = (x0'^2*q(x0) + ∫_{x0}^{x} 2*q*F ds)/q(x)`, the integral by Gauss-Legendre panels
/// ([`quadrature::integral`]). `None` when the closed form exists or does not apply.
pub fn period_by_quadrature(system: &System) -> Option<Result<Oscillation, String>> {
    let mut ctx = Ctx::new(system);
    let Reduced { x, factor, g, x0, v0, points, .. } = reduced(&mut ctx, system).ok()?;
    let values = ctx.values.clone();
    if antiderivative(&mut ctx.norm, &g, x, &values, &points).is_some() {
        return None;
    }
    let (Some(x0), Some(v0)) = (ctx.value(&x0), ctx.value(&v0)) else {
        return Some(Err("the parameters or the initial state have no values".to_owned()));
    };
    let at = |e: &Expr, s: f64| ctx.value_with(e, &BTreeMap::from([(x, s)]));
    let start = at(&factor, x0).map(|q0| v0 * v0 * q0);
    let v = |s: f64| -> Option<f64> {
        let work = quadrature::integral(&|u| at(&g, u), x0, s)?;
        Some((start? + work) / at(&factor, s)?)
    };
    let motion = quadrature::turning_points(&v, x0)
        .and_then(|(a, b)| Ok(Oscillation { turning_points: (a, b), period: quadrature::period(&v, a, b)? }));
    Some(motion.map_err(|e| e.to_string()))
}
