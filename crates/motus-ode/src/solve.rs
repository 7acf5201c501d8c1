//! `solve`: validation, then the explicit methods' own step loop (`explicit.rs`) or the step
//! loop over a `differential-equations` method (Radau5, BDF), with output, events and failure
//! mapping done here.

use differential_equations::{
    error::Error,
    interpolate::Interpolation,
    methods::{BackwardDifferentiationFormula, ImplicitRungeKutta, Ordinary},
    ode::OrdinaryNumericalMethod,
    stats::Evals,
    status::Status,
};

use crate::adapter::{Counted, DimGuard, NonFinite, Vector};
use crate::output::{Events, Recorder, Rows, Sink, Target, step_to};
use crate::repair::bdf_initial_step;
use crate::{Event, Method, OdeSystem, Options, SolveError, explicit};

/// A trajectory: rows `(t, y)` in increasing `t`, why it ended, and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// Number of components of each state.
    pub dim: usize,
    /// Times of the rows: `t0` first, then per [`Output`](crate::Output); the last is `t_end` or the stop time.
    pub t: Vec<f64>,
    /// States of the rows, row-major: row `i` is `y[i * dim..(i + 1) * dim]`.
    pub y: Vec<f64>,
    /// The event that ended the solve, or `None` if it reached `t_end`.
    pub stop: Option<StopInfo>,
    pub stats: Stats,
}

impl Solution {
    /// Number of rows (at least 2: `t0` and the end).
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Always false: a solution has at least its initial row.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// The state of row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.y[i * self.dim..(i + 1) * self.dim]
    }

    /// The rows as `(t, y)`.
    pub fn rows(&self) -> impl Iterator<Item = (f64, &[f64])> {
        self.t.iter().copied().zip(self.y.chunks_exact(self.dim.max(1)))
    }

    /// The last row: the state at `t_end`, or at the stop time when an event fired.
    pub fn last(&self) -> (f64, &[f64]) {
        let i = self.len() - 1;
        (self.t[i], self.row(i))
    }
}

/// The event that stopped a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct StopInfo {
    /// The located time of the transition (the condition holds there).
    pub t: f64,
    /// Index of the event in the slice given to [`solve`].
    pub event: usize,
    /// Its [`Event::name`].
    pub name: String,
}

/// What a solve cost, counted by motus-ode where the library's own counters fall short.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected step attempts; `None` for [`Method::Bdf`], whose library step retries rejected
    /// attempts internally without reporting them.
    pub rejected: Option<usize>,
    /// Every evaluation of the right-hand side: initial step-size estimate, stages, dense output,
    /// and finite-difference Jacobians.
    pub rhs_evaluations: usize,
    /// Finite-difference Jacobians formed (each costs `dim + 1` of the evaluations above).
    pub jacobian_evaluations: usize,
    /// LU decompositions of Newton iteration matrices (Radau5 counts its real and complex pair
    /// as one); `Some(0)` for explicit methods, `None` for BDF, whose library does not count them.
    pub lu_decompositions: Option<usize>,
}

impl Stats {
    /// Step attempts, accepted and rejected (`None` when rejections are not reported).
    pub fn steps(&self) -> Option<usize> {
        self.rejected.map(|r| r + self.accepted)
    }
}

/// Integrates `system` from `y0` over `[options.t0, options.t_end]`, stopping at the first
/// transition of any of `events` (the earliest in time; the lowest index on a tie).
///
/// Errors are returned for invalid options or initial state, and for failures of the method:
/// see [`SolveError`]. A non-finite derivative in a step attempt the method rejects anyway is
/// not an error by itself (the method shrinks the step, as for a large error estimate); it is one
/// if it reaches an accepted step or dense output, or if the method then fails to proceed.
///
/// The rows are kept in memory; [`solve_into`] hands them to a [`Sink`] instead (bounded
/// memory, and the rows computed before a failure are not lost).
pub fn solve<S: OdeSystem + ?Sized>(
    system: &S,
    y0: &[f64],
    options: &Options,
    events: &[Event],
) -> Result<Solution, SolveError> {
    let mut rows = Rows::for_options(y0.len(), options);
    let mut stats = Stats::default();
    let stop = solve_counted(system, y0, options, events, Target::Rows(&mut rows), &mut stats)?;
    Ok(Solution { dim: y0.len(), t: rows.t, y: rows.y, stop, stats })
}

/// How a solve into a [`Sink`] ended: the event that stopped it (`None`: it reached `t_end`)
/// and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Streamed {
    pub stop: Option<StopInfo>,
    pub stats: Stats,
}

/// A failed solve into a [`Sink`]: why, and what it cost until then (the sink has every row
/// computed before the failure).
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub error: SolveError,
    pub stats: Stats,
}

/// [`solve`], with every row handed to `sink` as soon as it is computed (in increasing `t`,
/// the first at `t0`, the last at `t_end` or the stop) instead of collected: memory stays
/// bounded whatever the number of rows, and on a failure the sink already holds the rows
/// computed before it. The rows and counts are those of [`solve`], bit for bit.
pub fn solve_into<S: OdeSystem + ?Sized>(
    system: &S,
    y0: &[f64],
    options: &Options,
    events: &[Event],
    sink: &mut dyn Sink,
) -> Result<Streamed, Failure> {
    let mut stats = Stats::default();
    match solve_counted(system, y0, options, events, Target::Sink(sink), &mut stats) {
        Ok(stop) => Ok(Streamed { stop, stats }),
        Err(error) => Err(Failure { error, stats }),
    }
}

/// [`solve_into`] with the counts kept in `stats` whatever the outcome.
fn solve_counted<S: OdeSystem + ?Sized>(
    system: &S,
    y0: &[f64],
    options: &Options,
    events: &[Event],
    mut target: Target<'_>,
    stats: &mut Stats,
) -> Result<Option<StopInfo>, SolveError> {
    options.validate()?;
    let dim = system.dim();
    if dim == 0 {
        // a prescribed motion: output times and events only
        if !y0.is_empty() {
            return Err(SolveError::InitialStateLength { expected: 0, found: y0.len() });
        }
        return crate::zero::solve(options, events, target.as_sink());
    }
    if y0.len() != dim {
        return Err(SolveError::InitialStateLength { expected: dim, found: y0.len() });
    }
    if let Some((component, &value)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SolveError::NonFiniteInitialState { component, value });
    }

    if explicit::is_explicit(options.method) {
        return explicit::solve(system, y0, options, events, target, stats);
    }

    // Methods must be built and run while the guard sizes `Vector::zeros()`.
    let _guard = DimGuard::new(dim);
    let o = options;
    let ode = Counted::new(system);
    let driver = Driver { ode: &ode, y0, options: o, events };
    match o.method {
        Method::Radau5 => {
            let mut m = ImplicitRungeKutta::<Ordinary, _, f64, Vector, 5, 3, 3>::radau5()
                .rtol(o.rtol)
                .atol(o.atol)
                .max_steps(usize::MAX);
            if let Some(h0) = o.h0 {
                m = m.h0(h0);
            }
            if let Some(h) = o.max_step {
                m = m.h_max(h);
            }
            driver.run(m, target.as_sink(), stats)
        }
        Method::Bdf => {
            let h0 = o
                .h0
                .unwrap_or_else(|| bdf_initial_step(&ode, (o.t0, o.t_end), y0, (o.rtol, o.atol), o.max_step));
            let mut m = BackwardDifferentiationFormula::<Ordinary, f64, Vector>::adaptive()
                .rtol(o.rtol)
                .atol(o.atol)
                .max_steps(usize::MAX)
                .h0(h0);
            if let Some(h) = o.max_step {
                m = m.h_max(h);
            }
            driver.run(m, target.as_sink(), stats)
        }
        Method::Dop853 | Method::Dopri5 => unreachable!("explicit methods are solved by explicit.rs"),
    }
}

struct Driver<'a, S: ?Sized> {
    ode: &'a Counted<'a, S>,
    y0: &'a [f64],
    options: &'a Options,
    events: &'a [Event],
}

impl<S: OdeSystem + ?Sized> Driver<'_, S> {
    /// The step loop; `stats` holds the counts whatever the outcome.
    fn run<M>(&self, m: M, sink: &mut dyn Sink, stats: &mut Stats) -> Result<Option<StopInfo>, SolveError>
    where
        M: OrdinaryNumericalMethod<f64, Vector> + Interpolation<f64, Vector>,
    {
        let (mut accepted, mut rejected) = (0, 0);
        let result = self.steps(m, sink, &mut accepted, &mut rejected);
        let method = self.options.method;
        *stats = Stats {
            accepted,
            rejected: (method != Method::Bdf).then_some(rejected),
            rhs_evaluations: self.ode.rhs_evaluations(),
            jacobian_evaluations: self.ode.jacobian_evaluations(),
            // Radau5's count is the library's, known only when the solve succeeds.
            lu_decompositions: result.as_ref().ok().and_then(|(_, lu)| *lu),
        };
        result.map(|(stop, _)| stop)
    }

    /// The steps: the stop, and Radau5's count of decompositions.
    #[allow(clippy::type_complexity)]
    fn steps<M>(
        &self,
        mut m: M,
        sink: &mut dyn Sink,
        accepted: &mut usize,
        rejected: &mut usize,
    ) -> Result<(Option<StopInfo>, Option<usize>), SolveError>
    where
        M: OrdinaryNumericalMethod<f64, Vector> + Interpolation<f64, Vector>,
    {
        let (ode, o) = (self.ode, self.options);
        let method = o.method;
        // Radau5 evaluates the right-hand side after accepting a step (the derivative at the new
        // point): a non-finite value there spoils the next step. BDF evaluates nothing after
        // acceptance.
        let evaluates_after_accepting = method != Method::Bdf;

        let mut library = Evals::new();
        let init = m.init(ode, o.t0, o.t_end, &Vector(self.y0.to_vec()));
        let non_finite = ode.take_non_finite();
        library += init.map_err(|e| library_error(method, e, non_finite))?;
        // The start needs finite derivatives (at t0 and at the step-size probe).
        if let Some(nf) = non_finite {
            return Err(nf.into());
        }
        m.set_status(Status::Solving);

        let mut out = Recorder::new(self.y0.len(), o, Target::Sink(sink));
        out.push(o.t0, self.y0)?;
        let mut events = Events::new(self.events, o.t0, self.y0);

        let mut attempts = 0;
        // Non-finite derivative of the last rejected attempts, reported if the method then fails.
        let mut rejected_non_finite = None;
        // BDF: the step size to restore before the next step (see below).
        let mut pending_h = None;
        let mut stop = None;
        loop {
            let t = m.t();
            let mut h = pending_h.take().unwrap_or_else(|| m.h());
            // As in Hairer's codes, stretch a step by up to 1% rather than leave a sliver
            // (but not beyond max_step).
            let last = t + 1.01 * h >= o.t_end && o.t_end - t <= o.max_step.unwrap_or(f64::INFINITY);
            if last {
                h = step_to(t, o.t_end);
            }
            if h != m.h() {
                m.set_h(h);
            }
            // Hairer's test: a step below 10 ulps of t no longer changes the stage times.
            if h.is_nan() || h <= 10.0 * f64::EPSILON * t.abs() {
                return Err(rejected_non_finite.map_or(SolveError::StepSizeUnderflow { t }, Into::into));
            }
            if attempts == o.max_steps {
                return Err(SolveError::TooManySteps { t, max_steps: o.max_steps });
            }
            attempts += 1;

            let step = m.step(ode);
            let non_finite = ode.take_non_finite();
            library += step.map_err(|e| library_error(method, e, non_finite.or(rejected_non_finite)))?;
            if matches!(m.status(), Status::RejectedStep) {
                *rejected += 1;
                rejected_non_finite = non_finite.or(rejected_non_finite);
                continue;
            }
            *accepted += 1;
            if evaluates_after_accepting && let Some(nf) = non_finite {
                return Err(nf.into());
            }

            let (a, b) = (m.t_prev(), m.t());
            if b <= a {
                return Err(rejected_non_finite.map_or(SolveError::StepSizeUnderflow { t: a }, Into::into));
            }
            rejected_non_finite = None;
            let yb = m.y().0.clone();
            if let Some((component, &value)) = yb.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(SolveError::NonFiniteState { t: b, component, value });
            }
            // differential-equations 0.7's BDF rescales its difference table to the next step
            // size right after accepting a step, but its interpolant still assumes the old one
            // (errors ~1e-2 where the steps are accurate to 1e-8). Rescale the table back for the
            // dense output of this step and restore the new size before the next.
            if method == Method::Bdf {
                let (next, used) = (m.h(), b - a);
                if (next - used).abs() > 1e-12 * used {
                    m.set_h(used);
                    pending_h = Some(next);
                }
            }

            let end = if last { o.t_end } else { b };
            let mut state = |tc: f64, out: &mut [f64]| -> Result<(), SolveError> {
                if tc >= b {
                    out.copy_from_slice(&yb);
                } else {
                    let v = m.interpolate(tc.max(a)).map_err(|e| library_error(method, e, None))?;
                    out.copy_from_slice(&v.0);
                }
                Ok(())
            };
            if let Some(s) = events.stop((a, b), &yb, &mut state, &mut out)? {
                stop = Some(s);
                break;
            }
            out.record_step(end, &yb, &mut state)?;
            if last {
                break;
            }
        }

        let lu_decompositions = (method == Method::Radau5).then_some(library.decompositions);
        Ok((stop, lu_decompositions))
    }
}

/// Maps a failure reported by the library; `non_finite` is the latest non-finite derivative
/// seen since the last accepted step, the likely cause of a step-size or Newton failure.
fn library_error(method: Method, error: Error<f64, Vector>, non_finite: Option<NonFinite>) -> SolveError {
    match error {
        Error::StepSize { t, .. } => non_finite.map_or(SolveError::StepSizeUnderflow { t }, Into::into),
        Error::LinearAlgebra { t, .. } => {
            non_finite.map_or(SolveError::SingularMatrix { method, t }, Into::into)
        }
        Error::Stiffness { t, .. } => SolveError::Stiff { method, t },
        other => SolveError::Library { method, message: format!("{other:?}") },
    }
}

impl From<NonFinite> for SolveError {
    fn from(nf: NonFinite) -> Self {
        SolveError::NonFiniteRhs { t: nf.t, component: nf.component, value: nf.value }
    }
}
