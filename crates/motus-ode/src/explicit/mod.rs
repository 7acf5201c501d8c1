//! The explicit methods (DOP853, DOPRI5): our own Runge–Kutta stepper with SciPy's step-size
//! controller, and its step loop with output and events.
//!
//! The controller is SciPy's `solve_ivp` one (`scipy/integrate/_ivp/rk.py`), so that a solve
//! costs no more evaluations than SciPy's at the same tolerances: the error norm is the RMS norm
//! of the error estimate scaled by `atol + rtol max(|y|, |y_new|)` (for DOP853 Hairer's
//! combination of the order-5 and order-3 estimates), a step is accepted if the norm is below 1,
//! and the next step is `h · min(10, 0.9 err^(-1/(q+1)))` after an accepted step (at most `h`
//! right after a rejection) and `h · max(0.2, 0.9 err^(-1/(q+1)))` after a rejected one, with `q`
//! the order of the error estimate (7 for DOP853, 4 for DOPRI5). The initial step is SciPy's
//! `select_initial_step` (one evaluation besides `f(t0, y0)`).
//!
//! Differences from SciPy, each saving evaluations: DOP853 evaluates `f(t + h, y_new)` (the
//! first stage of the next step) only once a step is accepted, since its error estimate does not
//! use it (11 evaluations per rejected attempt instead of 12); the dense output's extra stages
//! (3 for DOP853, none for DOPRI5) are evaluated only when a row or an event needs the state
//! strictly inside the step (SciPy evaluates them for every step with an output time in
//! `(t, t + h]`, the step's end included); the last step is stretched by up to 1% to land on
//! `t_end` rather than leave a sliver (as Hairer's codes do; SciPy clips the step instead); an
//! attempt stops at its first non-finite derivative and counts as rejected with the smallest
//! factor. The step sizes otherwise follow SciPy's formulas, but not its rounding (NumPy sums the
//! stages in another order), which matters where the error estimate is rounding noise: after a
//! tiny initial step, a solve may take a step more or less than SciPy's.
//!
//! Every buffer is allocated once per solve: the stages (12 + 1 + 3 for DOP853), the states,
//! and the dense-output coefficients.

use crate::adapter::NonFinite;
use crate::output::{Events, Recorder, Target, step_to};
use crate::solve::{Stats, StopInfo};
use crate::tableau::ErrorEstimate;
use crate::{Event, Method, OdeSystem, Options, SolveError};

/// `$body` once for every constant `$i` in `$from..$to` (at most 16), `$to` a constant
/// expression: a loop over the stages unrolled, so that the stage's row of the tableau is a
/// constant in `$body`.
macro_rules! unrolled {
    ($i:ident in $from:literal..$to:expr => $body:block) => {
        const { assert!($to <= 16, "unrolled! covers the indices 0..16 only") };
        unrolled!(@each $i, $from, $to, $body, 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15)
    };
    (@each $i:ident, $from:expr, $to:expr, $body:block, $($k:literal)*) => {
        $(
            #[allow(clippy::reversed_empty_ranges, clippy::absurd_extreme_comparisons)]
            if $from <= $k && $k < $to {
                const $i: usize = $k;
                $body
            }
        )*
    };
}

mod dense;
mod kernels;
mod stepper;

#[cfg(test)]
mod nan_tests;

use dense::Dense;
#[cfg(test)]
pub(crate) use kernels::dense_increment;
use kernels::dim;
use stepper::{Dop853Tableau, Dopri5Tableau, Rhs, Stepper, Tableau};

/// SciPy's factors (`rk.py`).
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// Hairer's stiffness test: run every `STIFFNESS_PERIOD` accepted steps (and at every step
/// while it keeps finding `h λ` beyond the stability boundary); `STIFF_COUNT` findings give up,
/// `NON_STIFF_COUNT` in a row below the boundary reset the count.
const STIFFNESS_PERIOD: usize = 100;
const STIFF_COUNT: usize = 15;
const NON_STIFF_COUNT: usize = 6;

/// Whether `method` is one of the explicit methods solved here.
pub(crate) fn is_explicit(method: Method) -> bool {
    matches!(method, Method::Dop853 | Method::Dopri5)
}

/// `err^(-1/q)`, the controller's factor before safety and bounds: three square roots for
/// DOP853's `q = 8` (a third of the time of `powf`, which would dominate a small system's step).
#[inline]
fn inverse_root(err: f64, q: i32) -> f64 {
    if q == 8 { 1.0 / err.sqrt().sqrt().sqrt() } else { err.powf(-1.0 / q as f64) }
}

/// Hairer's stiffness test, as a count of findings.
#[derive(Default)]
struct Stiffness {
    stiff: usize,
    non_stiff: usize,
}

/// A stop condition that becomes true where the equations stop being defined (`stop_when =
/// "x < 0"` with a force `sqrt(x)`): every attempt across the edge meets a non-finite
/// derivative, the steps shrink towards it until they underflow, and no accepted step reaches
/// the condition. Then the events are watched on the first-order extrapolation `y + (s - t) f(t,
/// y)` over the last failed attempt `(t, t + h]` (a few ulps of `t`: its error, of order `h²`,
/// is far below the tolerances) and the stop is located on it as on a step's dense output.
/// `None` when no condition becomes true there (the solve then fails with the non-finite
/// derivative).
fn stop_at_domain_edge(
    events: &mut Events<'_>,
    out: &mut Recorder,
    t: f64,
    y: &[f64],
    f: &[f64],
    h: f64,
) -> Result<Option<StopInfo>, SolveError> {
    if h.is_nan() || h <= 0.0 {
        return Ok(None);
    }
    let mut state = |s: f64, o: &mut [f64]| -> Result<(), SolveError> {
        for ((o, y), f) in o.iter_mut().zip(y).zip(f) {
            *o = y + (s - t) * f;
        }
        Ok(())
    };
    let b = t + h;
    let mut yb = vec![0.0; y.len()];
    state(b, &mut yb)?;
    if yb.iter().any(|v| !v.is_finite()) {
        return Ok(None);
    }
    events.stop((t, b), &yb, &mut state, out)
}

/// Solves with an explicit method (the options are valid, `y0` finite and of the system's size),
/// the rows to `sink`; `stats` holds the counts whatever the outcome.
pub(crate) fn solve<S: OdeSystem + ?Sized>(
    system: &S,
    y0: &[f64],
    o: &Options,
    events: &[Event],
    target: Target<'_>,
    stats: &mut Stats,
) -> Result<Option<StopInfo>, SolveError> {
    let mut rhs = Rhs { system, evaluations: 0 };
    *stats = Stats { rejected: Some(0), lu_decompositions: Some(0), ..Stats::default() };
    let args = (&mut rhs, y0, o, events, target, &mut *stats);
    let result = match o.method {
        Method::Dop853 => solve_pair::<S, Dop853Tableau>(args),
        Method::Dopri5 => solve_pair::<S, Dopri5Tableau>(args),
        Method::Radau5 | Method::Bdf => unreachable!("{} is not an explicit method", o.method),
    };
    stats.rhs_evaluations = rhs.evaluations;
    result
}

/// `solve` with pair `T`, for the number of components of `y0`.
fn solve_pair<S: OdeSystem + ?Sized, T: Tableau>(
    args: Args<'_, '_, '_, S>,
) -> Result<Option<StopInfo>, SolveError> {
    match args.1.len() {
        1 => solve_n::<S, T, 1>(args),
        2 => solve_n::<S, T, 2>(args),
        3 => solve_n::<S, T, 3>(args),
        4 => solve_n::<S, T, 4>(args),
        6 => solve_n::<S, T, 6>(args),
        8 => solve_n::<S, T, 8>(args),
        _ => solve_n::<S, T, 0>(args),
    }
}

/// What `solve_n` works on.
type Args<'a, 'r, 'k, S> =
    (&'r mut Rhs<'a, S>, &'r [f64], &'r Options, &'r [Event], Target<'k>, &'r mut Stats);

/// `solve` with pair `T` for `N` components (`N = 0`: any number).
fn solve_n<S: OdeSystem + ?Sized, T: Tableau, const N: usize>(
    (rhs, y0, o, events, target, stats): Args<'_, '_, '_, S>,
) -> Result<Option<StopInfo>, SolveError> {
    let method = o.method;
    let pair = Stepper::<T, N>::PAIR;
    debug_assert!(N == 0 || N == y0.len());
    let n = dim::<N>(y0.len());
    let mut st = Stepper::<T, N>::new(y0);
    // The start needs finite derivatives (at t0 and at the step-size probe).
    rhs.eval(o.t0, y0, st.stage_mut(0))?;
    let mut h_abs = match o.h0 {
        Some(h0) => h0,
        None => st.initial_step(rhs, o)?,
    };
    let max_step = o.max_step.unwrap_or(f64::INFINITY);

    let mut out = Recorder::new(n, o, target);
    out.push(o.t0, y0)?;
    let mut events = Events::new(events, o.t0, y0);

    let mut attempts = 0;
    // The largest value met in an attempt whose derivatives were all finite but whose state or
    // error norm was not (the numbers overflow): reported if the step size then underflows.
    let mut overflow: Option<(f64, usize, f64)> = None;
    // Non-finite derivative of the last rejected attempts, reported if the step size then
    // underflows.
    let mut rejected_non_finite: Option<NonFinite> = None;
    // The size of the last attempt that met a non-finite derivative.
    let mut failed_h = 0.0;
    // SciPy does not enlarge the step right after a rejection.
    let mut after_rejection = false;
    let mut stiffness = Stiffness::default();
    let mut stop = None;
    let mut t = o.t0;
    loop {
        let mut h = h_abs.min(max_step);
        // As in Hairer's codes, stretch a step by up to 1% rather than leave a sliver (but not
        // beyond max_step).
        let last = t + 1.01 * h >= o.t_end && o.t_end - t <= max_step;
        if last {
            h = step_to(t, o.t_end);
        }
        // Hairer's test: a step below 10 ulps of t no longer changes the stage times.
        if h.is_nan() || h <= 10.0 * f64::EPSILON * t.abs() {
            if rejected_non_finite.is_some()
                && let Some(s) =
                    stop_at_domain_edge(&mut events, &mut out, t, &st.y[..n], st.stage(0), failed_h)?
            {
                stop = Some(s);
                break;
            }
            if let Some(nf) = rejected_non_finite {
                return Err(nf.into());
            }
            let overflow = overflow.or_else(|| {
                overflowing(&st.y[..n], st.stage(0), (o.rtol, o.atol)).map(|(_, c, v)| (t, c, v))
            });
            return Err(match overflow {
                Some((t_over, component, value)) => SolveError::Overflow { t: t_over, component, value },
                None => SolveError::StepSizeUnderflow { t },
            });
        }
        if attempts == o.max_steps {
            return Err(SolveError::TooManySteps { t, max_steps: o.max_steps });
        }
        attempts += 1;

        let err = st.attempt(rhs, t, h, (o.rtol, o.atol)).unwrap_or_else(|nf| {
            rejected_non_finite = Some(nf);
            failed_h = h;
            f64::NAN
        });
        if rejected_non_finite.is_none() && !err.is_finite() {
            overflow = overflowing(&st.y_new[..n], st.stage(0), (o.rtol, o.atol)).map(|(_, c, v)| (t, c, v));
        }
        let accept = err < 1.0; // false for a NaN norm
        if !accept {
            stats.rejected = stats.rejected.map(|r| r + 1);
            // A NaN norm (non-finite stage) takes the smallest factor.
            h_abs = h * (SAFETY * inverse_root(err, pair.error_order + 1)).max(MIN_FACTOR);
            after_rejection = true;
            continue;
        }
        let mut factor = if err == 0.0 {
            MAX_FACTOR
        } else {
            (SAFETY * inverse_root(err, pair.error_order + 1)).min(MAX_FACTOR)
        };
        if after_rejection {
            factor = factor.min(1.0);
        }
        after_rejection = false;
        h_abs = h * factor;
        stats.accepted += 1;
        overflow = None;

        let b = t + h;
        if b <= t {
            return Err(rejected_non_finite.map_or(SolveError::StepSizeUnderflow { t }, Into::into));
        }
        // A system that keeps its state on a manifold moves the step's end back onto it
        // (`OdeSystem::after_step`: the projection of implicit constraints).
        let projected = rhs.system.after_step(b, &mut st.y_new[..n]);
        if let ErrorEstimate::Dop853 { .. } = pair.error {
            // The first stage of the next step, which the error estimate did not need.
            let s = pair.stages;
            rhs.eval(b, &st.y_new, &mut st.k[s * n..(s + 1) * n])?;
        } else if projected {
            // the estimate's f(t + h, y_new) is the next first stage: at the projected state
            let s = pair.stages;
            rhs.eval(b, &st.y_new, &mut st.k[s * n..(s + 1) * n])?;
        }
        rejected_non_finite = None;
        if let Some((component, &value)) = st.y_new.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SolveError::NonFiniteState { t: b, component, value });
        }
        if stats.accepted % STIFFNESS_PERIOD == 0 || stiffness.stiff > 0 {
            if st.h_lambda(h) > pair.stiffness_bound {
                stiffness.non_stiff = 0;
                stiffness.stiff += 1;
                if stiffness.stiff == STIFF_COUNT {
                    return Err(SolveError::Stiff { method, t });
                }
            } else {
                stiffness.non_stiff += 1;
                if stiffness.non_stiff == NON_STIFF_COUNT {
                    stiffness.stiff = 0;
                }
            }
        }

        {
            let Stepper { y, y_new, k, stage, dense, .. } = &mut st;
            let mut dense = Dense::<T, N> {
                pair: std::marker::PhantomData,
                t,
                h,
                y,
                y_new,
                k,
                stage,
                coefficients: dense,
                inv_h: 1.0 / h,
                ready: false,
            };
            let mut state = |tc: f64, out: &mut [f64]| -> Result<(), SolveError> {
                if tc >= b {
                    out.copy_from_slice(dense.y_new);
                    Ok(())
                } else {
                    dense.at(rhs, tc, out)
                }
            };
            let yb: &[f64] = y_new;
            if events.watching()
                && let Some(s) = events.stop((t, b), yb, &mut state, &mut out)?
            {
                stop = Some(s);
                break;
            }
            out.record_step(b, yb, &mut state)?;
        }
        if last {
            break;
        }
        // The step's end starts the next one, and its derivative is the next stage 0.
        std::mem::swap(&mut st.y, &mut st.y_new);
        let s = pair.stages;
        // (a copy of `n` components, a constant for the specialised sizes: no `memmove` call)
        let (first, rest) = st.k.split_at_mut(s * n);
        first[..n].copy_from_slice(&rest[..n]);
        t = b;
    }

    Ok(stop)
}

/// The component of `y` or of its derivative `f` that overflows the error control, with its
/// value (`t` is filled in by the caller): infinite, or so large against `atol + rtol |y|` that
/// the square in the RMS norm is infinite. `None` when every component is in range.
fn overflowing(y: &[f64], f: &[f64], (rtol, atol): (f64, f64)) -> Option<(f64, usize, f64)> {
    let mut worst: Option<(usize, f64)> = None;
    for (m, (&ym, &fm)) in y.iter().zip(f).enumerate() {
        let scale = atol + rtol * ym.abs();
        for v in [ym, fm] {
            let out_of_range = !v.is_finite() || !(v / scale).powi(2).is_finite();
            if out_of_range && worst.is_none_or(|(_, w)| v.abs() > w.abs()) {
                worst = Some((m, v));
            }
        }
    }
    worst.map(|(m, v)| (f64::NAN, m, v))
}
