//! Repairs of differential-equations 0.7: the dense output of DOP853 and DOPRI5, and BDF's
//! initial step size. Each is checked against closed forms in `tests/accuracy.rs`.

use crate::OdeSystem;
use crate::adapter::{Counted, Evaluation};

/// What the dense-output repairs need of the step `[a, b]` just accepted.
#[derive(Debug, Clone)]
pub(crate) struct StepEnds {
    pub(crate) a: f64,
    pub(crate) b: f64,
    pub(crate) y0: Vec<f64>,
    pub(crate) y1: Vec<f64>,
    pub(crate) f0: Vec<f64>,
    pub(crate) f1: Vec<f64>,
}

impl StepEnds {
    /// The normalised time `s = (t - a) / (b - a)`.
    pub(crate) fn s(&self, t: f64) -> f64 {
        (t - self.a) / (self.b - self.a)
    }
}

/// DOP853. Hairer's dense output is `P(s) = A(s) + E(s)`, with `A` the cubic Hermite part
/// (`cont[0..4]`) and `E(s) = s²(1-s)² conpar(s)`, `conpar = c4 + s(c5 + s1(c6 + s c7))`.
/// The library's Horner loop swaps `s` and `s1 = 1 - s` inside `conpar`, which gives
/// `P_lib(s) = A(s) + E(1 - s)`. Hence `P(s) = P_lib(1 - s) + A(s) - A(1 - s)`, and this is
/// `A(s) - A(1 - s) = (2s - 1) [d + s(1-s)(2d - h(f0 + f1))]` with `d = y1 - y0`.
/// The caller evaluates `P_lib` at the mirrored time `a + b - t`.
pub(crate) fn dop853_mirror_correction(ends: &StepEnds, s: f64) -> Vec<f64> {
    let h = ends.b - ends.a;
    let w = s * (1.0 - s);
    (0..ends.y0.len())
        .map(|i| {
            let d = ends.y1[i] - ends.y0[i];
            (2.0 * s - 1.0) * (d + w * (2.0 * d - h * (ends.f0[i] + ends.f1[i])))
        })
        .collect()
}

/// DOPRI5. The library stores Shampine's dense-output weights in row 0 of its `bi` table but
/// reads row 4, so its fifth coefficient is zero and its interpolant is the cubic Hermite one
/// (order 3 instead of 4). Hairer's coefficient is
/// `cont4 = h (d1 k1 + d3 k3 + d4 k4 + d5 k5 + d6 k6 + d7 f(t + h, y1))`
/// and `P(s) = P_lib(s) + s²(1-s)² cont4`. `calls` are the evaluations of the step in the order
/// the library makes them (stages 2 to 7, then the derivative at the new point), `h` the step.
pub(crate) fn dopri5_cont4(ends: &StepEnds, h: f64, calls: &[Evaluation]) -> Option<Vec<f64>> {
    const C: [f64; 6] = [0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
    const D1: f64 = -12715105075.0 / 11282082432.0;
    const D3: f64 = 87487479700.0 / 32700410799.0;
    const D4: f64 = -10690763975.0 / 1880347072.0;
    const D5: f64 = 701980252875.0 / 199316789632.0;
    const D6: f64 = -1453857185.0 / 822651844.0;
    const D7: f64 = 69997945.0 / 29380423.0;
    // Check that the recorded calls are the stages, at the times the library computes them.
    let stages_match = calls.len() == 7
        && C.iter().zip(calls).all(|(c, e)| e.t == ends.a + c * h)
        && calls[6].t == ends.a + h;
    if !stages_match {
        return None;
    }
    let k = |j: usize| &calls[j - 2].f; // stage j (Hairer's numbering) is call j - 2
    Some(
        (0..ends.y0.len())
            .map(|i| {
                h * (D1 * ends.f0[i]
                    + D3 * k(3)[i]
                    + D4 * k(4)[i]
                    + D5 * k(5)[i]
                    + D6 * k(6)[i]
                    + D7 * ends.f1[i])
            })
            .collect(),
    )
}

/// The derivative at `(t, y)`: the last recorded evaluation there if the library made one
/// (the explicit methods evaluate it after accepting a step), else a new (counted) evaluation.
pub(crate) fn derivative_at<S: OdeSystem + ?Sized>(ode: &Counted<'_, S>, t: f64, y: &[f64]) -> Vec<f64> {
    let recorded = ode.recording().and_then(|recording| {
        let recording = recording.borrow();
        recording.as_slice().iter().rev().find(|e| e.t == t && e.y == y).map(|e| e.f.clone())
    });
    recorded.unwrap_or_else(|| ode.eval(t, y))
}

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
