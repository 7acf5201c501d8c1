//! [`Trajectory`]: the result of [`Model::simulate`](crate::Model::simulate), as named columns.

pub use motus_ode::Stats;

/// The condition that ended a run, and when.
#[derive(Clone, Debug, PartialEq)]
pub struct Stop {
    /// The condition as written (`"y < 0"`).
    pub condition: String,
    /// Its index among the run's stop conditions.
    pub index: usize,
    /// The time located (to adjacent floats): the condition holds there, and in the last row.
    pub t: f64,
}

/// A solved trajectory: one column per quantity, `t` first, then the coordinates and their
/// rates (`x`, `x'`, …, in the order of the model's free coordinates), then the reactions;
/// one entry per output time.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    /// The stop condition that ended the run (`None`: it reached `t_end`).
    pub stop: Option<Stop>,
    /// What the solve cost: steps, rejected steps, evaluations of the right-hand side.
    pub stats: Stats,
    /// With `[constraints]`: the largest `|phi|` at the output rows.
    pub drift: Option<f64>,
}

impl Trajectory {
    pub(crate) fn from_rows(
        names: Vec<String>,
        rows: &[Vec<f64>],
        stop: Option<Stop>,
        stats: Stats,
        drift: Option<f64>,
    ) -> Self {
        let columns = (0..names.len()).map(|j| rows.iter().map(|r| r[j]).collect()).collect();
        Trajectory { names, columns, stop, stats, drift }
    }

    /// The column names: `t`, the states, the reactions.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The column `name` (`"t"`, `"x"`, `"x'"`, `"N"`), if there is one.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let j = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[j])
    }

    /// The output times (the column `t`).
    pub fn t(&self) -> &[f64] {
        &self.columns[0]
    }

    /// The number of output rows.
    pub fn len(&self) -> usize {
        self.columns[0].len()
    }

    /// Whether there are no rows (never after a successful run: `t0` is always a row).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i`, in the order of [`names`](Trajectory::names).
    pub fn row(&self, i: usize) -> Option<Vec<f64>> {
        (i < self.len()).then(|| self.columns.iter().map(|c| c[i]).collect())
    }

    /// The columns by name, in order, taken out (owned).
    pub fn into_columns(self) -> Vec<(String, Vec<f64>)> {
        self.names.into_iter().zip(self.columns).collect()
    }
}
