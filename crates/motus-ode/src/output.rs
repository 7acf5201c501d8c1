//! What both step loops share: rows of the solution (at the steps or on the grid) handed to a
//! [`Sink`] as they are produced, event detection on the dense output of a step, and the step
//! that lands on `t_end`.

use std::ops::ControlFlow;

use crate::event::{Watch, locate};
use crate::options::Grid;
use crate::{Event, Options, Output, SolveError, StopInfo};

/// Where the rows of a solve go, one at a time, as the solver produces them (see
/// [`solve_into`](crate::solve_into)): a file writer keeps memory bounded whatever the number of
/// rows. [`solve`](crate::solve) collects them into a [`Solution`](crate::Solution).
pub trait Sink {
    /// The row `(t, y)`; rows come in increasing `t`, the first at `t0`. `y` is only borrowed
    /// (the solver reuses the buffer). [`ControlFlow::Break`] ends the solve with
    /// [`SolveError::Halted`] (say, after a write error the sink keeps for its caller).
    fn row(&mut self, t: f64, y: &[f64]) -> ControlFlow<()>;

    /// A transition of the recorded event `event` (index in the slice given to the solve,
    /// [`Event::recorded`]) located at `t` with the state `y` there. Crossings come in
    /// increasing `t` (none after a stop), each before the rows of the step it lies in.
    /// [`ControlFlow::Break`] ends the solve as for [`Sink::row`]. The default ignores them.
    fn crossing(&mut self, _event: usize, _t: f64, _y: &[f64]) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }
}

/// The rows kept in memory, as [`Solution`](crate::Solution) has them.
pub(crate) struct Rows {
    pub(crate) t: Vec<f64>,
    pub(crate) y: Vec<f64>,
}

impl Rows {
    /// Room for the rows of `o`'s grid (known in advance up to a stop), up to a bound.
    pub(crate) fn for_options(dim: usize, o: &Options) -> Self {
        let rows = match o.output {
            Output::Steps => 64,
            Output::Grid(dt) => {
                Grid::new(o.t0, o.t_end, dt).intervals().saturating_add(1).min(1 << 16) as usize
            }
        };
        Self { t: Vec::with_capacity(rows), y: Vec::with_capacity(rows * dim) }
    }
}

/// Where a solve's rows go: the rows kept in memory for [`solve`](crate::solve), written in
/// place (a grid row's state is interpolated straight into the rows' buffer), or any sink.
pub(crate) enum Target<'s> {
    Rows(&'s mut Rows),
    Sink(&'s mut dyn Sink),
}

impl Target<'_> {
    /// The target as a sink, for the step loops that write a row at a time.
    pub(crate) fn as_sink(&mut self) -> &mut dyn Sink {
        match self {
            Target::Rows(rows) => *rows,
            Target::Sink(sink) => *sink,
        }
    }
}

impl Sink for Rows {
    fn row(&mut self, t: f64, y: &[f64]) -> ControlFlow<()> {
        self.t.push(t);
        self.y.extend_from_slice(y);
        ControlFlow::Continue(())
    }
}

/// The dense output of the step just accepted: writes the state at `t` (in the step) into the
/// slice.
pub(crate) type StateAt<'s> = dyn FnMut(f64, &mut [f64]) -> Result<(), SolveError> + 's;

/// A step's state inside it, as the row writer takes it: generic, so that a step's rows call
/// its dense output directly (through `StateAt`, every row paid an indirect call and the
/// closure's frame); the events, rarer, keep `StateAt`.
pub(crate) trait StateFn: FnMut(f64, &mut [f64]) -> Result<(), SolveError> {}
impl<F: FnMut(f64, &mut [f64]) -> Result<(), SolveError> + ?Sized> StateFn for F {}

/// Number of sub-intervals of a step on which event functions are sampled.
pub(crate) const EVENT_SAMPLES: usize = 8;

/// The step from `t` that lands on `t_end` exactly: `t + h == t_end` in floating point.
pub(crate) fn step_to(t: f64, t_end: f64) -> f64 {
    let mut h = t_end - t;
    for _ in 0..8 {
        let reached = t + h;
        if reached == t_end {
            break;
        }
        h = if reached < t_end { h.next_up() } else { h.next_down() };
    }
    h
}

/// The watched events and the buffers their sampling reuses from step to step.
pub(crate) struct Events<'e> {
    events: &'e [Event],
    watches: Vec<Watch>,
    dim: usize,
    /// The interior sample times of the current step, and the states there (row-major).
    times: [f64; EVENT_SAMPLES - 1],
    states: Vec<f64>,
    /// The transitions of recorded events found in the current step: `(event, t, y)`.
    crossings: Vec<(usize, f64, Vec<f64>)>,
}

impl<'e> Events<'e> {
    /// The events as seen at the initial point `(t0, y0)`.
    pub(crate) fn new(events: &'e [Event], t0: f64, y0: &[f64]) -> Self {
        let dim = y0.len();
        let watches = events.iter().map(|e| Watch::new(e.value(t0, y0))).collect();
        let states = if events.is_empty() { Vec::new() } else { vec![0.0; (EVENT_SAMPLES - 1) * dim] };
        Self { events, watches, dim, times: [0.0; EVENT_SAMPLES - 1], states, crossings: Vec::new() }
    }

    /// The earliest transition of any terminal event in the step `(a, b]` (state `yb` at `b`),
    /// located: `(event, t, y)`. Updates every watch that did not fire. Every transition of a
    /// recorded event in the step is located into `self.crossings` (the watch re-arms when the
    /// condition is false again at a later sample).
    pub(crate) fn detect(
        &mut self,
        (a, b): (f64, f64),
        yb: &[f64],
        state: &mut StateAt,
    ) -> Result<Option<(usize, f64, Vec<f64>)>, SolveError> {
        if self.events.is_empty() {
            return Ok(None);
        }
        let dim = self.dim;
        for (j, (tj, yj)) in self.times.iter_mut().zip(self.states.chunks_exact_mut(dim)).enumerate() {
            *tj = a + (b - a) * ((j + 1) as f64 / EVENT_SAMPLES as f64);
            state(*tj, yj)?;
        }
        let samples = self.times.iter().copied().zip(self.states.chunks_exact(dim)).chain([(b, yb)]);

        let mut first: Option<(usize, f64, Vec<f64>)> = None;
        for (i, (event, watch)) in self.events.iter().zip(self.watches.iter_mut()).enumerate() {
            let mut previous = a;
            for (tj, yj) in samples.clone() {
                let g = event.value(tj, yj);
                if let Some(target) = watch.target(event.direction)
                    && target.holds(g)
                {
                    let (te, ye) =
                        locate(event, target, (previous, watch.value()), (tj, g), yj.to_vec(), state)?;
                    if !event.is_terminal() {
                        self.crossings.push((i, te, ye));
                        watch.observe(g);
                        previous = tj;
                        continue;
                    }
                    if first.as_ref().is_none_or(|(_, t_first, _)| te < *t_first) {
                        first = Some((i, te, ye));
                    }
                    break;
                }
                watch.observe(g);
                previous = tj;
            }
        }
        Ok(first)
    }

    /// The crossings of the step up to the stop at `until` (all without a stop) to the sink,
    /// in increasing time (the lower index first on a tie).
    fn deliver_crossings(&mut self, until: Option<f64>, out: &mut Recorder) -> Result<(), SolveError> {
        if self.crossings.is_empty() {
            return Ok(());
        }
        let mut crossings = std::mem::take(&mut self.crossings);
        crossings.sort_by(|(i, a, _), (j, b, _)| a.total_cmp(b).then(i.cmp(j)));
        for (i, t, y) in crossings.drain(..) {
            if until.is_some_and(|te| t > te) {
                break;
            }
            if out.crossing(i, t, &y).is_break() {
                return Err(SolveError::Halted { t });
            }
        }
        self.crossings = crossings;
        Ok(())
    }

    /// Whether there are events to watch: without, a step has nothing to detect, deliver or
    /// stop at, and the step loops skip `stop` (a call a step).
    #[inline]
    pub(crate) fn watching(&self) -> bool {
        !self.events.is_empty()
    }

    /// The name of event `i`.
    pub(crate) fn name(&self, i: usize) -> &str {
        &self.events[i].name
    }

    /// The stop in the step `(a, b]`, if an event fires there: the grid rows before it and the
    /// row at the located time recorded in `out`.
    pub(crate) fn stop(
        &mut self,
        span: (f64, f64),
        yb: &[f64],
        state: &mut StateAt,
        out: &mut Recorder,
    ) -> Result<Option<StopInfo>, SolveError> {
        let first = self.detect(span, yb, state)?;
        self.deliver_crossings(first.as_ref().map(|(_, te, _)| *te), out)?;
        let Some((event, te, ye)) = first else { return Ok(None) };
        out.record_until(te, state)?;
        out.push(te, &ye)?;
        Ok(Some(StopInfo { t: te, event, name: self.name(event).to_owned() }))
    }
}

/// The rows of the solution as they are produced, handed to the sink.
pub(crate) struct Recorder<'s> {
    dim: usize,
    target: Target<'s>,
    /// The state of a grid row from the dense output (reused: no allocation per row).
    row: Vec<f64>,
    grid: Option<Grid>,
    /// Index of the next grid point to record.
    next: u64,
}

impl<'s> Recorder<'s> {
    pub(crate) fn new(dim: usize, o: &Options, target: Target<'s>) -> Self {
        let grid = match o.output {
            Output::Steps => None,
            Output::Grid(dt) => Some(Grid::new(o.t0, o.t_end, dt)),
        };
        Self { dim, target, row: vec![0.0; dim], grid, next: 1 }
    }

    /// A recorded crossing to the sink (the rows kept in memory have no place for one).
    fn crossing(&mut self, event: usize, t: f64, y: &[f64]) -> ControlFlow<()> {
        match &mut self.target {
            Target::Rows(_) => ControlFlow::Continue(()),
            Target::Sink(sink) => sink.crossing(event, t, y),
        }
    }

    pub(crate) fn push(&mut self, t: f64, y: &[f64]) -> Result<(), SolveError> {
        debug_assert_eq!(y.len(), self.dim);
        let flow = match &mut self.target {
            Target::Rows(rows) => rows.row(t, y),
            Target::Sink(sink) => sink.row(t, y),
        };
        match flow {
            ControlFlow::Continue(()) => Ok(()),
            ControlFlow::Break(()) => Err(SolveError::Halted { t }),
        }
    }

    /// The row at `t` whose state `state` writes: into the rows' own buffer when they are kept
    /// in memory, through the reused row buffer otherwise.
    fn push_from<F: StateFn + ?Sized>(&mut self, t: f64, state: &mut F) -> Result<(), SolveError> {
        match &mut self.target {
            Target::Rows(rows) => {
                let start = rows.y.len();
                // Room for the row (`state` writes every component): a copy of the row buffer
                // costs less than `resize`'s fill loop.
                rows.y.extend_from_slice(&self.row);
                state(t, &mut rows.y[start..])?;
                rows.t.push(t);
                Ok(())
            }
            Target::Sink(_) => {
                let mut row = std::mem::take(&mut self.row);
                let pushed = state(t, &mut row).and_then(|()| self.push(t, &row));
                self.row = row;
                pushed
            }
        }
    }

    /// Records a step ending at `end` (`t_end` exactly for the last step) with state `y_end`.
    pub(crate) fn record_step<F: StateFn + ?Sized>(
        &mut self,
        end: f64,
        y_end: &[f64],
        state: &mut F,
    ) -> Result<(), SolveError> {
        if self.grid.is_none() {
            return self.push(end, y_end);
        }
        self.record_grid(|tk| tk <= end, end, y_end, state)
    }

    /// Records the grid points before a stop at `te` (the stop row itself is pushed by the caller).
    pub(crate) fn record_until(&mut self, te: f64, state: &mut StateAt) -> Result<(), SolveError> {
        if self.grid.is_none() {
            return Ok(());
        }
        self.record_grid(|tk| tk < te, f64::NAN, &[], state)
    }

    /// Records the grid points accepted by `take`, the one at `end` with `y_end` and the others
    /// from the dense output.
    fn record_grid<F: StateFn + ?Sized>(
        &mut self,
        take: impl Fn(f64) -> bool,
        end: f64,
        y_end: &[f64],
        state: &mut F,
    ) -> Result<(), SolveError> {
        let Some(grid) = self.grid else { return Ok(()) };
        let n = grid.intervals();
        let t_end = grid.time(n);
        while self.next <= n {
            let tk = grid.time(self.next);
            // An interior point that rounds onto t_end is not repeated.
            if self.next < n && tk >= t_end {
                self.next += 1;
                continue;
            }
            if !take(tk) {
                break;
            }
            if tk == end {
                self.push(tk, y_end)?;
            } else {
                self.push_from(tk, state)?;
            }
            self.next += 1;
        }
        Ok(())
    }
}
