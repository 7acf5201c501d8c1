//! Switched forces solved segment by segment (issue 15 item 4; Hairer–Wanner's
//! "discontinuous right-hand sides", Simulink's zero crossings with held modes).
//!
//! The system is compiled with its switching functions *held*
//! (`FirstOrderSystem::from_equations_held`): each site (`step(u)`, `sign(u)`, `min`, `max`, a
//! comparison) reads its branch from a mode (`1` or `-1`, the side of its argument's sign),
//! so within a segment the right-hand side is smooth and the error control sees no jump. Each
//! site's argument is watched as a motus-ode event (leaving the mode's side); at the located
//! crossing the segment ends exactly there, the mode flips, and a fresh solve starts from that
//! state (a new initial step). Rows go to the sink in order, each grid row once: a segment
//! that starts between grid times first runs to the next grid time, then on the grid from it
//! (its times are the run's grid `t0 + k dt`, to which the solver's agree within an ulp).
//! Stop conditions are watched in every segment (listed first: a stop at a switch's time
//! ends the run), `max_steps` bounds the attempts of all segments together, the counts are
//! summed. With `[constraints]` each segment is projected after its steps (projection.rs) and
//! restarts from the projected crossing. Every event of a segment (the conditions, then the
//! switches' arguments) reads one evaluation of all their values per point
//! ([`stop::shared_events`]). The run's copy of the held system, whose modes change, and its
//! native code are kept by the [`Prepared`] for its next runs ([`HeldRun`]): a sweep compiles
//! once.
//!
//! **Chattering** (a sliding mode): when the flow on both sides pushes into the switching
//! surface (dry friction `sign(x')` once the block sticks), each flip is followed at once by
//! the flip back. After [`MAX_ZERO_LENGTH_SEGMENTS`] segments in a row shorter than
//! [`ZERO_LENGTH`] of the run, the run fails with a message naming the switch, the time and
//! the state: a Filippov sliding solution is not computed (never a silent wrong answer).

use super::{Ended, Prepared, RowSink, System, WithReactions, projection, solve_error, stop};
use motus_compile::FirstOrderSystem;
use motus_ode::{Direction, Num, Options, Output, SolveError, Stats, solve_into};
use std::ops::ControlFlow;
use std::sync::Arc;

/// Segments in a row shorter than [`ZERO_LENGTH`] before a run is declared chattering.
pub(crate) const MAX_ZERO_LENGTH_SEGMENTS: usize = 8;

/// A segment this short relative to `t_end - t0` has zero length (the flow crossed back at
/// once).
pub(crate) const ZERO_LENGTH: f64 = 1e-9;

/// The uniform grid of the whole run, as motus-ode lays out `Output::Grid`: `t0 + k dt` for
/// `k < n`, then `t_end` (a ratio within 1e-9 of an integer is that integer).
#[derive(Clone, Copy)]
struct RunGrid {
    t0: f64,
    dt: f64,
    n: u64,
    t_end: f64,
}

impl RunGrid {
    fn new(t0: f64, t_end: f64, dt: f64) -> RunGrid {
        let ratio = (t_end - t0) / dt;
        let n = ((ratio * (1.0 - 1e-9)).ceil() as u64).max(1);
        RunGrid { t0, dt, n, t_end }
    }

    fn time(&self, k: u64) -> f64 {
        if k < self.n { self.t0 + k as f64 * self.dt } else { self.t_end }
    }

    /// The first grid time after `t`.
    fn next_after(&self, t: f64) -> f64 {
        let mut k = (((t - self.t0) / self.dt).floor().max(0.0) as u64).min(self.n);
        while k < self.n && self.time(k) <= t {
            k += 1;
        }
        self.time(k)
    }

    /// The run's grid time that the solver's `t` is within rounding of (a piece's grid starts
    /// at a grid time, so its times differ from the run's by a few ulps), else `t` (a stop).
    fn snap(&self, t: f64) -> f64 {
        self.grid_time_at(t).unwrap_or(t)
    }

    /// The grid time within rounding of `t`, if there is one.
    fn grid_time_at(&self, t: f64) -> Option<f64> {
        let k = (((t - self.t0) / self.dt).round().max(0.0) as u64).min(self.n);
        let near = self.time(k);
        ((near - t).abs() <= 64.0 * f64::EPSILON * t.abs().max(self.dt)).then_some(near)
    }
}

/// Which rows of a piece go on.
#[derive(Clone, Copy, PartialEq)]
enum Keep {
    /// Every row (the steps, or the grid rows snapped to the run's grid).
    All,
    /// Only the piece's last row (a piece that runs to the next grid time).
    Last,
}

/// The rows of one piece to the run's rows: the first one (the state the piece starts from,
/// already given) dropped, the last one held back until the caller knows whether it is a
/// row of the run (a switch's crossing is not a grid time).
struct Piece<'r, 'a> {
    rows: &'r mut WithReactions<'a>,
    keep: Keep,
    grid: Option<RunGrid>,
    first: bool,
    pending: Option<(f64, Vec<f64>)>,
}

impl Piece<'_, '_> {
    fn flush(&mut self, emit: bool) -> Result<(), (anyhow::Error, bool)> {
        match self.pending.take() {
            Some((t, y)) if emit => self.rows.push(t, &y),
            _ => Ok(()),
        }
    }
}

impl motus_ode::Sink for Piece<'_, '_> {
    fn row(&mut self, t: f64, y: &[f64]) -> ControlFlow<()> {
        if std::mem::take(&mut self.first) {
            return ControlFlow::Continue(());
        }
        let t = self.grid.map_or(t, |g| g.snap(t));
        // (a stop located on a grid time is that grid row again: one row)
        let emit = self.keep == Keep::All && self.pending.as_ref().is_none_or(|(tp, _)| *tp != t);
        if let Err(e) = self.flush(emit) {
            self.rows.error = Some(e);
            return ControlFlow::Break(());
        }
        self.pending = Some((t, y.to_vec()));
        ControlFlow::Continue(())
    }

    fn crossing(&mut self, event: usize, t: f64, y: &[f64]) -> ControlFlow<()> {
        self.rows.crossing(event, t, y)
    }
}

/// The sign of `w` as a mode: `1` or `-1`; `keep` where `w` is 0 or NaN.
fn side(w: f64, keep: f64) -> f64 {
    if w > 0.0 {
        1.0
    } else if w < 0.0 {
        -1.0
    } else {
        keep
    }
}

/// The modes at the initial state: each site on its argument's side (`1` at 0), in order (an
/// argument may hold an earlier site).
fn initial_modes(system: &mut FirstOrderSystem, t: f64, y: &[f64]) {
    let n = system.switch_count();
    let mut w = vec![0.0; n];
    for k in 0..n {
        system.switch_arguments(t, y, &mut w);
        let mut modes = system.modes().to_vec();
        modes[k] = side(w[k], 1.0);
        system.set_modes(&modes);
    }
}

/// Every watched value of a segment at once, for [`stop::shared_events`]: the conditions'
/// values (`conditions`, `n_conditions` of them), then the switches' arguments.
fn segment_values(
    system: &System,
    conditions: stop::ConditionValues,
    n_conditions: usize,
) -> stop::ConditionValues {
    let System::Explicit(s) = system else { unreachable!("explicit") };
    let tape = s.switch_tape().expect("a held system").clone();
    let values: Arc<[f64]> = s.parameter_values().into();
    Arc::new(move |t: f64, y: &[f64], out: &mut [f64]| {
        let (condition_values, arguments) = out.split_at_mut(n_conditions);
        if n_conditions > 0 {
            conditions(t, y, condition_values);
        }
        tape.eval(t, y, &values, arguments);
    })
}

/// The switches as watched values: site `k` leaves its mode's side.
fn switches_watched(system: &FirstOrderSystem) -> impl Iterator<Item = stop::Watched> + '_ {
    system.modes().iter().zip(system.switch_texts()).map(|(&m, text)| {
        let direction = if m > 0.0 { Direction::Falling } else { Direction::Rising };
        stop::Watched { name: text.clone(), direction, terminal: true }
    })
}

/// A switched run's own copy of the held system (its modes change segment by segment) and
/// its native code: made by the first run of a prepared system, kept for its next runs (a
/// sweep or `Compiled::simulate` compiles once), its parameters set from the prepared
/// system's (`Prepared::rebind`) at each run.
pub(crate) struct HeldRun {
    system: System,
    #[cfg(feature = "jit")]
    native: Option<motus_compile::JitCompiled>,
}

impl HeldRun {
    fn new(held: &FirstOrderSystem) -> HeldRun {
        HeldRun {
            system: System::Explicit(held.clone()),
            #[cfg(feature = "jit")]
            native: None,
        }
    }

    /// The model's parameter values (those before the modes) set to `held`'s.
    fn take_parameters(&mut self, held: &FirstOrderSystem) -> Result<(), motus_compile::CompileError> {
        let System::Explicit(s) = &mut self.system else { unreachable!("explicit") };
        let n = held.parameter_values().len() - held.switch_count();
        for i in 0..n {
            let v = held.parameter_values()[i];
            if s.parameter_values()[i].to_bits() != v.to_bits() {
                s.set_parameter(held.parameters()[i], v)?;
            }
        }
        Ok(())
    }
}

fn add(total: &mut Stats, s: &Stats) {
    total.accepted += s.accepted;
    total.rejected = total.rejected.zip(s.rejected).map(|(a, b)| a + b);
    total.rhs_evaluations += s.rhs_evaluations;
    total.jacobian_evaluations += s.jacobian_evaluations;
    total.lu_decompositions = total.lu_decompositions.zip(s.lu_decompositions).map(|(a, b)| a + b);
}

/// How a piece ended.
enum PieceEnd {
    /// At its `t_end`.
    End,
    /// A stop condition: the run ends.
    Stop(f64, String, usize),
    /// Switch `k` crossed at `t`, state `y`.
    Switch(usize, f64, Vec<f64>),
}

/// Solve `held` (a held system with at least one switch) from `options.t0` to `options.t_end`,
/// segment by segment; `options` has the run's method, tolerances, output and limits. The
/// run's copy of the system and its native code are `prepared`'s, made by its first run.
pub(super) fn run(
    stop_when: &[motus_model::StopCondition],
    record_when: &[motus_model::StopCondition],
    prepared: &Prepared,
    held: &FirstOrderSystem,
    options: &Options,
    jit: bool,
    sink: &mut dyn RowSink,
) -> Ended {
    let mut copy = prepared.held_run.take().unwrap_or_else(|| HeldRun::new(held));
    let ended = run_held(stop_when, record_when, prepared, held, &mut copy, options, jit, sink);
    prepared.held_run.replace(Some(copy));
    ended
}

#[allow(clippy::too_many_arguments)]
fn run_held(
    stop_when: &[motus_model::StopCondition],
    record_when: &[motus_model::StopCondition],
    prepared: &Prepared,
    held: &FirstOrderSystem,
    copy: &mut HeldRun,
    options: &Options,
    jit: bool,
    sink: &mut dyn RowSink,
) -> Ended {
    let (file, y0, outputs) = (prepared.file.as_str(), prepared.y0.as_slice(), prepared.outputs.as_ref());
    let projection = prepared.projection.as_ref();
    let mut stats = Stats { rejected: Some(0), lu_decompositions: Some(0), ..Stats::default() };
    let mut crossings = Vec::new();
    let fail = |stats: Stats, failure: anyhow::Error, sink_failed: bool, crossings: Vec<crate::Crossing>| {
        Ended { stop: None, crossings, stats, failure: Some(failure), sink_failed }
    };
    if let Err(e) = copy.take_parameters(held) {
        return fail(stats, anyhow::anyhow!("{file}: {e}"), false, crossings);
    }
    #[cfg(feature = "jit")]
    let HeldRun { system, native } = copy;
    #[cfg(not(feature = "jit"))]
    let HeldRun { system } = copy;
    let System::Explicit(s) = &mut *system else { unreachable!("explicit") };
    initial_modes(s, options.t0, y0);
    #[cfg(feature = "jit")]
    if jit && s.dimension() > 0 && native.is_none() {
        match s.jit_rhs() {
            Ok(compiled) => *native = Some(compiled),
            Err(e) => {
                let e = anyhow::anyhow!(
                    "{file}: cannot compile to native code: {e} (--interpreter runs without it)"
                );
                return fail(stats, e, false, crossings);
            }
        }
    }
    #[cfg(feature = "jit")]
    let mut native = if jit { native.as_mut() } else { None };
    #[cfg(not(feature = "jit"))]
    let _ = jit;
    let grid = match options.output {
        Output::Grid(dt) => Some(RunGrid::new(options.t0, options.t_end, dt)),
        Output::Steps => None,
    };
    let span = options.t_end - options.t0;
    let (mut t, mut y) = (options.t0, y0.to_vec());
    let mut first_row = true;
    let mut zero_length = 0usize;
    loop {
        // the piece: on the grid from a grid time, else to the next grid time first
        let (piece_end, output, keep) = match grid {
            None => (options.t_end, Output::Steps, Keep::All),
            Some(g) if g.grid_time_at(t) == Some(t) => (options.t_end, options.output, Keep::All),
            Some(g) => (g.next_after(t), Output::Steps, Keep::Last),
        };
        let used = stats.accepted + stats.rejected.unwrap_or(0);
        if used >= options.max_steps {
            let error = SolveError::TooManySteps { t, max_steps: options.max_steps };
            return fail(stats, solve_error(file, system, error), false, std::mem::take(&mut crossings));
        }
        let piece_options = Options {
            t0: t,
            t_end: piece_end,
            output,
            max_steps: options.max_steps - used,
            ..options.clone()
        };
        let System::Explicit(s) = &*system else { unreachable!("explicit") };
        // the stop conditions, then the recorded ones, then the switches: one evaluation of
        // all their values per point
        let mut watched = stop::watched(stop_when, record_when);
        let n_stops = watched.len();
        watched.extend(switches_watched(s));
        let conditions = system.condition_values(&prepared.extra_tape);
        let events = stop::shared_events(watched, segment_values(system, conditions, n_stops));
        #[cfg(feature = "jit")]
        if let Some(native) = &mut native
            && let Err(e) = native.set_parameters(s.parameter_values())
        {
            return fail(stats, anyhow::anyhow!("{file}: {e}"), false, std::mem::take(&mut crossings));
        }
        let result = {
            let rhs = |tt: f64, yy: &[f64], dy: &mut [f64]| {
                #[cfg(feature = "jit")]
                if let Some(native) = &native {
                    return native.call(tt, yy, dy);
                }
                s.rhs(tt, yy, dy)
            };
            // with [constraints]: projected after each accepted step, the drift measured
            let ode = projection::Projected { dim: s.dimension(), rhs, projection };
            let mut rows = WithReactions::new(file, system, outputs, &mut *sink);
            rows.stops = stop_when.len();
            rows.record_texts = record_when.iter().map(|c| c.text.clone()).collect();
            let mut piece = Piece { rows: &mut rows, keep, grid, first: !first_row, pending: None };
            let mut watched = projection::Watched { inner: &mut piece, projection };
            let solved = solve_into(&ode, &y, &piece_options, &events, &mut watched);
            let last = piece.pending.clone();
            let end = match &solved {
                Ok(done) => match &done.stop {
                    Some(stop) if stop.event >= n_stops => {
                        let (tc, yc) = last.clone().expect("the crossing's row");
                        // the crossing is a row of the run only with rows at the steps
                        let on_grid = grid.is_none_or(|g| g.grid_time_at(tc) == Some(tc));
                        piece.flush(on_grid).map(|()| PieceEnd::Switch(stop.event - n_stops, tc, yc))
                    }
                    Some(stop) => {
                        piece.flush(true).map(|()| PieceEnd::Stop(stop.t, stop.name.clone(), stop.event))
                    }
                    None => piece.flush(true).map(|()| PieceEnd::End),
                },
                Err(_) => Ok(PieceEnd::End),
            };
            crossings.append(&mut rows.crossings);
            (solved, end, rows.error.take(), last)
        };
        let (solved, end, row_error, last) = result;
        match solved {
            Ok(done) => add(&mut stats, &done.stats),
            Err(f) => {
                add(&mut stats, &f.stats);
                let (failure, sink_failed) = match (f.error, row_error) {
                    (SolveError::Halted { .. }, Some((e, sink))) => (e, sink),
                    (error, _) => (solve_error(file, system, error), false),
                };
                return fail(stats, failure, sink_failed, std::mem::take(&mut crossings));
            }
        }
        first_row = false;
        let end = match end {
            Ok(end) => end,
            Err((e, sink_failed)) => return fail(stats, e, sink_failed, std::mem::take(&mut crossings)),
        };
        match end {
            PieceEnd::End if piece_end >= options.t_end => {
                return Ended { stop: None, crossings, stats, failure: None, sink_failed: false };
            }
            PieceEnd::End => {
                let (tc, mut yc) = last.expect("the piece's last row");
                // (a grid row comes from the dense output: back onto the constraints)
                if let Some(p) = projection {
                    p.project(tc, &mut yc);
                }
                (t, y) = (tc, yc);
            }
            PieceEnd::Stop(t, condition, index) => {
                // the stop conditions are the first events: the event's index is the condition's
                let stop = Some(crate::Stop { condition, index, t });
                return Ended { stop, crossings, stats, failure: None, sink_failed: false };
            }
            PieceEnd::Switch(k, tc, yc) => {
                zero_length = if tc - t <= ZERO_LENGTH * span { zero_length + 1 } else { 0 };
                let System::Explicit(s) = &mut *system else { unreachable!("explicit") };
                if zero_length >= MAX_ZERO_LENGTH_SEGMENTS {
                    let state: Vec<String> =
                        s.state_names().iter().zip(&yc).map(|(n, v)| format!("{n} = {}", Num(*v))).collect();
                    let e = anyhow::anyhow!(
                        "{file}: the switch `{}` flips back at once at t = {} ({}): the motion slides along \
                         the switch (a sliding mode, as dry friction sticking), which motus does not solve; \
                         end the run there with stop_when, or write a force that holds the state there",
                        s.switch_texts()[k],
                        Num(tc),
                        state.join(", ")
                    );
                    return fail(stats, e, false, std::mem::take(&mut crossings));
                }
                // the crossed site flips; any other found past its side at the crossing too
                let mut modes = s.modes().to_vec();
                modes[k] = -modes[k];
                s.set_modes(&modes);
                let mut w = vec![0.0; modes.len()];
                s.switch_arguments(tc, &yc, &mut w);
                for (j, m) in modes.iter_mut().enumerate() {
                    if j != k {
                        *m = side(w[j], *m);
                    }
                }
                s.set_modes(&modes);
                // the located crossing comes from the dense output: back onto the constraints
                let mut yc = yc;
                if let Some(p) = projection {
                    p.project(tc, &mut yc);
                }
                (t, y) = (tc, yc);
            }
        }
    }
}
