//! Repair of differential-equations 0.7: BDF's initial step size (checked against closed
//! forms in `tests/accuracy.rs`).

use crate::OdeSystem;
use crate::adapter::Counted;

/// BDF's initial step. The library estimates it as `(0.01 / ‖f'‖)^(1/order)` with order 1,
/// i.e. as if the local error of backward Euler were `O(h)`; on a stiff start this gives steps
/// like 1e-17 and an immediate step-size failure. This is SciPy's `select_initial_step` with
/// the exponent `1/(order + 1)` for the `O(h²)` local error, on RMS norms (2 evaluations).
pub(crate) fn bdf_initial_step<S: OdeSystem + ?Sized>(
    ode: &Counted<'_, S>,
    (t0, t_end): (f64, f64),
    y0: &[f64],
    (rtol, atol): (f64, f64),
    max_step: Option<f64>,
) -> f64 {
    let upper = (t_end - t0).min(max_step.unwrap_or(f64::INFINITY));
    let scale: Vec<f64> = y0.iter().map(|y| atol + rtol * y.abs()).collect();
    let rms =
        |v: &[f64]| (v.iter().zip(&scale).map(|(x, s)| (x / s).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
    let f0 = ode.eval(t0, y0);
    let (d0, d1) = (rms(y0), rms(&f0));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(upper);
    let y1: Vec<f64> = y0.iter().zip(&f0).map(|(y, f)| y + h0 * f).collect();
    let f1 = ode.eval(t0 + h0, &y1);
    let df: Vec<f64> = f1.iter().zip(&f0).map(|(a, b)| a - b).collect();
    let d2 = rms(&df) / h0;
    let h1 = if d1 <= 1e-15 && d2 <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).sqrt() };
    // The library's BDF fails on steps below 10 eps (|t| + 1).
    let floor = 100.0 * f64::EPSILON * (t0.abs() + 1.0);
    (100.0 * h0).min(h1).min(upper).max(floor.min(upper))
}
