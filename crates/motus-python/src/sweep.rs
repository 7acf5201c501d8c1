//! `motus.sweep`'s native half: a [`motus::sweep::Plan`] whose runs Python asks for by range
//! of run indices (all cores in one process, or one batch per Dask task).

use crate::{PyModel, RunOptions, model_error};
use motus::sweep::{Grid, Plan, Random};
use pyo3::prelude::*;

/// A sweep's plan: the runs `0..len`, each a row.
#[pyclass(module = "motus._motus", name = "Plan", frozen)]
pub(crate) struct PyPlan {
    plan: Plan,
}

/// One row as Python gets it: `(run, values, stop, t, state, min, max, steps, error)`, `stop`
/// the condition (`None`: reached `t_end`), a failed run with only `run`, `values` and `error`.
type RowTuple = (
    usize,
    Vec<f64>,
    Option<String>,
    Option<f64>,
    Vec<f64>,
    Vec<f64>,
    Vec<f64>,
    Option<usize>,
    Option<String>,
);

#[pyfunction]
pub(crate) fn plan(
    model: &PyModel,
    options: RunOptions,
    grid: Vec<(String, Vec<f64>)>,
    random: Vec<(String, f64, f64, usize)>,
    seed: u64,
) -> PyResult<PyPlan> {
    let settings = options.settings()?;
    let compiled = model.inner.compile_form(options.form()?).map_err(model_error)?;
    let grids = grid.into_iter().map(|(name, values)| Grid { name, values }).collect();
    let randoms =
        random.into_iter().map(|(name, low, high, count)| Random::new(name, low, high, count)).collect();
    Plan::new(&compiled, settings, grids, randoms, seed).map(|plan| PyPlan { plan }).map_err(model_error)
}

#[pymethods]
impl PyPlan {
    fn __len__(&self) -> usize {
        self.plan.len()
    }

    /// The swept names: the grids', then the random axes'.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.plan.names().iter().map(|n| n.to_string()).collect()
    }

    #[getter]
    fn states(&self) -> Vec<String> {
        self.plan.states().to_vec()
    }

    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.plan.outputs().to_vec()
    }

    /// The runs `start..stop` on `jobs` threads (without the GIL), in index order.
    fn run_range(&self, py: Python<'_>, start: usize, stop: usize, jobs: usize) -> PyResult<Vec<RowTuple>> {
        let rows = py.detach(|| self.plan.run_range(start..stop, jobs.max(1))).map_err(model_error)?;
        Ok(rows
            .into_iter()
            .map(|row| match row.outcome {
                Ok(o) => (
                    row.index,
                    row.values,
                    o.stop.map(|s| s.condition),
                    Some(o.t),
                    o.state,
                    o.min,
                    o.max,
                    Some(o.steps),
                    None,
                ),
                Err(e) => {
                    (row.index, row.values, None, None, Vec::new(), Vec::new(), Vec::new(), None, Some(e))
                }
            })
            .collect())
    }

    /// The rows `start..stop` as `motus sweep --out FILE.csv` writes them (with the header).
    fn csv(&self, py: Python<'_>, start: usize, stop: usize, jobs: usize) -> PyResult<String> {
        let rows = py.detach(|| self.plan.run_range(start..stop, jobs.max(1))).map_err(model_error)?;
        let mut text = self.plan.csv_header();
        for row in &rows {
            text.push_str(&self.plan.csv_row(row));
        }
        Ok(text)
    }
}
