//! The Runge–Kutta stepper of a pair known at compile time: its buffers, the initial step, one
//! attempt with its error norm, and the stiffness estimate.

use super::kernels::{combine, dim, sum_into};
use crate::adapter::NonFinite;
use crate::tableau::{DOP853, DOPRI5, ErrorEstimate, Pair};
use crate::{OdeSystem, Options};

/// A pair known at compile time: the stepper is compiled once per pair, so that every row of
/// the tableau is a constant where it is used and the sums over its coefficients unroll (a
/// small system's step is mostly these sums; read from a table at run time, each coefficient
/// cost a load, an index computation and a bounds check).
pub(super) trait Tableau {
    const PAIR: Pair;
}

pub(super) struct Dop853Tableau;
pub(super) struct Dopri5Tableau;

impl Tableau for Dop853Tableau {
    const PAIR: Pair = DOP853;
}

impl Tableau for Dopri5Tableau {
    const PAIR: Pair = DOPRI5;
}

/// The right-hand side as the stepper calls it: counted, `dy` filled with NaN first (so that an
/// unwritten component shows), the first non-finite component reported (at once, or for the
/// stages the error estimate tests, by `first_non_finite_stage` once the estimate is not finite).
pub(super) struct Rhs<'a, S: ?Sized> {
    pub(super) system: &'a S,
    pub(super) evaluations: usize,
}

impl<S: OdeSystem + ?Sized> Rhs<'_, S> {
    #[inline]
    pub(super) fn eval(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NonFinite> {
        self.eval_inlined(t, y, dy)
    }

    /// `eval`, always inlined (the stages of a small system's unrolled step).
    #[inline(always)]
    fn eval_inlined(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NonFinite> {
        self.call_inlined(t, y, dy);
        finite(t, dy)
    }

    /// The evaluation without the finiteness test, which the caller makes later.
    #[inline(always)]
    fn call_inlined(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy.fill(f64::NAN);
        self.system.rhs(t, y, dy);
        self.evaluations += 1;
    }

    /// `call_inlined` in a stepper for `N` components, inlined as `eval_n` is.
    #[inline(always)]
    pub(super) fn call_n<const N: usize>(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        if N == 0 { self.call_outlined(t, y, dy) } else { self.call_inlined(t, y, dy) }
    }

    #[inline(never)]
    fn call_outlined(&mut self, t: f64, y: &[f64], dy: &mut [f64]) {
        self.call_inlined(t, y, dy)
    }

    /// `eval` in a stepper for `N` components: inlined for a known size, called for any size
    /// (`N = 0`), where one copy of a large right-hand side serves every stage of the unrolled
    /// loops (inlined, the 96-state chain's closure would be copied 15 times).
    #[inline(always)]
    pub(super) fn eval_n<const N: usize>(
        &mut self,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
    ) -> Result<(), NonFinite> {
        if N == 0 { self.eval_outlined(t, y, dy) } else { self.eval_inlined(t, y, dy) }
    }

    #[inline(never)]
    fn eval_outlined(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), NonFinite> {
        self.eval(t, y, dy)
    }
}

/// `Ok` if every component of the derivative `dy` at `t` is finite, else the first that is not.
#[inline(always)]
fn finite(t: f64, dy: &[f64]) -> Result<(), NonFinite> {
    // Without short-circuit, so that the test runs over several components at a time.
    if dy.iter().fold(true, |finite, v| finite & v.is_finite()) {
        return Ok(());
    }
    let component = dy.iter().position(|v| !v.is_finite()).unwrap_or(0);
    Err(NonFinite { t, component, value: dy[component] })
}

/// The first stage of an attempt whose finiteness the error estimate tests: the first of the
/// longest run of stages up to `stages` (the stage `stages` is `f(t + h, y_new)`, which only a
/// `Single` estimate uses in the attempt) that all enter the estimate with a nonzero
/// coefficient (DOP853: stages 5 to 11 of 0..12, in `e5`; DOPRI5: 2 to 6, in `e`). Why the
/// estimate tests them, and why the report stays the same, see `Stepper::attempt`.
const fn first_tested_by_estimate(p: &Pair) -> usize {
    let (row, last) = match &p.error {
        ErrorEstimate::Dop853 { e5, .. } => (*e5, p.stages - 1),
        ErrorEstimate::Single { e } => (*e, p.stages),
    };
    let mut first = last + 1;
    while first > 1 {
        let (mut i, mut found) = (0, false);
        while i < row.len() {
            found |= row[i].0 == first - 1 && row[i].1 != 0.0;
            i += 1;
        }
        if !found {
            break;
        }
        first -= 1;
    }
    first
}

/// The first non-finite derivative among the stages `first_tested_by_estimate..` of the attempt
/// `(t, h)` (stage `j` at `k[j * n..]`), in the order they were evaluated, with the time each
/// was evaluated at; `Ok` if all are finite (the estimate overflowed).
#[cold]
#[inline(never)]
fn first_non_finite_stage(p: &Pair, k: &[f64], n: usize, t: f64, h: f64) -> Result<(), NonFinite> {
    let last = match p.error {
        ErrorEstimate::Dop853 { .. } => p.stages - 1,
        ErrorEstimate::Single { .. } => p.stages,
    };
    for j in first_tested_by_estimate(p)..=last {
        // the times as the evaluations computed them
        let tj = if j == p.stages { t + h } else { t + p.c[j] * h };
        finite(tj, &k[j * n..(j + 1) * n])?;
    }
    Ok(())
}

/// The state and work buffers of an explicit solve with pair `T`.
pub(super) struct Stepper<T, const N: usize> {
    pub(super) pair: std::marker::PhantomData<T>,
    /// The stages, `pair.all_stages()` of them, stage `j` at `k[j * n..(j + 1) * n]`.
    pub(super) k: Vec<f64>,
    /// The state at the start of the step, and at its end once computed.
    pub(super) y: Vec<f64>,
    pub(super) y_new: Vec<f64>,
    /// The state of the stage being evaluated.
    pub(super) stage: Vec<f64>,
    /// The state of the last stage (at `t + h`), for the stiffness test.
    pub(super) last_stage: Vec<f64>,
    /// The error estimates of an attempt (DOP853: order 5 and order 3).
    pub(super) error: [Vec<f64>; 2],
    /// Dense-output coefficients, coefficient-major: `F_i` of component `m` at `i * n + m`.
    pub(super) dense: Vec<f64>,
}

impl<T: Tableau, const N: usize> Stepper<T, N> {
    pub(super) const PAIR: Pair = T::PAIR;
    /// See `first_tested_by_estimate`.
    const FIRST_TESTED_BY_ESTIMATE: usize = first_tested_by_estimate(&T::PAIR);

    pub(super) fn new(y0: &[f64]) -> Self {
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

    pub(super) fn stage_mut(&mut self, j: usize) -> &mut [f64] {
        let n = self.n();
        &mut self.k[j * n..(j + 1) * n]
    }

    pub(super) fn stage(&self, j: usize) -> &[f64] {
        let n = self.n();
        &self.k[j * n..(j + 1) * n]
    }

    /// SciPy's `select_initial_step` (`common.py`), with `f(t0, y0)` in stage 0: one evaluation.
    pub(super) fn initial_step<S: OdeSystem + ?Sized>(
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
    ///
    /// The stages from `FIRST_TESTED_BY_ESTIMATE` on are not tested one by one but by the error
    /// norm, once an attempt (issue 16, item 3: the test cost about a tenth of a small
    /// system's step). Why a non-finite derivative `k_j[m]` of such a stage `j` makes the norm
    /// non-finite: the estimate's component `m` is the sum `Σ_i e_i k_i[m]` over the row, in
    /// which `e_j` is nonzero and finite, so the term `e_j k_j[m]` is NaN or infinite; in IEEE
    /// arithmetic a NaN or infinite partial sum plus anything stays NaN or infinite (NaN + x =
    /// NaN, inf + finite = inf, inf - inf = NaN). Divided by its scale `atol + rtol max(|y|,
    /// |y_new|)` (positive; finite or infinite) it stays NaN or infinite (inf / inf = NaN), and
    /// so does its square and the sum of the squares (non-negative terms: no inf - inf). So a
    /// finite norm means finite stages (DOP853: `err5`, whose row `e5` holds every tested stage;
    /// `err3` alone would not do: `err5 / sqrt(err5 + 0.01 err3)` is 0 for an infinite `err3`).
    /// Why the report is the one the per-evaluation test gave: the stages before the first
    /// non-finite one are computed as before, so it is the same stage with the same values and
    /// time, and `first_non_finite_stage` finds it by testing the stages in evaluation order
    /// (the earlier ones were tested at their evaluation, since the tested run is the last).
    /// What changes: an attempt that meets a non-finite tested stage evaluates the stages after
    /// it too (counted) before it is rejected. An overflowing norm over finite stages is not an
    /// error here, as before. tests/non_finite_stages.rs and the unit tests in `nan_tests.rs`
    /// check the reports.
    pub(super) fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        rhs: &mut Rhs<S>,
        t: f64,
        h: f64,
        (rtol, atol): (f64, f64),
    ) -> Result<f64, NonFinite> {
        let p = Self::PAIR;
        let n = self.n();
        // Every buffer cut to its length once (a constant for the specialised sizes), so that
        // the stages' and sums' own bounds checks fold away.
        let k = &mut self.k[..p.all_stages() * n];
        let y = &self.y[..n];
        let (stage, last_stage) = (&mut self.stage[..n], &mut self.last_stage[..n]);
        let y_new = &mut self.y_new[..n];
        unrolled!(I in 1..Self::PAIR.stages => {
            let state: &mut [f64] = if I + 1 == p.stages { &mut *last_stage } else { &mut *stage };
            combine::<N>(y, k, h, p.a[I], state);
            let (ti, dy) = (t + p.c[I] * h, &mut k[I * n..I * n + n]);
            if I >= Self::FIRST_TESTED_BY_ESTIMATE {
                rhs.call_n::<N>(ti, state, dy);
            } else {
                rhs.eval_n::<N>(ti, state, dy)?;
            }
        });
        combine::<N>(y, k, h, p.b, y_new);
        let y_new = &*y_new;
        let scale = |m: usize| atol + rtol * y[m].abs().max(y_new[m].abs());
        let [ea, eb] = &mut self.error;
        let (ea, eb) = (&mut ea[..n], &mut eb[..n]);
        Ok(match &p.error {
            ErrorEstimate::Dop853 { e5, e3 } => {
                sum_into::<N>(k, e5, ea);
                sum_into::<N>(k, e3, eb);
                let (mut err5, mut err3) = (0.0, 0.0);
                for (m, (e5, e3)) in ea.iter().zip(&*eb).enumerate() {
                    let sk = scale(m);
                    err5 += (e5 / sk).powi(2);
                    err3 += (e3 / sk).powi(2);
                }
                if !err5.is_finite() {
                    first_non_finite_stage(&Self::PAIR, k, n, t, h)?;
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
                rhs.call_n::<N>(t + h, y_new, &mut k[s * n..s * n + n]);
                sum_into::<N>(k, e, ea);
                let err: f64 = ea.iter().enumerate().map(|(m, e)| (h * e / scale(m)).powi(2)).sum();
                if !err.is_finite() {
                    first_non_finite_stage(&Self::PAIR, k, n, t, h)?;
                }
                (err / n as f64).sqrt()
            }
        })
    }

    /// Hairer's estimate of `|h λ|` along the step: the last stage and `f(t + h, y_new)`
    /// difference quotient.
    pub(super) fn h_lambda(&self, h: f64) -> f64 {
        let s = Self::PAIR.stages;
        let (last, next) = (self.stage(s - 1), self.stage(s));
        let num: f64 = next.iter().zip(last).map(|(a, b)| (a - b).powi(2)).sum();
        let den: f64 = self.y_new.iter().zip(&self.last_stage).map(|(a, b)| (a - b).powi(2)).sum();
        if den > 0.0 { h.abs() * (num / den).sqrt() } else { 0.0 }
    }
}
