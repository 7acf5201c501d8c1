//! Parameter sweeps: one compiled model simulated at every point of a plan — grids over
//! parameters and initial values (`--grid`), uniform random draws (`--random`, seeded) — on an
//! explicit pool of threads, the rows in the order of the run indices whatever the number of
//! threads. `motus sweep` (src/cli/sweep) and the Python package's `motus.sweep` run it.
//!
//! The run index maps to its values this way: the grids' points in row-major order (the first
//! `--grid` slowest, the last fastest), and at each point the `N` samples of the `--random`
//! axes (all of the same `N`), so `index = point * N + sample`; sample `s` of the `k`-th
//! random axis is [`random::uniform`]`(seed, k, s, low, high)`: the same samples at every
//! grid point (common random numbers).
//!
//! ```
//! use motus::sweep::{Grid, Plan};
//! let compiled = motus::Model::load("examples/pendulum-cylindrical.toml")?.compile()?;
//! let base = motus::Settings::default().t_end(1.0);
//! let plan = Plan::new(&compiled, base, vec![Grid::parse("phi=0.1:0.5:3")?], vec![], 0)?;
//! assert_eq!(plan.len(), 3);
//! let rows = plan.run_range(0..3, 2)?;
//! assert_eq!(rows[2].values, [0.5]);
//! let outcome = rows[2].outcome.as_ref().unwrap();
//! assert_eq!(outcome.t, 1.0); // no stop condition: to t_end
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod format;
pub mod random;
mod spec;

pub use spec::{Grid, Random, SpecError};

use crate::error::Error;
use crate::pipeline::Compiled;
use crate::simulation::{RowSink, Settings};
use crate::trajectory::Stop;
use rayon::prelude::*;
use std::ops::Range;

/// A sweep: a compiled model, the settings common to every run, and the axes.
#[derive(Clone, Debug)]
pub struct Plan {
    compiled: Compiled,
    base: Settings,
    grids: Vec<Grid>,
    randoms: Vec<Random>,
    seed: u64,
    /// The number of samples of the random axes (1 without them).
    samples: usize,
    len: usize,
    /// The states `q1, q1', …` and the `[outputs]`, as the rows give them.
    states: Vec<String>,
    outputs: Vec<String>,
    /// The recorded conditions of every run (`--record-when`, else `[simulate]
    /// record_when`), as written.
    recorded: Vec<String>,
}

/// The crossings of one recorded condition in one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Crossings {
    /// How many times the condition became true.
    pub count: usize,
    /// The time of the first and of the last crossing (none when it never became true).
    pub first: Option<f64>,
    pub last: Option<f64>,
}

/// How one run ended, when it did not fail.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The stop condition that ended the run, and when (none: it reached `t_end`).
    pub stop: Option<Stop>,
    /// The time of the last row (the stop's time, or `t_end`).
    pub t: f64,
    /// The state at `t`, in the order of [`Plan::states`].
    pub state: Vec<f64>,
    /// The least and greatest value of each `[outputs]` column over the run's rows.
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// The solver's accepted steps.
    pub steps: usize,
    /// Each recorded condition's crossings, in the order of [`Plan::recorded`].
    pub crossings: Vec<Crossings>,
}

/// One run of a sweep: its index, the values of the axes ([`Plan::names`]' order), and how it
/// ended or why it failed (the diagnostic of the run: a failing run does not stop a sweep).
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub index: usize,
    pub values: Vec<f64>,
    pub outcome: Result<Outcome, String>,
}

impl Plan {
    /// A plan of `grids` and `randoms` over `compiled`, every run with `base` and its values
    /// set on top. An error for a name that is not a parameter, a free coordinate or its rate,
    /// a name on two axes, `--random` axes of different counts, more runs than `usize`, or
    /// settings that fail before any run (compiling at the first point: the tapes are kept).
    pub fn new(
        compiled: &Compiled,
        base: Settings,
        grids: Vec<Grid>,
        randoms: Vec<Random>,
        seed: u64,
    ) -> Result<Plan, Error> {
        let model = compiled.model();
        let mut known: Vec<String> = model.parameters.iter().map(|p| p.symbol.to_string()).collect();
        for q in model.problem.particles.iter().flat_map(|p| p.placement.free_coordinates()) {
            known.push(q.to_string());
            known.push(q.derivative().to_string());
        }
        let names: Vec<&str> =
            grids.iter().map(|g| g.name.as_str()).chain(randoms.iter().map(|r| r.name.as_str())).collect();
        for (i, name) in names.iter().enumerate() {
            if !known.iter().any(|k| k == name) {
                let hint = motus_expr::suggest::nearest(name, known.clone())
                    .map(|n| format!("did you mean `{n}`?"))
                    .unwrap_or_else(|| format!("the names are {}", known.join(", ")));
                return Err(Error::settings(format!(
                    "{}: `{name}` is neither a parameter nor a free coordinate or its rate; {hint}",
                    model.file.name()
                )));
            }
            if names[..i].contains(name) {
                return Err(Error::settings(format!("`{name}` is swept twice (one axis per name)")));
            }
        }
        let samples = match randoms.first() {
            None => 1,
            Some(first) => {
                if let Some(other) = randoms.iter().find(|r| r.count != first.count) {
                    return Err(Error::settings(other.count_mismatch(first.count).to_string()));
                }
                first.count
            }
        };
        let len = grids
            .iter()
            .try_fold(samples, |n, g| n.checked_mul(g.values.len()))
            .filter(|n| *n > 0)
            .ok_or_else(|| Error::settings("the sweep has no runs, or more than this machine can count"))?;
        // the recorded conditions, read (and checked) before any run
        let (values, _) = base.values(model)?;
        let recorded = values.record_when(model).iter().map(|c| c.text.clone()).collect();
        let mut plan = Plan {
            compiled: compiled.clone(),
            base,
            grids,
            randoms,
            seed,
            samples,
            len,
            states: Vec::new(),
            outputs: model.outputs.iter().map(|o| o.symbol.to_string()).collect(),
            recorded,
        };
        let columns = plan.compiled.columns(&plan.settings(0))?;
        let dimension = columns.len() - 1 - plan.outputs.len() - plan.reaction_count(&columns);
        plan.states = columns[1..1 + dimension].to_vec();
        Ok(plan)
    }

    /// The number of reaction columns among `columns` (`t`, states, reactions, outputs).
    fn reaction_count(&self, columns: &[String]) -> usize {
        let free =
            self.compiled.model().problem.particles.iter().map(|p| p.placement.free_coordinates().len());
        columns.len() - 1 - 2 * free.sum::<usize>() - self.outputs.len()
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Never: a plan has at least one run.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The swept names: the grids', then the random axes'.
    pub fn names(&self) -> Vec<&str> {
        self.grids
            .iter()
            .map(|g| g.name.as_str())
            .chain(self.randoms.iter().map(|r| r.name.as_str()))
            .collect()
    }

    /// The states of [`Outcome::state`].
    pub fn states(&self) -> &[String] {
        &self.states
    }

    /// The `[outputs]` of [`Outcome::min`] and [`Outcome::max`].
    pub fn outputs(&self) -> &[String] {
        &self.outputs
    }

    /// The recorded conditions of [`Outcome::crossings`], as written.
    pub fn recorded(&self) -> &[String] {
        &self.recorded
    }

    /// The values of run `index` (< [`len`](Plan::len)), in the order of [`names`](Plan::names).
    pub fn values(&self, index: usize) -> Vec<f64> {
        let (mut point, sample) = (index / self.samples, index % self.samples);
        let mut values = vec![0.0; self.grids.len()];
        for (value, grid) in values.iter_mut().zip(&self.grids).rev() {
            *value = grid.values[point % grid.values.len()];
            point /= grid.values.len();
        }
        values.extend(
            self.randoms
                .iter()
                .enumerate()
                .map(|(k, r)| random::uniform(self.seed, k, sample, r.low, r.high)),
        );
        values
    }

    /// The settings of run `index`: the base ones with its values set.
    pub fn settings(&self, index: usize) -> Settings {
        let names = self.names();
        let mut settings = self.base.clone();
        for (name, value) in names.into_iter().zip(self.values(index)) {
            settings = settings.set(name, value);
        }
        settings
    }

    /// Run `index`.
    pub fn run(&self, index: usize) -> Row {
        let mut sink = Summary::new(self.states.len(), self.outputs.len());
        let outcome = match self.compiled.run_into(&self.settings(index), &mut sink) {
            Err(e) => Err(one_line(&e.to_string())),
            Ok((ended, _, _)) => match ended.failure {
                Some(failure) => Err(one_line(&format!("{failure:#}"))),
                None => Ok(Outcome {
                    t: ended.stop.as_ref().map_or(sink.t, |s| s.t),
                    stop: ended.stop,
                    state: sink.state,
                    min: sink.min,
                    max: sink.max,
                    steps: ended.stats.accepted,
                    crossings: self.crossings(&ended.crossings),
                }),
            },
        };
        Row { index, values: self.values(index), outcome }
    }

    /// Each recorded condition's count and first and last time among a run's `crossings`
    /// (in time order, each with its condition's index).
    fn crossings(&self, crossings: &[crate::Crossing]) -> Vec<Crossings> {
        let mut out = vec![Crossings { count: 0, first: None, last: None }; self.recorded.len()];
        for c in crossings {
            if let Some(o) = out.get_mut(c.index) {
                o.count += 1;
                o.first = o.first.or(Some(c.t));
                o.last = Some(c.t);
            }
        }
        out
    }

    /// The runs of `range` (within `0..len`) on a pool of `jobs` threads, in index order: the
    /// same rows whatever `jobs`.
    pub fn run_range(&self, range: Range<usize>, jobs: usize) -> Result<Vec<Row>, Error> {
        self.run_range_with(range, jobs, &|| {})
    }

    /// [`run_range`](Plan::run_range), calling `done` after each run (a progress bar).
    pub fn run_range_with(
        &self,
        range: Range<usize>,
        jobs: usize,
        done: &(dyn Fn() + Sync),
    ) -> Result<Vec<Row>, Error> {
        if range.end > self.len || range.start > range.end {
            return Err(Error::settings(format!(
                "runs {}..{} are not within the sweep's 0..{}",
                range.start, range.end, self.len
            )));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.max(1))
            .build()
            .map_err(|e| Error::settings(format!("cannot start {jobs} threads: {e}")))?;
        Ok(pool.install(|| {
            range
                .into_par_iter()
                .map(|i| {
                    let row = self.run(i);
                    done();
                    row
                })
                .collect()
        }))
    }

    /// The `index`-th (1-based) of `count` contiguous ranges of run indices: the first
    /// `len % count` ranges have one run more. Concatenated in order they are `0..len`.
    pub fn shard(&self, index: usize, count: usize) -> Result<Range<usize>, Error> {
        if count == 0 || index == 0 || index > count {
            return Err(Error::settings(format!(
                "--shard {index}/{count}: expected I/N with 1 <= I <= N (the I-th of N parts)"
            )));
        }
        let (base, extra) = (self.len / count, self.len % count);
        let start = (index - 1) * base + (index - 1).min(extra);
        let size = base + usize::from(index - 1 < extra);
        Ok(start..start + size)
    }
}

/// A diagnostic on one line (for a CSV cell or a JSON string).
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Keeps what a row of a sweep needs from a run's rows: the last state and time, the extremes
/// of the outputs (the last columns of each row).
struct Summary {
    t: f64,
    state: Vec<f64>,
    min: Vec<f64>,
    max: Vec<f64>,
}

impl Summary {
    fn new(states: usize, outputs: usize) -> Summary {
        Summary {
            t: f64::NAN,
            state: vec![f64::NAN; states],
            min: vec![f64::INFINITY; outputs],
            max: vec![f64::NEG_INFINITY; outputs],
        }
    }
}

impl RowSink for Summary {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        self.t = row[0];
        let n = self.state.len();
        self.state.copy_from_slice(&row[1..1 + n]);
        let outputs = &row[row.len() - self.min.len()..];
        for ((lo, hi), v) in self.min.iter_mut().zip(self.max.iter_mut()).zip(outputs) {
            *lo = lo.min(*v);
            *hi = hi.max(*v);
        }
        Ok(())
    }
}
