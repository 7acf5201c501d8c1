//! `motus simulate MODEL [--set k=v]… [--t0 T] [--t-end T] [--dt D] [--method M] [--rtol R]
//! [--atol A] [--max-steps N] [--stop-when C]… [--out FILE.csv|FILE.json] [--plot FILE.svg
//! [--plot-vars A,B… | --path X,Y | --phase] [--wrap-angles]]`
//!
//! The model is derived, its equations compiled to a first-order system
//! `[q1, q1', q2, q2', …]` (motus-compile) and solved (motus-ode), with the reactions evaluated
//! at every output time and the `[simulate] stop_when` conditions located exactly.
//!
//! Output guarantees (see docs/model-format.md): every path is checked before the run (the
//! extension, not the model, not the other output); the rows are streamed to a temporary file
//! beside the target, renamed over it when complete (`cli::atomic`), so memory stays bounded
//! and an interrupted run never destroys the previous file; a run that fails writes the rows it
//! computed, marked partial, and exits non-zero; the grid is capped at [`MAX_GRID_ROWS`].

mod output;
mod plot;
mod plot_svg;
mod plotting;
mod projection;
mod stop_flag;

pub use output::{RowSink, csv, json};

use crate::cli::atomic::{AtomicFile, check_outputs};
use anyhow::{Context, bail};
use clap::Args;
use motus_compile::FirstOrderSystem;
use motus_expr::Symbol;
use motus_model::{Model, StopCondition, derive_model};
use motus_ode::{Direction, Event, Method, Num, Options, Output, Solution, SolveError, Stats, solve_into};
use output::{CsvWriter, Ending, JsonHeader, JsonWriter, Target, Writer, out_format};
use plotting::Plot;
use std::io::{Read, Seek, Write};
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

/// The most output intervals a grid may have: 10^8 rows are gigabytes of CSV already; a finer
/// `dt` is refused before the run.
pub const MAX_GRID_ROWS: f64 = 1e8;

/// Standard output is spooled (in memory up to this size, then in a temporary file) and copied
/// out only when the run succeeds, so that a failed run prints nothing there.
const STDOUT_SPOOL: usize = 8 << 20;

/// A number as the command line reads it: surrounding spaces allowed (` -5` is how a negative
/// value reaches clap, see `cli::protect_negative_expressions`).
fn number_arg(s: &str) -> Result<f64, String> {
    s.trim().parse::<f64>().map_err(|_| format!("`{}` is not a number", s.trim()))
}

/// A count of steps: a positive integer.
fn steps_arg(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!("`{}` is not a positive integer (a number of steps, e.g. 5000000)", s.trim())),
    }
}

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The model file (TOML, see docs/model-format.md).
    #[arg(value_name = "MODEL")]
    model: PathBuf,
    /// Override a parameter or an initial value (`--set g=9.8 --set "phi'=0.1"`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Start time (default: `[simulate] t0`, else 0).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    t0: Option<f64>,
    /// End time (default: `[simulate] t_end`, else 10).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Output interval (default: `[simulate] dt`, else (t_end - t0)/200); 0 for the solver's steps.
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Method: dop853 (default), dopri5, radau5 or bdf.
    #[arg(long)]
    method: Option<String>,
    /// Relative tolerance (default 1e-10).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    rtol: Option<f64>,
    /// Absolute tolerance (default 1e-12).
    #[arg(long, value_parser = number_arg, allow_negative_numbers = true)]
    atol: Option<f64>,
    /// The solver gives up after so many steps (default: `[simulate] max_steps`, else 1000000).
    #[arg(long, value_parser = steps_arg)]
    max_steps: Option<usize>,
    /// A condition that ends the run, as in `[simulate] stop_when` (`--stop-when "y < 0"`);
    /// repeated for several; replaces the model's.
    #[arg(long, value_name = "CONDITION")]
    stop_when: Vec<String>,
    /// Write the trajectory to FILE.csv or FILE.json (default: CSV on standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Plot to FILE.svg (the only format): the coordinates against time, one panel each (a
    /// prescribed motion: its reactions), drawn from the solver's dense output at the plot's
    /// own resolution, whatever --dt.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// With --plot, the quantities to draw against time, one panel each: coordinates, rates,
    /// reactions, as in the CSV header (`--plot-vars "x,y'"`).
    #[arg(long, value_name = "A,B,…", requires = "plot", conflicts_with_all = ["path", "phase"])]
    plot_vars: Option<String>,
    /// With --plot, the trajectory in a plane: Y against X (`--path x,y`).
    #[arg(long, value_name = "X,Y", requires = "plot", conflicts_with = "phase")]
    path: Option<String>,
    /// With --plot, draw the phase plane (q', q) of a one-coordinate model instead.
    #[arg(long, requires = "plot")]
    phase: bool,
    /// With --plot, angles wrapped to (-pi, pi] (by default as computed, unwinding).
    #[arg(long, requires = "plot")]
    wrap_angles: bool,
    /// Native code (Cranelift) for the right-hand side: the default where this motus has it
    /// (feature `jit`, on by default; x86-64 and aarch64 hosts), so the flag only insists on it
    /// (an error in a build without it). Kept for scripts written when it was opt-in.
    #[arg(long, conflicts_with = "interpreter")]
    jit: bool,
    /// Interpret the right-hand side instead of compiling it to native code (the same output
    /// bytes, slower on long solves; for hosts or builds without the JIT, and for comparison).
    #[arg(long)]
    interpreter: bool,
}

/// Native code is the default where this build has the JIT and Cranelift supports the host.
pub const NATIVE_BY_DEFAULT: bool =
    cfg!(all(feature = "jit", any(target_arch = "x86_64", target_arch = "aarch64")));

/// The settings of one run: `[simulate]`, then the command line.
#[derive(Clone, Debug)]
pub struct Settings {
    pub t0: f64,
    pub t_end: f64,
    /// `None`: the solver's steps.
    pub dt: Option<f64>,
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    pub max_step: Option<f64>,
    /// The right-hand side as native code (the `jit` feature) rather than interpreted: the
    /// default where the build and the host have it, `false` with `--interpreter`.
    pub jit: bool,
}

/// A trajectory: the columns `t, q, q', …, reactions…` and one row per output time.
#[derive(Clone, Debug)]
pub struct Trajectory {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
    pub solution: Solution,
    pub settings: Settings,
    /// The condition that stopped the run, as written, and when.
    pub stop: Option<(f64, String)>,
    /// With `[constraints]`: the largest `|phi|` at the rows (projection.rs).
    pub drift: Option<f64>,
}

fn number(table: &toml::Table, key: &str) -> Option<f64> {
    match table.get(key)? {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// The settings of `model`'s `[simulate]` with the command line's overrides.
fn settings(model: &Model, args: &SimulateArgs) -> anyhow::Result<Settings> {
    let table = &model.simulate;
    let t0 = args.t0.or_else(|| number(table, "t0")).unwrap_or(0.0);
    if !t0.is_finite() {
        bail!("the start time t0 = {} must be finite", Num(t0));
    }
    let t_end = args.t_end.or_else(|| number(table, "t_end")).unwrap_or(10.0);
    if t_end.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) || !t_end.is_finite() {
        bail!(
            "the end time t_end = {} must be finite and after the start time t0 = {} (the simulation runs forward in time)",
            Num(t_end),
            Num(t0)
        );
    }
    let dt = match args.dt.or_else(|| number(table, "dt")) {
        Some(0.0) => None,
        Some(dt) if dt > 0.0 && dt.is_finite() => Some(dt),
        Some(dt) => {
            bail!("the output interval dt = {} must be positive (or 0 for the solver's steps)", Num(dt))
        }
        None => Some((t_end - t0) / 200.0),
    };
    if let Some(dt) = dt
        && (t_end - t0) / dt > MAX_GRID_ROWS
    {
        bail!(
            "the output interval dt = {} gives {} rows over [{}, {}], more than the limit of 10^8 \
             (gigabytes of output); use a larger dt, or dt = 0 for the solver's own steps",
            Num(dt),
            Num(((t_end - t0) / dt).floor()),
            Num(t0),
            Num(t_end)
        );
    }
    let method = match args.method.as_deref().or_else(|| table.get("method").and_then(|v| v.as_str())) {
        Some(name) => name.parse::<Method>().map_err(|e| anyhow::anyhow!("{e}"))?,
        None => Method::default(),
    };
    let max_steps = match (args.max_steps, table.get("max_steps")) {
        (Some(n), _) => n,
        (None, Some(toml::Value::Integer(n))) if *n > 0 => *n as usize,
        (None, Some(_)) => bail!("[simulate] max_steps must be a positive integer"),
        (None, None) => 1_000_000,
    };
    // the solver's own bounds, checked here so that the message names where the value came from
    let where_from = |flag: Option<f64>, key: &str| match flag {
        Some(_) => format!("--{key}"),
        None => format!("[simulate] {key}"),
    };
    let rtol = args.rtol.or_else(|| number(table, "rtol")).unwrap_or(1e-10);
    if !(rtol > 10.0 * f64::EPSILON && rtol < 1.0) {
        bail!(
            "{} = {}: a relative tolerance must be between 2.2e-15 (10 machine epsilons) and 1, e.g. 1e-8",
            where_from(args.rtol, "rtol"),
            Num(rtol)
        );
    }
    let atol = args.atol.or_else(|| number(table, "atol")).unwrap_or(1e-12);
    if !(atol > 0.0 && atol.is_finite()) {
        bail!(
            "{} = {}: an absolute tolerance must be positive and finite, e.g. 1e-10",
            where_from(args.atol, "atol"),
            Num(atol)
        );
    }
    Ok(Settings {
        t0,
        t_end,
        dt,
        method,
        rtol,
        atol,
        max_steps,
        max_step: number(table, "max_step"),
        jit: !args.interpreter && (args.jit || NATIVE_BY_DEFAULT),
    })
}

/// Apply `--set name=value` to the parameters and initial values.
fn apply_sets(model: &mut Model, sets: &[String]) -> anyhow::Result<()> {
    for s in sets {
        let Some((name, value)) = s.split_once('=') else {
            bail!("--set {s}: expected NAME=VALUE, e.g. --set g=9.81");
        };
        let (name, value) = (name.trim(), value.trim());
        let v: f64 = value
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .with_context(|| format!("--set {s}: `{value}` is not a finite number"))?;
        let symbol = motus_expr::parse(name).ok().and_then(|e| e.as_sym());
        let Some(symbol) = symbol else { bail!("--set {s}: `{name}` is not a name") };
        if let Some(p) = model.parameters.iter_mut().find(|(p, _)| *p == symbol) {
            p.1 = v;
            // `[initial]` values written as expressions of the parameters follow them
            if let Err(q) = model.evaluate_initial() {
                bail!("--set {s}: the initial value of `{q}` has no finite value with {name} = {value}");
            }
            continue;
        }
        let free: Vec<Symbol> =
            model.problem.particles.iter().flat_map(|p| p.placement.free_coordinates()).collect();
        if symbol.order() <= 1 && free.contains(&symbol.base()) {
            match model.initial.iter_mut().find(|(q, _)| *q == symbol) {
                Some(q) => q.1 = v,
                None => model.initial.push((symbol, v)),
            }
            // a value set here replaces the file's expression, also when parameters change later
            model.initial_expressions.retain(|(q, _)| *q != symbol);
            continue;
        }
        let mut names: Vec<String> = model.parameters.iter().map(|(p, _)| p.to_string()).collect();
        for q in &free {
            names.push(q.to_string());
            names.push(q.derivative().to_string());
        }
        let hint = motus_expr::suggest::nearest(name, names.clone())
            .map(|n| format!("did you mean `{n}`?"))
            .unwrap_or_else(|| format!("the names are {}", names.join(", ")));
        bail!("--set {s}: `{name}` is neither a parameter nor a free coordinate or its rate; {hint}");
    }
    Ok(())
}

/// A model derived and compiled, ready to run.
pub struct Prepared {
    system: FirstOrderSystem,
    /// The initial state, in the order of `system.states()`.
    y0: Vec<f64>,
    /// `t`, the states, the reactions.
    pub columns: Vec<String>,
    file: String,
    /// With `[constraints]`: the projection onto them (projection.rs), and how far it moved
    /// the initial state.
    projection: Option<projection::Projection>,
    initial_move: f64,
}

impl Prepared {
    /// The number of states (`q, q'` per free coordinate; 0 for a prescribed motion).
    pub fn dimension(&self) -> usize {
        self.system.dimension()
    }

    /// With `[constraints]`: the largest `|phi|` at the rows of the last run.
    pub fn drift(&self) -> Option<f64> {
        self.projection.as_ref().map(|p| p.drift())
    }
}

/// Derive and compile `model`, and find its initial state: every error here comes before any
/// output is written.
pub fn prepare(model: &Model, settings: &Settings) -> anyhow::Result<Prepared> {
    let file = model.file.name().to_owned();
    let eom = derive_model(model).map_err(|e| anyhow::anyhow!("{}", e.report()))?;
    let time = model.problem.time;
    let extras: Vec<(String, motus_expr::Expr)> =
        model.stop_when.iter().map(|c| (c.text.clone(), c.value.clone())).collect();
    let system = FirstOrderSystem::from_equations_with(&eom, time, &model.parameters, &extras)
        .map_err(|e| anyhow::anyhow!("{file}: cannot compile the equations: {e}"))?;
    // the initial state, every value named
    let mut missing = Vec::new();
    let y0: Vec<f64> = system
        .states()
        .iter()
        .map(|s| match model.initial.iter().find(|(q, _)| q == s) {
            Some((_, v)) => *v,
            None => {
                missing.push(format!("\"{s}\" = 0.0"));
                f64::NAN
            }
        })
        .collect();
    if !missing.is_empty() {
        bail!(
            "{file}: no initial value for {}; add to [initial]: {} (or --set)",
            missing
                .iter()
                .map(|m| m.split(" = ").next().unwrap_or("").trim_matches('"'))
                .collect::<Vec<_>>()
                .join(", "),
            missing.join(", ")
        );
    }
    if settings.jit && !cfg!(feature = "jit") && system.dimension() > 0 {
        bail!(
            "--jit: this motus was built without native code (`--no-default-features`); build it \
             with the default features (`cargo build --release`, or `--features jit`), or leave out --jit"
        );
    }
    let mut columns = vec!["t".to_owned()];
    columns.extend(system.state_names());
    columns.extend(system.reaction_names());
    // implicit constraints: the initial state projected onto them too
    let projection =
        projection::Projection::new(model, &system).map_err(|e| anyhow::anyhow!("{file}: {e:#}"))?;
    let (mut y0, mut initial_move) = (y0, 0.0);
    if let Some(p) = &projection {
        let before = y0.clone();
        p.project(settings.t0, &mut y0);
        initial_move = before.iter().zip(&y0).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    }
    Ok(Prepared { system, y0, columns, file, projection, initial_move })
}

/// How a run ended; its rows went to the sink.
pub struct Ended {
    /// The condition that stopped the run, as written, and when.
    pub stop: Option<(f64, String)>,
    pub stats: Stats,
    /// Why the run failed, if it did: the sink has the rows computed before.
    pub failure: Option<anyhow::Error>,
    /// Whether the failure is the sink's own (a write error): then its output is incomplete.
    pub sink_failed: bool,
}

/// Whether a stop condition includes equality (`<=`, `>=`): the text holds one comparison,
/// and expressions have no other `<` or `>`.
fn inclusive(c: &StopCondition) -> bool {
    c.text.contains("<=") || c.text.contains(">=")
}

/// Whether the condition holds for `value = lhs - rhs`.
fn holds(c: &StopCondition, value: f64) -> bool {
    match (c.below, inclusive(c)) {
        (true, false) => value < 0.0,
        (true, true) => value <= 0.0,
        (false, false) => value > 0.0,
        (false, true) => value >= 0.0,
    }
}

/// Feeds the rows of the solver, completed with the reactions, to a [`RowSink`].
struct WithReactions<'a> {
    file: &'a str,
    system: &'a FirstOrderSystem,
    names: Vec<String>,
    reactions: Vec<f64>,
    row: Vec<f64>,
    sink: &'a mut dyn RowSink,
    /// The error that stopped the solve: a reaction that is not finite, or the sink's.
    error: Option<(anyhow::Error, bool)>,
}

impl<'a> WithReactions<'a> {
    fn new(file: &'a str, system: &'a FirstOrderSystem, sink: &'a mut dyn RowSink) -> Self {
        let names = system.reaction_names();
        let reactions = vec![0.0; names.len()];
        let row = Vec::with_capacity(1 + system.dimension() + names.len());
        Self { file, system, names, reactions, row, sink, error: None }
    }

    /// The row at `(t, y)`; a reaction that is not finite is an error naming it (a silent `inf`
    /// column would be a wrong answer).
    fn push(&mut self, t: f64, y: &[f64]) -> Result<(), (anyhow::Error, bool)> {
        self.system.reactions(t, y, &mut self.reactions);
        if let Some(i) = self.reactions.iter().position(|r| !r.is_finite()) {
            let e = anyhow::anyhow!(
                "{}: the reaction `{}` is not finite at t = {} ({}); check the parameters and initial values",
                self.file,
                self.names[i],
                Num(t),
                self.reactions[i]
            );
            return Err((e, false));
        }
        self.row.clear();
        self.row.push(t);
        self.row.extend_from_slice(y);
        self.row.extend_from_slice(&self.reactions);
        self.sink.row(&self.row).map_err(|e| (e, true))
    }
}

impl motus_ode::Sink for WithReactions<'_> {
    fn row(&mut self, t: f64, y: &[f64]) -> ControlFlow<()> {
        match self.push(t, y) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.error = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// Solve a prepared model, every row to `sink` as it is computed.
pub fn run_into(model: &Model, settings: &Settings, prepared: &Prepared, sink: &mut dyn RowSink) -> Ended {
    let Prepared { system, y0, file, .. } = prepared;
    if let Some(p) = &prepared.projection {
        p.reset();
    }
    let mut rows = WithReactions::new(file, system, sink);
    if system.dimension() == 0 {
        return prescribed(model, settings, &mut rows);
    }
    let mut options = Options::new(settings.t0, settings.t_end);
    options.method = settings.method;
    options.rtol = settings.rtol;
    options.atol = settings.atol;
    options.max_steps = settings.max_steps;
    options.max_step = settings.max_step;
    options.output = match settings.dt {
        Some(dt) => Output::Grid(dt),
        None => Output::Steps,
    };
    // the stop conditions: `value < 0` becomes true falling through zero
    let params: Vec<f64> = system.parameter_values().to_vec();
    let extra_tape = std::sync::Arc::new(system.extra_tape().clone());
    let n_extra = model.stop_when.len();
    let events: Vec<Event> = model
        .stop_when
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let (tape, p) = (extra_tape.clone(), params.clone());
            // Evaluated at 8 points of every step and in the root search: no allocation for
            // the usual handful of conditions.
            let g = move |t: f64, y: &[f64]| {
                let (mut small, mut large) = ([0.0; 8], Vec::new());
                let out = if n_extra <= small.len() {
                    &mut small[..n_extra]
                } else {
                    large.resize(n_extra, 0.0);
                    &mut large[..]
                };
                tape.eval(t, y, &p, out);
                out[i]
            };
            let direction = match (c.below, inclusive(c)) {
                (true, false) => Direction::Falling,
                (true, true) => Direction::FallingToZero,
                (false, false) => Direction::Rising,
                (false, true) => Direction::RisingToZero,
            };
            Event::new(c.text.clone(), direction, g)
        })
        .collect();
    // native code computes the interpreter's bits (motus-compile's tests): only the speed differs
    #[cfg(feature = "jit")]
    let native = match settings.jit.then(|| system.jit_rhs()).transpose() {
        Ok(native) => native,
        Err(e) => {
            let failure =
                anyhow::anyhow!("{file}: cannot compile to native code: {e} (--interpreter runs without it)");
            return Ended { stop: None, stats: Stats::default(), failure: Some(failure), sink_failed: false };
        }
    };
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        #[cfg(feature = "jit")]
        if let Some(native) = &native {
            return native.call(t, y, dy);
        }
        system.rhs(t, y, dy)
    };
    // implicit constraints: projected after each accepted step, the drift measured at the rows
    let projection = prepared.projection.as_ref();
    let ode = projection::Projected { dim: system.dimension(), rhs, projection };
    let mut watched = projection::Watched { inner: &mut rows, projection };
    match solve_into(&ode, y0, &options, &events, &mut watched) {
        Ok(done) => Ended {
            stop: done.stop.map(|s| (s.t, s.name)),
            stats: done.stats,
            failure: None,
            sink_failed: false,
        },
        Err(f) => {
            let (failure, sink_failed) = match (f.error, rows.error.take()) {
                (SolveError::Halted { .. }, Some((e, sink))) => (e, sink),
                (error, _) => (solve_error(file, system, error), false),
            };
            Ended { stop: None, stats: f.stats, failure: Some(failure), sink_failed }
        }
    }
}

/// A failure of the solver, with the equation or state it concerns named.
fn solve_error(file: &str, system: &FirstOrderSystem, error: SolveError) -> anyhow::Error {
    let state = |c: usize| system.states().get(c).map(|s| s.to_string()).unwrap_or_else(|| "?".into());
    let base = |c: usize| system.states().get(c).map(|s| s.base().to_string()).unwrap_or_default();
    match error {
        SolveError::NonFiniteRhs { t, component, value } => anyhow::anyhow!(
            "{file}: the right-hand side is not finite at t = {}: {} = {value} (the equation of `{}`); check the parameters and initial values",
            Num(t),
            system.states().get(component).map(|s| s.derivative().to_string()).unwrap_or_else(|| "?".into()),
            base(component),
        ),
        SolveError::NonFiniteState { t, component, value } => anyhow::anyhow!(
            "{file}: the state became non-finite at t = {}: {} = {value} (an overflow); check the parameters and initial values",
            Num(t),
            state(component),
        ),
        SolveError::Overflow { t, component, value } => anyhow::anyhow!(
            "{file}: the numbers overflow at t = {}: `{}` or its rate reaches {}, beyond what f64 and the error control can handle; check the parameters and initial values for huge values",
            Num(t),
            state(component),
            Num(value),
        ),
        SolveError::TooManySteps { .. } => {
            anyhow::anyhow!("{file}: {error}; raise --max-steps (or [simulate] max_steps), or loosen --rtol")
        }
        other => anyhow::anyhow!("{file}: {other}"),
    }
}

/// Passes the rows on and remembers the time of the last: the plot samples the span the run
/// covered (a stop at 1% of `t_end` gets all the plot's points, not 1% of them).
struct LastTime<'a> {
    inner: &'a mut dyn RowSink,
    t: f64,
}

impl RowSink for LastTime<'_> {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        self.t = row[0];
        self.inner.row(row)
    }
}

/// Keeps the rows in memory, for [`simulate`].
#[derive(Default)]
struct Collect {
    rows: Vec<Vec<f64>>,
}

impl RowSink for Collect {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        self.rows.push(row.to_vec());
        Ok(())
    }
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
        stop: ended.stop.as_ref().map(|(t, c)| motus_ode::StopInfo {
            t: *t,
            event: model.stop_when.iter().position(|s| s.text == *c).unwrap_or(0),
            name: c.clone(),
        }),
        stats: ended.stats,
    };
    let drift = prepared.drift();
    Ok(Trajectory {
        columns: prepared.columns,
        rows,
        solution,
        settings: settings.clone(),
        stop: ended.stop,
        drift,
    })
}

/// A prescribed motion (every coordinate fixed: Examples 6.1, 6.6): nothing to integrate, the
/// reactions are functions of `t` alone, tabulated on the grid; a stop condition becomes true
/// at a time located by bisection to adjacent floats.
fn prescribed(model: &Model, settings: &Settings, rows: &mut WithReactions) -> Ended {
    let (t0, t_end) = (settings.t0, settings.t_end);
    let dt = settings.dt.unwrap_or((t_end - t0) / 200.0);
    let n = ((t_end - t0) / dt).floor() as u64;
    // the grid t0 + k dt before t_end, then t_end
    let times = (0..=n).map(|k| t0 + k as f64 * dt).filter(|t| *t < t_end).chain([t_end]);
    let system = rows.system;
    let mut out = vec![0.0; system.extra_names().len()];
    let mut condition = |t: f64| -> Vec<bool> {
        system.extras(t, &[], &mut out);
        model.stop_when.iter().zip(&out).map(|(c, v)| holds(c, *v)).collect()
    };
    let mut stop = None;
    let mut before: Option<(f64, Vec<bool>)> = None;
    let mut result = Ok(());
    for t in times {
        let now = condition(t);
        let fired = before.as_ref().and_then(|(_, b)| (0..now.len()).find(|&i| now[i] && !b[i]));
        if let (Some(i), Some((t_before, _))) = (fired, &before) {
            // bisect on the transition of condition i: false at lo, true at hi
            let (mut lo, mut hi) = (*t_before, t);
            while hi - lo > f64::EPSILON * hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE) {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if condition(mid)[i] { hi = mid } else { lo = mid }
            }
            result = rows.push(hi, &[]);
            stop = Some((hi, model.stop_when[i].text.clone()));
            break;
        }
        result = rows.push(t, &[]);
        if result.is_err() {
            break;
        }
        before = Some((t, now));
    }
    let (failure, sink_failed) = match result {
        Ok(()) => (None, false),
        Err((e, sink)) => (Some(e), sink),
    };
    Ended { stop: if failure.is_none() { stop } else { None }, stats: Stats::default(), failure, sink_failed }
}

pub fn run(args: &SimulateArgs, out: &mut dyn Write, err: &mut dyn Write) -> anyhow::Result<u8> {
    // every path is checked before any work: a mistake found after an hour's run loses it
    let json_out = args.out.as_deref().map(out_format).transpose()?.unwrap_or(false);
    if let Some(path) = &args.plot
        && path.extension().and_then(|e| e.to_str()) != Some("svg")
    {
        // a usage error, as clap's are: no other format is written
        writeln!(
            err,
            "error: --plot {}: the file must end in .svg (SVG is the only plot format)",
            path.display()
        )?;
        return Ok(2);
    }
    let outputs: Vec<(&str, &Path)> = [("--out", args.out.as_deref()), ("--plot", args.plot.as_deref())]
        .into_iter()
        .filter_map(|(o, p)| Some((o, p?)))
        .collect();
    check_outputs(&outputs, &[("model", &args.model)])?;
    let mut model = match motus_model::load(&args.model) {
        Ok(m) => m,
        Err(e) => {
            write!(err, "{}", e.report())?;
            return Ok(1);
        }
    };
    apply_sets(&mut model, &args.set)?;
    if !args.stop_when.is_empty() {
        model.stop_when = args
            .stop_when
            .iter()
            .map(|c| stop_flag::stop_condition(&model, c))
            .collect::<anyhow::Result<_>>()?;
    }
    let settings = settings(&model, args)?;
    let prepared = prepare(&model, &settings)?;
    let request =
        plot::Request { vars: args.plot_vars.as_deref(), path: args.path.as_deref(), phase: args.phase };
    let plot = match &args.plot {
        Some(path) => Some(Plot::new(path, &request, args.wrap_angles, &model, &prepared)?),
        None => None,
    };
    let target = match &args.out {
        Some(path) => Target::File(AtomicFile::create(path)?),
        None => Target::Stdout(tempfile::spooled_tempfile(STDOUT_SPOOL)),
    };
    let columns = &prepared.columns;
    let mut writer = if json_out {
        let initial = prepared.system.state_names().into_iter().zip(prepared.y0.iter().copied()).collect();
        Writer::Json(JsonWriter::new(target, &JsonHeader::new(&model, &settings, initial, columns))?)
    } else {
        Writer::Csv(CsvWriter::new(target, columns)?)
    };
    let mut last = LastTime { inner: &mut writer, t: settings.t0 };
    let ended = run_into(&model, &settings, &prepared, &mut last);
    let t_last = last.t;
    if ended.sink_failed {
        // the output itself failed (a full disk): nothing is renamed into place
        return Err(ended.failure.unwrap_or_else(|| anyhow::anyhow!("cannot write the output")));
    }
    let reason = ended.failure.as_ref().map(|e| format!("{e:#}"));
    let ending = Ending {
        stop: ended.stop.as_ref().map(|(t, c)| (*t, c.as_str())),
        stats: &ended.stats,
        partial: reason.as_deref(),
        drift: prepared.drift(),
    };
    let written = writer.finish(&ending).context("cannot write the trajectory")?;
    match written {
        Target::File(file) => file.commit()?,
        Target::Stdout(mut spool) => {
            // a failed run prints nothing on standard output (use --out to keep its rows)
            if ended.failure.is_none() {
                spool.rewind()?;
                let mut spool = std::io::BufReader::new(spool);
                std::io::copy(&mut spool.by_ref(), out)?;
            }
        }
    }
    if let Some(plot) = &plot {
        let failed = ended.failure.is_some();
        if let Some(reason) =
            plot.write(&model, &settings, &prepared, (ended.stats.accepted, t_last), failed)?
        {
            writeln!(err, "note: the plot's finer grid stopped short, it is marked partial: {reason}")?;
        }
    }
    if let Some(failure) = &ended.failure {
        writeln!(err, "error: {failure:#}")?;
        let files: Vec<String> =
            [&args.out, &args.plot].into_iter().flatten().map(|p| p.display().to_string()).collect();
        if !files.is_empty() {
            writeln!(
                err,
                "note: what was computed before the failure is in {}, marked partial",
                files.join(" and ")
            )?;
        }
        return Ok(1);
    }
    // Radau5's interpolant is of order 3: between its steps (grid rows, stop times) the values
    // are far less accurate than a tight rtol promises (about 1e-6 at rtol = 1e-10 on the
    // projectile), and saying nothing would be a silently inaccurate answer
    if settings.method == Method::Radau5
        && (settings.dt.is_some() || !model.stop_when.is_empty())
        && settings.rtol < 1e-6
    {
        writeln!(
            err,
            "note: radau5 interpolates between its steps with order 3: grid rows and stop times are accurate to about 1e-6, not rtol = {:e}; use --dt 0 for the steps themselves, or bdf",
            settings.rtol
        )?;
    }
    projection::report(&prepared, &settings, err)?;
    // a stop condition that never fires is reported, not an error
    if !model.stop_when.is_empty() && ended.stop.is_none() {
        let conditions: Vec<&str> = model.stop_when.iter().map(|c| c.text.as_str()).collect();
        writeln!(
            err,
            "note: no stop condition fired before t = {} ({})",
            Num(settings.t_end),
            conditions.join(", ")
        )?;
    }
    Ok(0)
}
