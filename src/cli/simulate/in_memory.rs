//! A run kept in memory row by row, for the tests and benches written against the command
//! line's engine (the library's own result is [`crate::Trajectory`], by columns).

use super::Settings;
use crate::simulation::{Collect, prepare, run_into};
use motus_model::Model;
use motus_ode::Solution;

/// A trajectory: the columns `t, q, q', …, reactions…` and one row per output time.
#[derive(Clone, Debug)]
pub struct Trajectory {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    pub solution: Solution,
    pub settings: Settings,
    /// The condition that stopped the run, as written, and when.
    pub stop: Option<(f64, String)>,
    /// With `[constraints]`: the largest `|phi|` at the rows.
    pub drift: Option<f64>,
    /// The crossings of the recorded conditions, in time order.
    pub crossings: Vec<crate::Crossing>,
}

/// Derive, compile and solve `model`, the trajectory in memory (`motus simulate` streams it
/// instead: [`prepare`], [`run_into`]).
pub fn simulate(model: &Model, settings: &Settings) -> anyhow::Result<Trajectory> {
    let prepared = prepare(model, settings)?;
    let mut collect = Collect::default();
    let ended = run_into(model, settings, &prepared, &mut collect);
    if let Some(failure) = ended.failure {
        return Err(failure);
    }
    let dim = prepared.dimension();
    let rows = collect.rows;
    let solution = Solution {
        dim,
        t: rows.iter().map(|r| r[0]).collect(),
        y: rows.iter().flat_map(|r| r[1..=dim].iter().copied()).collect(),
        stop: ended.stop.as_ref().map(|s| motus_ode::StopInfo {
            t: s.t,
            event: s.index,
            name: s.condition.clone(),
        }),
        stats: ended.stats,
    };
    let drift = prepared.drift();
    Ok(Trajectory {
        columns: prepared.columns,
        rows,
        solution,
        settings: settings.clone(),
        stop: ended.stop.map(|s| (s.t, s.condition)),
        drift,
        crossings: ended.crossings,
    })
}
