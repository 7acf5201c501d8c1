//! The linearisation about an equilibrium found numerically: a root at the parameter values,
//! so its matrices are numbers there and nothing symbolic is gained by substituting it. (The
//! exact path put the root's shortest decimal into `sin`/`cos` and carried products of those
//! rationals: entries of hundreds of digits, printed as such, and seconds per equilibrium.)
//!
//! The derivatives are taken symbolically, at rest (`q' = 0`), then evaluated in floating
//! point at the point: an entry that is zero at rest for every state stays an exact 0 (the
//! damping of a conservative system), the others are numbers. The class is read from the
//! eigenvalues with the margin of the floating-point path (`off_the_axis`): an
//! eigenvalue on or near the imaginary axis is not decided, except where the damping is
//! exactly zero, when the roots are `±sqrt(μ)` for the eigenvalues `μ` of the stiffness, and
//! distinct real `μ < 0` clear of 0 are small oscillations (case (a) of the table after
//! (6.105)).

use std::collections::BTreeMap;

use motus_expr::{Expr, Symbol};
use nalgebra::DMatrix;
use num_complex::Complex64;

use super::{Class, Linearization, eigenvalue_margin, off_the_axis, rounded, tidy};
use crate::AnalysisError;
use crate::linear::jacobian;
use crate::system::Ctx;

/// The linearisation about `point` (every coordinate a number), or `None` when an entry
/// cannot be evaluated there (a coordinate the point leaves free): the exact path decides.
pub(crate) fn linearize_numeric(
    ctx: &mut Ctx<'_>,
    point: &[(Symbol, f64)],
) -> Result<Option<Linearization>, AnalysisError> {
    let sys = ctx.sys;
    let coords = sys.coordinates.clone();
    let n = coords.len();
    let mut at: BTreeMap<Symbol, f64> = point.iter().copied().collect();
    for q in &coords {
        at.insert(q.derivative(), 0.0);
    }
    let mut lin = Linearization { numeric: true, ..Linearization::default() };
    let value = |ctx: &Ctx<'_>, e: &Expr| ctx.value_with(e, &at);
    for f in &sys.rhs {
        let Some(v) = value(ctx, f) else { return Ok(None) };
        if !v.is_finite() {
            lin.notes.push("the equations are singular here (a division by zero): not classified".to_owned());
            return Ok(Some(lin));
        }
    }
    let (k, p) = jacobian(ctx, &sys.rhs, &coords)?;
    let mut numeric = |m: &[Vec<Expr>]| -> Option<DMatrix<f64>> {
        let mut out = DMatrix::<f64>::zeros(n, n);
        for (i, row) in m.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                let mut rest = e.clone();
                for q in &coords {
                    rest = rest.subs(q.derivative(), &Expr::zero());
                }
                let rest = ctx.normal(&rest);
                out[(i, j)] = if rest.is_zero() { 0.0 } else { value(ctx, &rest)? };
            }
        }
        Some(out)
    };
    let (Some(mut kf), Some(mut pf)) = (numeric(&k), numeric(&p)) else { return Ok(None) };
    if let Some(m) = &sys.mass_matrix {
        let Some(m0) = numeric(m) else { return Ok(None) };
        let scale = m0.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let lu = m0.lu();
        let pivots = lu.u().diagonal();
        if !scale.is_finite() || pivots.iter().any(|d| !d.is_finite() || d.abs() <= 1e-13 * scale) {
            lin.notes.push("the mass matrix M is singular here: not classified".to_owned());
            return Ok(Some(lin));
        }
        // at rest `f = 0`, so the derivative of `M^-1 f` is `M^-1` times `f`'s
        kf = lu.solve(&kf).expect("a regular M");
        pf = lu.solve(&pf).expect("a regular M");
    }
    if kf.iter().chain(pf.iter()).any(|x| !x.is_finite()) {
        lin.notes.push("the equations are singular here (a division by zero): not classified".to_owned());
        return Ok(Some(lin));
    }
    let mut jac = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        jac[(i, n + i)] = 1.0;
        for j in 0..n {
            jac[(n + i, j)] = kf[(i, j)];
            jac[(n + i, n + j)] = pf[(i, j)];
        }
    }
    let eigenvalues: Vec<Complex64> = jac.complex_eigenvalues().iter().copied().collect();
    let margin = eigenvalue_margin(&eigenvalues);
    let undamped = pf.iter().all(|x| *x == 0.0);
    let (class, frequencies) = match off_the_axis(&eigenvalues, margin) {
        Some(class) => (Some(class), Vec::new()),
        None if undamped => small_oscillations(&kf, margin * margin),
        None => (None, Vec::new()),
    };
    lin.notes.push(match class {
        Some(_) => "linearised numerically at the numeric equilibrium (floating point, the class clear of the imaginary axis)".to_owned(),
        None => "linearised numerically at the numeric equilibrium: not decided, eigenvalues on or near the imaginary axis".to_owned(),
    });
    lin.class = class;
    lin.frequencies = frequencies.into_iter().map(|w| crate::system::number(rounded(w))).collect();
    lin.eigenvalues = tidy(eigenvalues);
    let entries = |m: &DMatrix<f64>| -> Vec<Vec<Expr>> {
        (0..n).map(|i| (0..n).map(|j| crate::system::number(rounded(m[(i, j)]))).collect()).collect()
    };
    if n == 1 {
        lin.alpha = Some(crate::system::number(rounded(-pf[(0, 0)])));
        lin.beta = Some(crate::system::number(rounded(-kf[(0, 0)])));
    }
    lin.stiffness = entries(&kf);
    lin.damping = entries(&pf);
    Ok(Some(lin))
}

/// No damping: the roots are `±sqrt(μ)` for each eigenvalue `μ` of the stiffness. Small
/// oscillations (infinitesimally stable) when every `μ` is real, below `-margin` and apart
/// from the others by more than it (a repeated `μ` needs its eigenvectors: not decided); the
/// frequencies `sqrt(-μ)`, in increasing order.
fn small_oscillations(k: &DMatrix<f64>, margin: f64) -> (Option<Class>, Vec<f64>) {
    let mu: Vec<Complex64> = k.complex_eigenvalues().iter().copied().collect();
    let scale = mu.iter().map(|z| z.norm()).fold(1.0f64, f64::max);
    let tol = margin.max(1e-9 * scale);
    if mu.iter().any(|z| z.im.abs() > tol || z.re > tol) {
        return (Some(Class::Unstable), Vec::new());
    }
    let mut re: Vec<f64> = mu.iter().map(|z| z.re).collect();
    re.sort_by(f64::total_cmp);
    let apart = re.windows(2).all(|w| w[1] - w[0] > tol);
    if !apart || re.iter().any(|x| *x >= -tol) {
        return (None, Vec::new());
    }
    let mut w: Vec<f64> = re.iter().map(|x| (-x).sqrt()).collect();
    w.sort_by(f64::total_cmp);
    (Some(Class::InfinitesimallyStable), w)
}
