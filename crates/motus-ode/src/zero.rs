//! A system of dimension 0 (a prescribed motion: every coordinate a function of `t`): there is
//! nothing to integrate, so the "solve" is the output times and the events, which may still
//! depend on `t` (a reaction that changes sign).

use std::ops::ControlFlow;

use crate::event::{Watch, locate};
use crate::options::Grid;
use crate::{Event, Options, Output, Sink, SolveError, StopInfo};

/// Points at which the events are watched in each output interval (as in a step of the
/// explicit methods: its end and 7 interior points).
const WATCH_POINTS: u64 = 8;

/// The rows of a dimension-0 system on `options`' output times (with [`Output::Steps`] the one
/// "step" `[t0, t_end]`), stopping at the first transition of an event, located to adjacent
/// floats by the same search as for other systems.
pub(crate) fn solve(
    options: &Options,
    events: &[Event],
    sink: &mut dyn Sink,
) -> Result<Option<StopInfo>, SolveError> {
    let (t0, t_end) = (options.t0, options.t_end);
    let grid = match options.output {
        Output::Grid(dt) => Grid::new(t0, t_end, dt),
        Output::Steps => Grid::new(t0, t_end, t_end - t0),
    };
    let mut watches: Vec<Watch> = events.iter().map(|e| Watch::new(e.value(t0, &[]))).collect();
    emit(sink, t0)?;
    let (mut before, mut last) = (t0, t0);
    for k in 1..=grid.intervals() {
        let after = grid.time(k);
        // the events at the watch points of (before, after], earliest transition first
        for j in 1..=WATCH_POINTS {
            let t = if j == WATCH_POINTS {
                after
            } else {
                before + (after - before) * j as f64 / WATCH_POINTS as f64
            };
            let mut first: Option<(f64, usize)> = None;
            let mut crossings: Vec<(f64, usize)> = Vec::new();
            for (i, (event, watch)) in events.iter().zip(&mut watches).enumerate() {
                let g = event.value(t, &[]);
                if let Some(target) = watch.target(event.direction)
                    && target.holds(g)
                {
                    let a = (last, watch.value());
                    let (at, _) = locate(event, target, a, (t, g), Vec::new(), &mut |_, _| Ok(()))?;
                    if !event.is_terminal() {
                        crossings.push((at, i));
                    } else if first.is_none_or(|(best, _)| at < best) {
                        first = Some((at, i));
                    }
                }
                watch.observe(g);
            }
            last = t;
            // recorded events: in time order, none after the stop
            crossings.sort_by(|(a, i), (b, j)| a.total_cmp(b).then(i.cmp(j)));
            for (at, i) in crossings {
                if first.is_some_and(|(stop, _)| at > stop) {
                    break;
                }
                if sink.crossing(i, at, &[]).is_break() {
                    return Err(SolveError::Halted { t: at });
                }
            }
            if let Some((at, i)) = first {
                emit(sink, at)?;
                return Ok(Some(StopInfo { t: at, event: i, name: events[i].name.clone() }));
            }
        }
        emit(sink, after)?;
        before = after;
    }
    Ok(None)
}

fn emit(sink: &mut dyn Sink, t: f64) -> Result<(), SolveError> {
    match sink.row(t, &[]) {
        ControlFlow::Continue(()) => Ok(()),
        ControlFlow::Break(()) => Err(SolveError::Halted { t }),
    }
}
