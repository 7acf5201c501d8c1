//! Recorded crossings (`[simulate] record_when`, `--record-when`, `Settings::record_when`):
//! each time a condition becomes true the run records the condition, the time located to the
//! solver's accuracy by motus-ode's event machinery (`Event::recorded`, the same search as a
//! stop's), and the full row there (states, reactions, `[outputs]`), and goes on. A period is
//! then read from one run: the times between crossings of the same condition.

use crate::Crossing;
use motus_model::{Model, StopCondition};

/// The conditions a run watches: its stop conditions, then its recorded ones (the order of
/// the condition tape's outputs and of the events, so an event's index says which it is).
pub(crate) fn watched(model: &Model) -> impl Iterator<Item = &StopCondition> {
    model.stop_when.iter().chain(&model.record_when)
}

/// The CSV of `crossings` (`--crossings FILE`): `condition,` then the run's `columns`, one line
/// per crossing in time order; the condition quoted as CSV quotes a field (`""` for `"`), the
/// numbers as the trajectory's CSV writes them (`{:?}`: they read back to the same f64).
pub(crate) fn write_csv(
    out: &mut dyn std::io::Write,
    columns: &[String],
    crossings: &[Crossing],
) -> std::io::Result<()> {
    writeln!(out, "condition,{}", columns.join(","))?;
    for c in crossings {
        write!(out, "\"{}\"", c.condition.replace('"', "\"\""))?;
        for v in &c.values {
            write!(out, ",{v:?}")?;
        }
        writeln!(out)?;
    }
    Ok(())
}
