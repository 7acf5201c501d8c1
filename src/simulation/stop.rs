//! Stop conditions given to a run (`Settings::stop_when`, `--stop-when CONDITION`) and
//! recorded ones (`Settings::record_when`, `--record-when CONDITION`), read as
//! `[simulate] stop_when` reads one (comparisons `<`, `<=`, `>`, `>=` joined by `and`/`or`, between expressions of
//! `t`, the parameters, the free coordinates and their rates, and the reactions), the
//! diagnostics naming the setting or the flag instead of a place in the file; and each
//! condition as the solver's event.

use motus_expr::parse::{condition_inclusive, parse_condition};
use motus_model::{ConditionError, Model, StopCondition};
use motus_ode::{Direction, Event};
use std::sync::Arc;

/// What a condition given to a run is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Purpose {
    /// It ends the run (`stop_when`).
    Stop,
    /// Its crossings are recorded (`record_when`).
    Record,
}

/// `text` read as a stop condition of `model`; `flag`: given on the command line.
pub(crate) fn stop_condition(model: &Model, text: &str, flag: bool) -> anyhow::Result<StopCondition> {
    condition(model, text, Purpose::Stop, flag)
}

/// `text` read as a condition of `model` for `purpose`; `flag`: given on the command line.
pub(crate) fn condition(
    model: &Model,
    text: &str,
    purpose: Purpose,
    flag: bool,
) -> anyhow::Result<StopCondition> {
    let text = text.trim();
    let (name, example) = match (purpose, flag) {
        (Purpose::Stop, true) => ("--stop-when", "--stop-when \"y < 0\""),
        (Purpose::Stop, false) => ("stop_when", "\"y < 0\""),
        (Purpose::Record, true) => ("--record-when", "--record-when \"phi' < 0\""),
        (Purpose::Record, false) => ("record_when", "\"phi' < 0\""),
    };
    // read as the file's `[simulate] stop_when` is (motus-model's one reader of conditions)
    model.condition(text).map_err(|e| match e {
        ConditionError::UnknownName { name: unknown, hint, .. } => {
            anyhow::anyhow!("{name} \"{text}\": `{unknown}` is not a name of this model; {hint}")
        }
        ConditionError::Parse(_) => {
            let at = e.span();
            let message = e.message();
            match text.get(at.start..at.end).filter(|x| !x.is_empty()) {
                Some(x) => anyhow::anyhow!("{name} \"{text}\": {message} (at `{x}`), e.g. {example}"),
                None => anyhow::anyhow!("{name} \"{text}\": {message}, e.g. {example}"),
            }
        }
    })
}

/// Whether a stop condition includes equality: every comparison is `<=` or `>=` (the text was
/// read as a condition, so it reads again).
fn inclusive(c: &StopCondition) -> bool {
    parse_condition(&c.text).is_ok_and(|parsed| condition_inclusive(&parsed))
}

/// Every watched value of a run at `(t, y)`, into `out`: the conditions' `value`s (and, in a
/// switched run, the switches' arguments after them).
pub(crate) type ConditionValues = Arc<dyn Fn(f64, &[f64], &mut [f64]) + Send + Sync>;

/// One event of a run over its shared values: the event's name, direction, whether it ends
/// the run; event `i` watches output `i` of the values.
pub(crate) struct Watched {
    pub(crate) name: String,
    pub(crate) direction: Direction,
    pub(crate) terminal: bool,
}

/// The stop conditions, then the recorded ones (`records`), as watched values: `value < 0`
/// becomes true falling through zero.
pub(crate) fn watched(stops: &[StopCondition], records: &[StopCondition]) -> Vec<Watched> {
    let terminal = stops.iter().map(|_| true).chain(records.iter().map(|_| false));
    stops
        .iter()
        .chain(records)
        .zip(terminal)
        .map(|(c, terminal)| {
            let direction = match (c.below, inclusive(c)) {
                (true, false) => Direction::Falling,
                (true, true) => Direction::FallingToZero,
                (false, false) => Direction::Rising,
                (false, true) => Direction::RisingToZero,
            };
            Watched { name: c.text.clone(), direction, terminal }
        })
        .collect()
}

/// The stop conditions, then the recorded ones (`records`), as the solver's events (the
/// recorded ones [`Event::recorded`]: they do not stop the run). `values(t, y, out)` computes
/// every condition's `value` at once (one tape, in this order), so event `i` is stop condition
/// `i`, and event `stops.len() + j` recorded condition `j`.
pub(crate) fn events(
    stops: &[StopCondition],
    records: &[StopCondition],
    values: ConditionValues,
) -> Vec<Event> {
    shared_events(watched(stops, records), values)
}

/// How many points' values [`shared_events`] keeps: motus-ode looks at every event at the
/// same 8 points of a step (7 from the dense output and the step's end), event after event.
const SHARED_POINTS: usize = 16;

/// The values at the last [`SHARED_POINTS`] points `(t, y)` looked at, newest last.
#[derive(Default)]
struct SharedPoints {
    points: Vec<(f64, Vec<f64>, Vec<f64>)>,
    next: usize,
}

/// `watched` as the solver's events, all reading one evaluation of `values` per point: the
/// solver asks each event at the same points of a step in turn, and each asking the whole
/// tape would evaluate it once per event (n events, n evaluations of every watched value).
/// The first event to ask at a point evaluates every value there; the others read them.
pub(crate) fn shared_events(watched: Vec<Watched>, values: ConditionValues) -> Vec<Event> {
    let n = watched.len();
    let shared = Arc::new(std::sync::Mutex::new(SharedPoints::default()));
    watched
        .into_iter()
        .enumerate()
        .map(|(i, w)| {
            let (values, shared) = (values.clone(), shared.clone());
            let g = move |t: f64, y: &[f64]| {
                // (a poisoned lock only means another event's evaluation panicked)
                let mut shared = shared.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
                let same = |(tp, yp, _): &&(f64, Vec<f64>, Vec<f64>)| {
                    tp.to_bits() == t.to_bits() && yp.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits())
                };
                if let Some((_, _, out)) = shared.points.iter().find(same) {
                    return out[i];
                }
                // the oldest point's buffers reused once there are enough (no allocation then)
                if shared.points.len() < SHARED_POINTS {
                    shared.points.push((t, y.to_vec(), vec![0.0; n]));
                    shared.next = shared.points.len() % SHARED_POINTS;
                    let (_, _, out) = shared.points.last_mut().expect("just pushed");
                    values(t, y, out);
                    return out[i];
                }
                let k = shared.next;
                shared.next = (k + 1) % SHARED_POINTS;
                let (tp, yp, out) = &mut shared.points[k];
                *tp = t;
                yp.clear();
                yp.extend_from_slice(y);
                values(t, y, out);
                out[i]
            };
            if w.terminal {
                Event::new(w.name, w.direction, g)
            } else {
                Event::recorded(w.name, w.direction, g)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use motus_expr::{Expr, Span};
    use motus_ode::{FnSystem, Options, solve};
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// `y > threshold` as a stop condition (its value is not read: the events read `values`).
    fn above(threshold: f64) -> StopCondition {
        StopCondition {
            text: format!("y > {threshold}"),
            value: Expr::rational(0, 1),
            below: false,
            span: Span::new(0, 0),
        }
    }

    /// `y' = cos(t)` from 0 to 3 watched by `y > threshold` for each threshold (stop
    /// conditions): the solution's stop, its accepted steps, and how many times the values
    /// of all the conditions were computed.
    fn watch(thresholds: &[f64]) -> (Option<motus_ode::StopInfo>, usize, usize) {
        let evaluations = Arc::new(AtomicUsize::new(0));
        let counted = evaluations.clone();
        let thresholds_owned = thresholds.to_vec();
        let values: ConditionValues = Arc::new(move |_t: f64, y: &[f64], out: &mut [f64]| {
            counted.fetch_add(1, Ordering::Relaxed);
            for (o, h) in out.iter_mut().zip(&thresholds_owned) {
                *o = y[0] - h;
            }
        });
        let stops: Vec<StopCondition> = thresholds.iter().map(|&h| above(h)).collect();
        let events = events(&stops, &[], values);
        let system = FnSystem::new(1, |t: f64, _y: &[f64], dy: &mut [f64]| dy[0] = t.cos());
        let options = Options { rtol: 1e-10, atol: 1e-12, ..Options::new(0.0, 3.0) };
        let solution = solve(&system, &[0.0], &options, &events).unwrap();
        (solution.stop, solution.stats.accepted, evaluations.load(Ordering::Relaxed))
    }

    /// n conditions cost one evaluation of the condition values per point the solver looks at,
    /// as one condition does: at `t0`, then at the 8 points of each accepted step.
    #[test]
    fn every_event_of_a_run_reads_one_evaluation_per_point() {
        // y = sin(t) <= 1: none of these becomes true
        let (stop_one, accepted_one, one) = watch(&[2.0]);
        let (stop_six, accepted_six, six) = watch(&[2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert!(stop_one.is_none() && stop_six.is_none());
        assert_eq!(accepted_one, accepted_six);
        assert_eq!(one, 1 + 8 * accepted_one, "one condition");
        assert_eq!(six, one, "six conditions: {six} evaluations, one condition: {one}");
    }

    /// Each event reads its own value from the shared evaluation: the stop is the condition that
    /// becomes true first (`sin(t) > 1/2` at `t = pi/6`), whatever its place among the others.
    #[test]
    fn each_event_reads_its_own_value() {
        for place in 0..4 {
            let mut thresholds = vec![2.0, 3.0, 0.9];
            thresholds.insert(place, 0.5);
            let (stop, _, _) = watch(&thresholds);
            let stop = stop.expect("sin(t) passes 1/2");
            assert_eq!(stop.event, place);
            assert!((stop.t - std::f64::consts::FRAC_PI_6).abs() < 1e-9, "at {}", stop.t);
        }
    }
}
