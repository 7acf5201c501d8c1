//! First integrals of the separable form `x'' = f(x)*g(x')` (§6.13.1's reduction where `x''`
//! is not linear in `x'^2`): with `x'' = v*dv/dx` the equation separates, `v/g(v) dv =
//! f(x) dx`, so `H(x') = Φ(x) + C` with `H = ∫ v/g(v) dv`, `Φ = ∫ f dx` (both by
//! [`crate::integrate`], in closed form) and `C = H(x0') - Φ(x0)`. The split and the relation
//! are checked by the normal form and numerically: `F = f*g`, and `d/dt (H(x') - Φ(x)) =
//! H'(x')*F - f*x' = 0`.
//!
//! The turning points are where `x' = 0` is reached, `Φ(x) + C = H(0)`; this needs `g(0) > 0`,
//! which the split makes `g(0) = 1` whenever `F(x, 0)` is not zero. Between them `x'` is
//! solved from `H(x') - H(0) = Φ(x) + C - H(0)` on each side of 0 (bisection: `H` rises
//! away from 0 while `g > 0`), and the period is `τ = ∫_a^b dx/x'₊ + ∫_a^b dx/|x'₋|` (6.99g's
//! quadrature; the two branches differ when `g` is not even).

use std::cell::RefCell;
use std::collections::BTreeMap;

use motus_expr::{Expr, Symbol};

use crate::first_integral::Oscillation;
use crate::integrate::antiderivative;
use crate::quadrature;
use crate::system::{Ctx, System};

/// `x'' = f(x)*g(x')` and its first integral `H(x') = Φ(x) + C`, with what follows from it at
/// the initial state.
#[derive(Clone, Debug)]
pub struct SeparableIntegral {
    pub coordinate: Symbol,
    /// `f(x)`: `x''` at `x' = 0` (so `g(0) = 1`), or at `x' = 1` where that is zero.
    pub f: Expr,
    /// `g(x')`.
    pub g: Expr,
    /// `H(x') = ∫ x'/g(x') dx'`.
    pub h: Expr,
    /// `Φ(x) = ∫ f(x) dx`.
    pub phi: Expr,
    /// `C = H(x0') - Φ(x0)`, from the initial state.
    pub constant: Expr,
    /// The turning points and the period, or why there are none.
    pub motion: Result<Oscillation, String>,
}

/// Sample points around `at` for the numeric checks.
fn samples(at: f64) -> Vec<f64> {
    let s = at.abs().max(1.0);
    [0.13, -0.29, 0.41, -0.07, 0.73, -0.53].iter().flat_map(|d| [at + d * s, at * (1.0 + d)]).collect()
}

/// The first integral of a one-coordinate autonomous `x'' = f(x)*g(x')`; otherwise why not, in
/// one line.
pub fn separable_first_integral(system: &System) -> Result<SeparableIntegral, String> {
    if system.coordinates.len() != 1 || system.mass_matrix.is_some() {
        return Err(format!(
            "a separable first integral is formed for one coordinate; this model has {}",
            system.coordinates.len()
        ));
    }
    let x = system.coordinates[0];
    let w = x.derivative();
    let mut ctx = Ctx::new(system);
    let big_f = ctx.normal(&system.rhs[0]);
    if big_f.contains(system.time) {
        return Err(format!("{x}'' depends on `{}`", system.time));
    }
    let x0 = system.initial_value(x);
    let v0 = system.initial_value(w);
    let x_points = samples(ctx.value(&x0).unwrap_or(0.0));
    let v_points = samples(ctx.value(&v0).unwrap_or(0.0));
    let not_separable = || format!("{x}'' is not a product f({x})*g({x}')");
    let (f, g) = split(&mut ctx, &big_f, x, w, &x_points, &v_points).ok_or_else(not_separable)?;
    let values = ctx.values.clone();
    // from the readable `g` (the factoring pass): the normal form of `x'/g` then keeps `g`'s
    // powers whole, where the expanded `g` would spread a root over a sum
    let g = ctx.simplify(&g);
    let v_over_g = Expr::sym(w) / &g;
    let h = antiderivative(&mut ctx.norm, &v_over_g, w, &values, &v_points).ok_or_else(|| {
        format!("{x}'' = f*g with g = {}, and no elementary antiderivative found for {w}/g", ctx.simplify(&g))
    })?;
    let phi = antiderivative(&mut ctx.norm, &f, x, &values, &x_points).ok_or_else(|| {
        format!("{x}'' = f*g with f = {}, and no elementary antiderivative found for f", ctx.simplify(&f))
    })?;
    check(&mut ctx, &big_f, &h, &phi, x, w, &x_points, &v_points)?;
    let constant = ctx.normal(&(h.subs(w, &v0) - phi.subs(x, &x0)));
    let motion = oscillation(&ctx, x, w, &g, &h, &phi, &constant, &x0);
    Ok(SeparableIntegral {
        coordinate: x,
        f: ctx.simplify(&f),
        g: ctx.simplify(&g),
        h: ctx.simplify(&h),
        phi: ctx.simplify(&phi),
        constant: ctx.simplify(&constant),
        motion,
    })
}

/// `F = f(x)*g(x')` with `f = F(x, s)` for `s = 0` (then `g(0) = 1`) or `s = 1`, `g = F/f`
/// free of `x` by the normal form, and `F = f*g` at sample points.
fn split(
    ctx: &mut Ctx<'_>,
    big_f: &Expr,
    x: Symbol,
    w: Symbol,
    x_points: &[f64],
    v_points: &[f64],
) -> Option<(Expr, Expr)> {
    if !big_f.contains(w) {
        return None;
    }
    for s in [0, 1] {
        let f = ctx.normal(&big_f.subs(w, &Expr::int(s)));
        if f.is_zero() || f.contains_undefined() || f.contains(w) {
            continue;
        }
        let g = ctx.normal(&(big_f / &f));
        if g.contains(x) || g.contains_undefined() || !ctx.is_zero(&(big_f - &f * &g)) {
            continue;
        }
        let mut compared = 0;
        let mut agrees = true;
        for &at_x in x_points {
            for &at_v in v_points {
                let extra = BTreeMap::from([(x, at_x), (w, at_v)]);
                if let (Some(a), Some(b)) =
                    (ctx.value_with(big_f, &extra), ctx.value_with(&(&f * &g), &extra))
                {
                    agrees &= (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
                    compared += 1;
                }
            }
        }
        if agrees && (compared > 0 || ctx.values.is_empty()) {
            return Some((f, g));
        }
    }
    None
}

/// `d/dt (H(x') - Φ(x)) = H'(x')*F - Φ'(x)*x' = 0` along the equation, exactly and at sample
/// points (some must compare when the parameters have values).
#[allow(clippy::too_many_arguments)]
fn check(
    ctx: &mut Ctx<'_>,
    big_f: &Expr,
    h: &Expr,
    phi: &Expr,
    x: Symbol,
    w: Symbol,
    x_points: &[f64],
    v_points: &[f64],
) -> Result<(), String> {
    let failed = || "the separable first integral did not check (d/dt (H(x') - Phi(x)) = 0)".to_owned();
    let along = h.diff(w).map_err(|_| failed())? * big_f;
    let work = phi.diff(x).map_err(|_| failed())? * Expr::sym(w);
    if !ctx.is_zero(&(&along - &work)) {
        return Err(failed());
    }
    let mut compared = 0;
    for &at_x in x_points {
        for &at_v in v_points {
            let extra = BTreeMap::from([(x, at_x), (w, at_v)]);
            if let (Some(a), Some(b)) = (ctx.value_with(&along, &extra), ctx.value_with(&work, &extra)) {
                if (a - b).abs() > 1e-9 * (1.0 + a.abs().max(b.abs())) {
                    return Err(failed());
                }
                compared += 1;
            }
        }
    }
    if compared == 0 && !ctx.values.is_empty() {
        return Err(
            "the separable first integral could not be checked numerically (undefined at every sample)"
                .to_owned(),
        );
    }
    Ok(())
}

/// The `x'` on the side `dir` (±1) of 0 with `D(x') = H(x') - H(0) = e > 0`: `D` rises away
/// from 0 while `g > 0`, so bisection from a bracket found by doubling; `None` when `D` stays
/// below `e` (bounded `H`: `x'` grows without bound) or the root does not check.
fn solve_rate(d: &dyn Fn(f64) -> Option<f64>, e: f64, dir: f64) -> Option<f64> {
    let mut hi = 1.0;
    let mut doublings = 0;
    while let Some(y) = d(dir * hi) {
        if y >= e {
            break;
        }
        hi *= 2.0;
        doublings += 1;
        if doublings > 1100 || !hi.is_finite() {
            return None;
        }
    }
    let mut lo = 0.0;
    loop {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        match d(dir * mid) {
            Some(y) if y < e => lo = mid,
            _ => hi = mid,
        }
    }
    // at the edge of `H`'s domain the bisection ends short of `e`
    let at = d(dir * lo)?;
    ((e - at).abs() <= 1e-8 * (e + 1.0)).then_some(dir * lo)
}

#[allow(clippy::too_many_arguments)]
fn oscillation(
    ctx: &Ctx<'_>,
    x: Symbol,
    w: Symbol,
    g: &Expr,
    h: &Expr,
    phi: &Expr,
    constant: &Expr,
    x0: &Expr,
) -> Result<Oscillation, String> {
    let no_values = || "the parameters or the initial state have no values".to_owned();
    let (Some(x0), Some(c)) = (ctx.value(x0), ctx.value(constant)) else { return Err(no_values()) };
    let at_rate = |e: &Expr, v: f64| ctx.value_with(e, &BTreeMap::from([(w, v)]));
    let g0 = at_rate(g, 0.0);
    if !g0.is_some_and(|g0| g0 > 0.0) {
        let g0 = g0.map_or_else(|| "undefined".to_owned(), crate::format_number);
        return Err(format!(
            "g({x}') is not positive at {x}' = 0 (g(0) = {g0}): {x}' = 0 is not reached, so there is no turning point and the period (6.99g) does not apply"
        ));
    }
    let h0 = at_rate(h, 0.0).ok_or_else(no_values)?;
    // E(x) = Φ(x) + C - H(0) = H(x') - H(0): positive while moving, zero at a turning point
    let energy = |at: f64| Some(ctx.value_with(phi, &BTreeMap::from([(x, at)]))? + c - h0);
    let (a, b) = quadrature::turning_points(&energy, x0).map_err(|e| e.to_string())?;
    let rise = |v: f64| Some(at_rate(h, v)? - h0);
    let positive_g = |v: f64| at_rate(g, v).is_some_and(|g| g > 0.0);
    let unsolved: RefCell<Option<f64>> = RefCell::new(None);
    // 1/x'₊ + 1/|x'₋| = 2/m with m the harmonic mean of the two speeds: `period` integrates
    // 2*∫ dx/√(m^2)
    let mean_squared = |at: f64| -> Option<f64> {
        let e = energy(at)?;
        if e <= 0.0 {
            return Some(e);
        }
        let up = solve_rate(&rise, e, 1.0).filter(|v| positive_g(*v));
        let down = solve_rate(&rise, e, -1.0).filter(|v| positive_g(*v));
        let (Some(up), Some(down)) = (up, down) else {
            unsolved.borrow_mut().get_or_insert(at);
            return None;
        };
        let m = 2.0 * up * -down / (up - down);
        Some(m * m)
    };
    let period = quadrature::period(&mean_squared, a, b).map_err(|e| match *unsolved.borrow() {
        Some(at) => format!(
            "{x}' cannot be solved from H({x}') = Phi({x}) + C at {x} = {} (H bounded there or g not positive: {x}' grows without bound), so the period (6.99g) does not apply",
            crate::format_number(at)
        ),
        None => e.to_string(),
    })?;
    Ok(Oscillation { turning_points: (a, b), period })
}
