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
use crate::tableau::{DOP853, DOPRI5, ErrorEstimate, Pair, Row};
use crate::{Event, Method, OdeSystem, Options, SolveError};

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

/// A pair known at compile time: the stepper is compiled once per pair, so that every row of
/// the tableau is a constant where it is used and the sums over its coefficients unroll (a
/// small system's step is mostly these sums; read from a table at run time, each coefficient
/// cost a load, an index computation and a bounds check).
trait Tableau {
    const PAIR: Pair;
}

struct Dop853Tableau;
struct Dopri5Tableau;

impl Tableau for Dop853Tableau {
    const PAIR: Pair = DOP853;
}

impl Tableau for Dopri5Tableau {
    const PAIR: Pair = DOPRI5;
}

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

/// The right-hand side as the stepper calls it: counted, `dy` filled with NaN first (so that an
/// unwritten component shows), the first non-finite component reported.
struct Rhs<'a, S: ?Sized> {
    system: &'a S,
    evaluations: usize,
}

impl<S: OdeSystem + ?Sized> Rhs<'_, S> {
    #[inline]
    fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NonFinite> {
        self.eval_inlined(t, y, dy)
    }

    /// `eval`, always inlined (the stages of a small system's unrolled step).
    #[inline(always)]
    fn eval_inlined(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NonFinite> {
        dy.fill(f64::NAN);
        self.system.rhs(t, y, dy);
        self.evaluations += 1;
        // Without short-circuit, so that the test runs over several components at a time.
        if dy.iter().fold(true, |finite, v| finite & v.is_finite()) {
            return Ok(());
        }
        let component = dy.iter().position(|v| !v.is_finite()).unwrap_or(0);
        Err(NonFinite { t, component, value: dy[component] })
    }

    /// `eval` in a stepper for `N` components: inlined for a known size, called for any size
    /// (`N = 0`), where one copy of a large right-hand side serves every stage of the unrolled
    /// loops (inlined, the 96-state chain's closure would be copied 15 times).
    #[inline(always)]
    fn eval_n<const N: usize>(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NonFinite> {
        if N == 0 { self.eval_outlined(t, y, dy) } else { self.eval_inlined(t, y, dy) }
    }

    #[inline(never)]
    fn eval_outlined(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NonFinite> {
        self.eval(t, y, dy)
    }
}

/// Components interpolated side by side, in registers, for any number of components.
const BLOCK: usize = 8;

/// `out = Σ_j a_j k_j` over the nonzero coefficients of `row`; stage `j` of `k` is
/// `k[j * n..(j + 1) * n]`. Inlined for a known size, so that a constant `row` unrolls (see
/// `Tableau`); for any size (`N = 0`, large systems, where the loops over the components
/// dominate) one function for every stage.
#[inline(always)]
fn sum_into<const N: usize>(k: &[f64], row: Row, out: &mut [f64]) {
    if N == 0 { sum_any(k, row, None, out) } else { sum_block::<N>(k, N, 0, row, None, out) }
}

/// `out = y + h Σ_j a_j k_j` (see `sum_into`).
#[inline(always)]
fn combine<const N: usize>(y: &[f64], k: &[f64], h: f64, row: Row, out: &mut [f64]) {
    if N == 0 { sum_any(k, row, Some((y, h)), out) } else { sum_block::<N>(k, N, 0, row, Some((y, h)), out) }
}

/// `sum_into` or `combine` for any number of components: stage by stage over all components
/// (so the loops vectorise), four stages a pass, so that `out` is loaded and stored once per
/// four terms rather than per term; each component's sum keeps the row's order,
/// `((o + a_1 k_1) + a_2 k_2) + …`.
#[inline(never)]
fn sum_any(k: &[f64], row: Row, base: Option<(&[f64], f64)>, out: &mut [f64]) {
    let n = out.len();
    let stage = |j: usize| &k[j * n..j * n + n];
    let Some((&(j0, a0), rest)) = row.split_first() else {
        out.fill(0.0);
        return add_base(base, out);
    };
    for (o, x) in out.iter_mut().zip(stage(j0)) {
        *o = a0 * x;
    }
    for group in rest.chunks(4) {
        match *group {
            [(j1, a1), (j2, a2), (j3, a3), (j4, a4)] => {
                let xs = stage(j1).iter().zip(stage(j2)).zip(stage(j3)).zip(stage(j4));
                for (o, (((x1, x2), x3), x4)) in out.iter_mut().zip(xs) {
                    *o = *o + a1 * x1 + a2 * x2 + a3 * x3 + a4 * x4;
                }
            }
            [(j1, a1), (j2, a2), (j3, a3)] => {
                let xs = stage(j1).iter().zip(stage(j2)).zip(stage(j3));
                for (o, ((x1, x2), x3)) in out.iter_mut().zip(xs) {
                    *o = *o + a1 * x1 + a2 * x2 + a3 * x3;
                }
            }
            [(j1, a1), (j2, a2)] => {
                for (o, (x1, x2)) in out.iter_mut().zip(stage(j1).iter().zip(stage(j2))) {
                    *o = *o + a1 * x1 + a2 * x2;
                }
            }
            [(j1, a1)] => {
                for (o, x1) in out.iter_mut().zip(stage(j1)) {
                    *o += a1 * x1;
                }
            }
            _ => unreachable!("chunks of 1 to 4"),
        }
    }
    add_base(base, out);
}

/// `out = y + h out` for `combine`.
#[inline(always)]
fn add_base(base: Option<(&[f64], f64)>, out: &mut [f64]) {
    if let Some((y, h)) = base {
        for (o, y) in out.iter_mut().zip(y) {
            *o = y + h * *o;
        }
    }
}

/// Components `at..at + B` of `Σ_j a_j k_j` (plus `y + h ·` the sum, with `base`), `n`
/// components a stage. The `B` sums are kept in registers over the whole row (stored once, not
/// after every term) and are independent, so they run side by side; each is still
/// `((a_0 k_0 + a_1 k_1) + a_2 k_2) + …` in the row's order.
#[inline(always)]
fn sum_block<const B: usize>(
    k: &[f64],
    n: usize,
    at: usize,
    row: Row,
    base: Option<(&[f64], f64)>,
    out: &mut [f64],
) {
    let mut acc = [0.0; B];
    if let Some((&(j0, a0), rest)) = row.split_first() {
        for (sum, x) in acc.iter_mut().zip(&k[j0 * n + at..][..B]) {
            *sum = a0 * x;
        }
        for &(j, a) in rest {
            for (sum, x) in acc.iter_mut().zip(&k[j * n + at..][..B]) {
                *sum += a * x;
            }
        }
    }
    let out = &mut out[at..at + B];
    match base {
        None => out.copy_from_slice(&acc),
        Some((y, h)) => {
            for ((o, y), a) in out.iter_mut().zip(&y[at..at + B]).zip(acc) {
                *o = y + h * a;
            }
        }
    }
}

/// The dense output at `s ∈ [0, 1]`: `y(t + s h) = y + s (F0 + (1-s) (F1 + s (F2 + (1-s) (F3 + …))))`
/// for every component, `F_i` of component `m` at `f[i * n + m]` (coefficient-major, so that the
/// components are evaluated side by side). `F0 = y1 - y0`, `F1 = h f0 - F0`, `F2 = F0 - h f1 - F1`
/// make the cubic Hermite interpolant; the rest are the method's (Hairer's `contd8` and
/// `contd5`). Evaluated regrouped by pairs, `s Σ_j p^j (F_2j + (1-s) F_2j+1)` with `p = s (1-s)`,
/// a chain half as long.
#[inline(always)]
fn interpolate<const N: usize, const NF: usize>(f: &[f64], y: &[f64], s: f64, out: &mut [f64]) {
    let n = dim::<N>(y.len());
    if N != 0 {
        return interpolate_block::<N, NF>(f, y, n, 0, s, out);
    }
    let whole = n - n % BLOCK;
    for at in (0..whole).step_by(BLOCK) {
        interpolate_block::<BLOCK, NF>(f, y, n, at, s, out);
    }
    for at in whole..n {
        interpolate_block::<1, NF>(f, y, n, at, s, out);
    }
}

/// Components `at..at + B` of `interpolate`, the sums in registers (see `sum_block`).
#[inline(always)]
fn interpolate_block<const B: usize, const NF: usize>(
    f: &[f64],
    y: &[f64],
    n: usize,
    at: usize,
    s: f64,
    out: &mut [f64],
) {
    let (s1, p) = (1.0 - s, s * (1.0 - s));
    let mut acc = [0.0; B];
    for j in (0..NF.div_ceil(2)).rev() {
        let even = &f[2 * j * n + at..][..B];
        if 2 * j + 1 < NF {
            let odd = &f[(2 * j + 1) * n + at..][..B];
            for ((sum, e), d) in acc.iter_mut().zip(even).zip(odd) {
                *sum = e + s1 * d + p * *sum;
            }
        } else {
            for (sum, e) in acc.iter_mut().zip(even) {
                *sum = e + p * *sum;
            }
        }
    }
    for ((o, y), a) in out[at..at + B].iter_mut().zip(&y[at..at + B]).zip(acc) {
        *o = y + s * a;
    }
}

/// The polynomial part of the dense output of one component with coefficients `f` (as the
/// stepper evaluates it), for the tests of the tableaus.
#[cfg(test)]
pub(crate) fn dense_increment(f: &[f64], s: f64) -> f64 {
    let mut out = [0.0];
    match f.len() {
        7 => interpolate::<1, 7>(f, &[0.0], s, &mut out),
        4 => interpolate::<1, 4>(f, &[0.0], s, &mut out),
        nf => unreachable!("no pair has {nf} dense-output coefficients"),
    }
    out[0]
}

/// The dimension of a solve specialised to `N` components, or of any size for `N = 0`: with
/// `N` known, the loops over components unroll (most systems of motus have 2 to 8 states).
#[inline(always)]
fn dim<const N: usize>(len: usize) -> usize {
    if N == 0 { len } else { N }
}

/// The state and work buffers of an explicit solve with pair `T`.
struct Stepper<T, const N: usize> {
    pair: std::marker::PhantomData<T>,
    /// The stages, `pair.all_stages()` of them, stage `j` at `k[j * n..(j + 1) * n]`.
    k: Vec<f64>,
    /// The state at the start of the step, and at its end once computed.
    y: Vec<f64>,
    y_new: Vec<f64>,
    /// The state of the stage being evaluated.
    stage: Vec<f64>,
    /// The state of the last stage (at `t + h`), for the stiffness test.
    last_stage: Vec<f64>,
    /// The error estimates of an attempt (DOP853: order 5 and order 3).
    error: [Vec<f64>; 2],
    /// Dense-output coefficients, coefficient-major: `F_i` of component `m` at `i * n + m`.
    dense: Vec<f64>,
}

impl<T: Tableau, const N: usize> Stepper<T, N> {
    const PAIR: Pair = T::PAIR;

    fn new(y0: &[f64]) -> Self {
        let n = y0.len();
        let pair = Self::PAIR;
        Self {
            pair: std::marker::PhantomData,
            k: vec![0.0; pair.all_stages() * n],
            y: y0.to_vec(),
            y_new: vec![0.0; n],
            stage: vec![0.0; n],
            last_stage: vec![0.0; n],
            error: [vec![0.0; n], vec![0.0; n]],
            dense: vec![0.0; (3 + pair.dense.len()) * n],
        }
    }

    #[inline(always)]
    fn n(&self) -> usize {
        dim::<N>(self.y.len())
    }

    fn stage_mut(&mut self, j: usize) -> &mut [f64] {
        let n = self.n();
        &mut self.k[j * n..(j + 1) * n]
    }

    fn stage(&self, j: usize) -> &[f64] {
        let n = self.n();
        &self.k[j * n..(j + 1) * n]
    }

    /// SciPy's `select_initial_step` (`common.py`), with `f(t0, y0)` in stage 0: one evaluation.
    fn initial_step<S: OdeSystem + ?Sized>(
        &mut self,
        rhs: &mut Rhs<S>,
        o: &Options,
    ) -> Result<f64, NonFinite> {
        let n = self.n();
        let interval = o.t_end - o.t0;
        let rms = |v: &mut dyn Iterator<Item = f64>| (v.map(|x| x * x).sum::<f64>() / n as f64).sqrt();
        let scale = |y: f64| o.atol + y.abs() * o.rtol;
        let (y0, f0) = (&self.y, &self.k[..n]);
        let d0 = rms(&mut y0.iter().map(|y| y / scale(*y)));
        let d1 = rms(&mut y0.iter().zip(f0).map(|(y, f)| f / scale(*y)));
        let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 }.min(interval);
        for ((s, y), f) in self.stage.iter_mut().zip(y0).zip(f0) {
            *s = y + h0 * f;
        }
        let (f0, f1) = self.k.split_at_mut(n);
        rhs.eval(o.t0 + h0, &self.stage, &mut f1[..n])?;
        let d2 =
            rms(&mut self.y.iter().zip(f0.iter().zip(&f1[..n])).map(|(y, (a, b))| (b - a) / scale(*y))) / h0;
        let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / (Self::PAIR.error_order + 1) as f64)
        };
        Ok((100.0 * h0).min(h1).min(interval).min(o.max_step.unwrap_or(f64::INFINITY)))
    }

    /// One attempt of the step `h` from `(t, y)` (stage 0 holds `f(t, y)`): the stages and
    /// `y_new`, and the error norm, or the first non-finite derivative.
    fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        rhs: &mut Rhs<S>,
        t: f64,
        h: f64,
        (rtol, atol): (f64, f64),
    ) -> Result<f64, NonFinite> {
        let p = Self::PAIR;
        let n = self.n();
        unrolled!(I in 1..Self::PAIR.stages => {
            let state = if I + 1 == p.stages { &mut self.last_stage } else { &mut self.stage };
            combine::<N>(&self.y, &self.k, h, p.a[I], state);
            rhs.eval_n::<N>(t + p.c[I] * h, &state[..n], &mut self.k[I * n..I * n + n])?;
        });
        combine::<N>(&self.y, &self.k, h, p.b, &mut self.y_new);
        let (y, y_new) = (&self.y[..n], &self.y_new[..n]);
        let scale = |m: usize| atol + rtol * y[m].abs().max(y_new[m].abs());
        let [ea, eb] = &mut self.error;
        Ok(match &p.error {
            ErrorEstimate::Dop853 { e5, e3 } => {
                sum_into::<N>(&self.k, e5, ea);
                sum_into::<N>(&self.k, e3, eb);
                let (mut err5, mut err3) = (0.0, 0.0);
                for (m, (e5, e3)) in ea[..n].iter().zip(&eb[..n]).enumerate() {
                    let sk = scale(m);
                    err5 += (e5 / sk).powi(2);
                    err3 += (e3 / sk).powi(2);
                }
                if err5 == 0.0 && err3 == 0.0 {
                    0.0
                } else {
                    h.abs() * err5 / ((err5 + 0.01 * err3) * n as f64).sqrt()
                }
            }
            ErrorEstimate::Single { e } => {
                // The estimate uses f(t + h, y_new), the first stage of the next step.
                let s = p.stages;
                rhs.eval(t + h, y_new, &mut self.k[s * n..s * n + n])?;
                sum_into::<N>(&self.k, e, ea);
                let err: f64 = ea[..n].iter().enumerate().map(|(m, e)| (h * e / scale(m)).powi(2)).sum();
                (err / n as f64).sqrt()
            }
        })
    }

    /// Hairer's estimate of `|h λ|` along the step: the last stage and `f(t + h, y_new)`
    /// difference quotient.
    fn h_lambda(&self, h: f64) -> f64 {
        let s = Self::PAIR.stages;
        let (last, next) = (self.stage(s - 1), self.stage(s));
        let num: f64 = next.iter().zip(last).map(|(a, b)| (a - b).powi(2)).sum();
        let den: f64 = self.y_new.iter().zip(&self.last_stage).map(|(a, b)| (a - b).powi(2)).sum();
        if den > 0.0 { h.abs() * (num / den).sqrt() } else { 0.0 }
    }
}

/// The dense output of the step `[t, t + h]` just accepted, its coefficients computed on the
/// first request.
struct Dense<'a, T, const N: usize> {
    pair: std::marker::PhantomData<T>,
    t: f64,
    h: f64,
    y: &'a [f64],
    y_new: &'a [f64],
    k: &'a mut [f64],
    stage: &'a mut [f64],
    coefficients: &'a mut [f64],
    /// `1 / h`: a multiplication per output point instead of a division.
    inv_h: f64,
    ready: bool,
}

impl<T: Tableau, const N: usize> Dense<'_, T, N> {
    const PAIR: Pair = T::PAIR;

    /// The state at `tc` in `[t, t + h)`.
    fn at<S: OdeSystem + ?Sized>(
        &mut self,
        rhs: &mut Rhs<S>,
        tc: f64,
        out: &mut [f64],
    ) -> Result<(), SolveError> {
        if !self.ready {
            self.prepare(rhs)?;
            self.ready = true;
        }
        let s = ((tc - self.t) * self.inv_h).clamp(0.0, 1.0);
        match 3 + Self::PAIR.dense.len() {
            7 => interpolate::<N, 7>(self.coefficients, self.y, s, out),
            4 => interpolate::<N, 4>(self.coefficients, self.y, s, out),
            nf => unreachable!("no pair has {nf} dense-output coefficients"),
        }
        Ok(())
    }

    /// The extra stages and the coefficients `F` of every component.
    fn prepare<S: OdeSystem + ?Sized>(&mut self, rhs: &mut Rhs<S>) -> Result<(), SolveError> {
        let (p, n, h) = (Self::PAIR, dim::<N>(self.y.len()), self.h);
        unrolled!(E in 0..Self::PAIR.extra_c.len() => {
            let i = p.stages + 1 + E;
            combine::<N>(self.y, self.k, h, p.extra_a[E], self.stage);
            rhs.eval_n::<N>(self.t + p.extra_c[E] * h, &self.stage[..n], &mut self.k[i * n..i * n + n])?;
        });
        let (f, y, y_new, k) = (&mut *self.coefficients, &self.y[..n], &self.y_new[..n], &*self.k);
        let (f0, k1) = (&k[..n], &k[p.stages * n..p.stages * n + n]);
        for m in 0..n {
            let ydiff = y_new[m] - y[m];
            let bspl = h * f0[m] - ydiff;
            f[m] = ydiff;
            f[n + m] = bspl;
            f[2 * n + m] = ydiff - h * k1[m] - bspl;
        }
        unrolled!(R in 0..Self::PAIR.dense.len() => {
            let fr = &mut f[(3 + R) * n..(4 + R) * n];
            sum_into::<N>(k, p.dense[R], fr);
            for x in fr.iter_mut() {
                *x *= h;
            }
        });
        Ok(())
    }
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
            if let Some(s) = events.stop((t, b), yb, &mut state, &mut out)? {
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
        st.k.copy_within(s * n..(s + 1) * n, 0);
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
