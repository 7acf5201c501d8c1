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

/// Every condition's `value` at `(t, y)`, into `out`.
pub(crate) type ConditionValues = Arc<dyn Fn(f64, &[f64], &mut [f64]) + Send + Sync>;

/// The stop conditions, then the recorded ones (`records`), as the solver's events (the
/// recorded ones [`Event::recorded`]: they do not stop the run): `value < 0` becomes true
/// falling through zero. `values(t, y, out)` computes every condition's `value` at once (one
/// tape, in this order), so event `i` is stop condition `i`, and event `stops.len() + j`
/// recorded condition `j`.
pub(crate) fn events(
    stops: &[StopCondition],
    records: &[StopCondition],
    values: ConditionValues,
) -> Vec<Event> {
    let n = stops.len() + records.len();
    stops
        .iter()
        .chain(records)
        .enumerate()
        .map(|(i, c)| {
            let values = values.clone();
            // Evaluated at 8 points of every step and in the root search: no allocation for
            // the usual handful of conditions.
            let g = move |t: f64, y: &[f64]| {
                let (mut small, mut large) = ([0.0; 8], Vec::new());
                let out = if n <= small.len() {
                    &mut small[..n]
                } else {
                    large.resize(n, 0.0);
                    &mut large[..]
                };
                values(t, y, out);
                out[i]
            };
            let direction = match (c.below, inclusive(c)) {
                (true, false) => Direction::Falling,
                (true, true) => Direction::FallingToZero,
                (false, false) => Direction::Rising,
                (false, true) => Direction::RisingToZero,
            };
            if i < stops.len() {
                Event::new(c.text.clone(), direction, g)
            } else {
                Event::recorded(c.text.clone(), direction, g)
            }
        })
        .collect()
}
