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

/// A crossing of a recorded condition (`[simulate] record_when`, [`Settings::record_when`](crate::Settings::record_when)):
/// the run went on.
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing {
    /// The condition as written (`"phi' < 0"`).
    pub condition: String,
    /// Its index among the run's recorded conditions.
    pub index: usize,
    /// The located time: the condition holds there (as at a stop).
    pub t: f64,
    /// The row at `t`, in the order of the run's columns (`t`, the states, the reactions, the
    /// `[outputs]`).
    pub values: Vec<f64>,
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
    /// Every crossing of the recorded conditions (`record_when`), in time order.
    pub crossings: Vec<Crossing>,
}

impl Trajectory {
    pub(crate) fn from_rows(
        names: Vec<String>,
        rows: &[Vec<f64>],
        stop: Option<Stop>,
        stats: Stats,
        drift: Option<f64>,
        crossings: Vec<Crossing>,
    ) -> Self {
        let columns = (0..names.len()).map(|j| rows.iter().map(|r| r[j]).collect()).collect();
        Trajectory { names, columns, stop, stats, drift, crossings }
    }

    /// The crossings of the recorded conditions (`[simulate] record_when`,
    /// [`Settings::record_when`](crate::Settings::record_when)), in time order: each with its
    /// condition, the located time and the row there ([`Crossing::values`], in the order of
    /// [`names`](Trajectory::names)). The period of a pendulum from one run:
    ///
    /// ```
    /// let model = motus::Model::from_toml(r#"
    ///     [coordinates]
    ///     system = "cylindrical"
    ///     fixed = { r = "l", z = "0" }
    ///     [parameters]
    ///     m = 1.0
    ///     g = 9.81
    ///     l = 1.0
    ///     [forces]
    ///     gravity = "m*g*i"
    ///     tension = "-N*e_r"
    ///     [unknowns]
    ///     N = "the tension"
    ///     [initial]
    ///     phi = 0.5
    ///     "phi'" = 0.0
    /// "#)?;
    /// // phi' becomes negative once a swing: at t = 0+ and then once a period
    /// let settings = motus::Settings::default().t_end(10.0).record_when("phi' < 0");
    /// let run = model.simulate(&settings)?;
    /// let times: Vec<f64> = run.crossings().iter().map(|c| c.t).collect();
    /// let period = times[2] - times[1];
    /// // 4*sqrt(l/g)*K(sin(phi0/2)) = 2.0378679…
    /// assert!((period - 2.0378679).abs() < 1e-6, "{period}");
    /// // the row at a crossing: phi' is 0 there (to the located time's accuracy)
    /// let rate = run.names().iter().position(|n| n == "phi'").unwrap();
    /// assert!(run.crossings()[1].values[rate].abs() < 1e-9);
    /// # Ok::<(), motus::Error>(())
    /// ```
    pub fn crossings(&self) -> &[Crossing] {
        &self.crossings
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
