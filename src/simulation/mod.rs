//! The engine under [`Model::simulate`](crate::Model::simulate) and `motus simulate`: a model
//! derived and compiled to a first-order system `[q1, q1', q2, q2', …]` (motus-compile), its
//! initial state found (and projected onto `[constraints]`), then solved (motus-ode) with the
//! reactions evaluated at every output row and the stop conditions as the solver's events.
//! Rows are handed to a [`RowSink`] as they are computed (the command line streams them to a
//! file; the library collects them into a [`Trajectory`](crate::Trajectory)).

pub(crate) mod mass_matrix;
pub(crate) mod projection;
pub(crate) mod record;
pub(crate) mod settings;
pub(crate) mod stop;
mod switching;

use anyhow::bail;
use mass_matrix::MassMatrixRun;
use motus_compile::FirstOrderSystem;
use motus_compile::SingularMassMatrix;
use motus_expr::Symbol;
use motus_model::{Initial, Model};
use motus_ode::{Num, Options, Output, SolveError, Stats, solve_into};
pub(crate) use settings::RunValues;
pub use settings::{Form, MAX_GRID_ROWS, NATIVE_BY_DEFAULT, RunSettings, Settings};
use std::ops::ControlFlow;
use std::sync::Arc;

/// Where the rows `t, y…, reactions…` of a run go, in increasing `t`.
pub trait RowSink {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()>;
}

/// The equations of a model in the form a run integrates: derive's [`Derived`] (one enum; the
/// command line's simulate and report still call it by this name).
use crate::derivation::Derived;

impl Derived {
    /// `model` derived in `form` (`Auto`: as `motus derive --form auto` chooses).
    pub(crate) fn of(model: &Model, form: Form) -> Result<Derived, motus_model::ModelError> {
        Ok(match form {
            Form::Explicit => Derived::Explicit(motus_model::derive_model(model)?),
            Form::MassMatrix => Derived::MassMatrix(motus_model::derive_model_mass_matrix(model)?),
            // [constraints] are projected on the explicit system only
            Form::Auto if !model.problem.constraints.is_empty() => {
                Derived::Explicit(motus_model::derive_model(model)?)
            }
            Form::Auto => match crate::derivation::derive_auto(model)? {
                // the mass-matrix runs do not restart at switches (mass_matrix::first_switch)
                Derived::MassMatrix(form)
                    if mass_matrix::first_switch(&form, &model.parameters).is_some() =>
                {
                    Derived::Explicit(motus_model::derive_model(model)?)
                }
                derived => derived,
            },
        })
    }
}

/// A compiled system: the explicit first-order system, or the mass-matrix form.
pub(crate) enum System {
    Explicit(FirstOrderSystem),
    MassMatrix(MassMatrixRun),
}

impl System {
    /// The number of states (`q, q'` per free coordinate; 0 for a prescribed motion).
    pub(crate) fn dimension(&self) -> usize {
        match self {
            System::Explicit(s) => s.dimension(),
            System::MassMatrix(m) => m.system.dimension(),
        }
    }

    /// The states `q1, q1', q2, q2', …`.
    pub(crate) fn states(&self) -> &[Symbol] {
        match self {
            System::Explicit(s) => s.states(),
            System::MassMatrix(m) => m.states(),
        }
    }

    pub(crate) fn state_names(&self) -> Vec<String> {
        self.states().iter().map(Symbol::to_string).collect()
    }

    pub(crate) fn reaction_names(&self) -> Vec<String> {
        let symbols = match self {
            System::Explicit(s) => s.reaction_symbols(),
            System::MassMatrix(m) => m.system.reaction_symbols(),
        };
        symbols.iter().map(Symbol::to_string).collect()
    }

    fn reactions(&self, t: f64, y: &[f64], out: &mut [f64]) -> Result<(), SingularMassMatrix> {
        match self {
            System::Explicit(s) => {
                s.reactions(t, y, out);
                Ok(())
            }
            System::MassMatrix(m) => m.system.reactions(t, y, out),
        }
    }

    /// The stop conditions' values at `(t, y)`, all at once; `extra_tape`: the explicit
    /// system's extras' tape, shared (not copied per run).
    fn condition_values(&self, extra_tape: &Option<Arc<motus_compile::Tape>>) -> stop::ConditionValues {
        match self {
            System::Explicit(s) => {
                let params = s.parameter_values().to_vec();
                let tape = extra_tape.clone().unwrap_or_else(|| Arc::new(s.extra_tape().clone()));
                Arc::new(move |t: f64, y: &[f64], out: &mut [f64]| tape.eval(t, y, &params, out))
            }
            System::MassMatrix(m) => m.condition_values(),
        }
    }
}

/// A model derived and compiled, ready to run.
pub struct Prepared {
    pub(crate) system: System,
    /// The initial state, in the order of `system.states()`.
    pub(crate) y0: Vec<f64>,
    /// `t`, the states, the reactions, the `[outputs]`.
    pub columns: Vec<String>,
    file: String,
    /// `[outputs]` compiled over `(t, y, p)`, when the model has them.
    pub(crate) outputs: Option<OutputTape>,
    /// With `[constraints]`: the projection onto them (projection.rs), and how far it moved
    /// the initial state.
    pub(crate) projection: Option<projection::Projection>,
    pub(crate) initial_move: f64,
    /// Whether it was prepared for native code (`RunSettings::jit`).
    jit: bool,
    /// The stop conditions compiled with the system (as written), to tell whether it can be
    /// reused for another run.
    stop_texts: Vec<String>,
    /// The explicit system's tape of the stop conditions, shared by its runs' events.
    extra_tape: Option<Arc<motus_compile::Tape>>,
    /// The explicit right-hand side as native code, compiled by the first run that needs it
    /// and rebound to new parameter values by [`Prepared::rebind`] (the error as text).
    #[cfg(feature = "jit")]
    native: std::cell::OnceCell<Result<motus_compile::JitCompiled, String>>,
    /// With switches: the runs' copy of the held system and its native code (switching.rs),
    /// made by the first run, kept across rebinds.
    held_run: std::cell::RefCell<Option<switching::HeldRun>>,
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

    /// Ready this compiled system for another run of the same derivation, with other
    /// parameter values and initial state (`values`, of `model`; `Settings::values`), and
    /// `settings` resolved. The tapes (and the native code) are kept; the parameters are inputs
    /// of every tape (the prelude of each runs again), so a run gives the bits a freshly
    /// prepared system gives; with `[constraints]` the initial state is projected again.
    /// `Ok(false)` when it cannot be reused (another engine or other stop conditions): prepare
    /// a new one then.
    pub(crate) fn rebind(
        &mut self,
        model: &Model,
        values: &RunValues,
        settings: &RunSettings,
    ) -> anyhow::Result<bool> {
        let watched = || values.stop_when(model).iter().chain(values.record_when(model));
        let same_stops = watched().count() == self.stop_texts.len()
            && watched().zip(&self.stop_texts).all(|(c, t)| c.text == *t);
        // (a held system too: its runs' copy takes the parameters from it, switching.rs)
        if self.jit != settings.jit || !same_stops {
            return Ok(false);
        }
        let file = &self.file;
        let current = match &self.system {
            System::Explicit(s) => s.parameter_values(),
            System::MassMatrix(m) => m.parameter_values(),
        };
        let changed = current.len() != values.parameters.len()
            || current.iter().zip(&values.parameters).any(|(c, p)| c.to_bits() != p.value.to_bits());
        if changed {
            let numbers: Vec<f64> = values.parameters.iter().map(|p| p.value).collect();
            match &mut self.system {
                System::Explicit(system) => {
                    for (i, p) in values.parameters.iter().enumerate() {
                        if system.parameter_values().get(i).map(|c| c.to_bits()) != Some(p.value.to_bits()) {
                            system
                                .set_parameter(p.symbol, p.value)
                                .map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
                        }
                    }
                    #[cfg(feature = "jit")]
                    if let Some(Ok(native)) = self.native.get_mut() {
                        native.set_parameters(&numbers).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
                    }
                }
                System::MassMatrix(m) => {
                    m.set_parameters(&numbers).map_err(|e| anyhow::anyhow!("{file}: {e}"))?
                }
            }
            if let Some(outputs) = &mut self.outputs {
                outputs.parameters.clone_from(&numbers);
            }
            if let Some(projection) = &mut self.projection {
                projection.set_parameters(&numbers);
            }
        }
        self.y0 = initial_state(file, &values.initial, self.system.states())?;
        self.initial_move = 0.0;
        if let Some(p) = &self.projection {
            self.initial_move = project_initial(p, settings.t0, &mut self.y0);
        }
        Ok(true)
    }
}

/// Project the initial state `y0` onto the constraints at `t0`: how far it moved.
fn project_initial(p: &projection::Projection, t0: f64, y0: &mut [f64]) -> f64 {
    let before = y0.to_vec();
    p.project(t0, y0);
    before.iter().zip(y0.iter()).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
}

/// Derive and compile `model`, and find its initial state: every error here comes before any
/// output is written.
pub fn prepare(model: &Model, settings: &RunSettings) -> anyhow::Result<Prepared> {
    prepare_form(model, Form::Explicit, settings)
}

/// [`prepare`] on the equations in `form`.
pub fn prepare_form(model: &Model, form: Form, settings: &RunSettings) -> anyhow::Result<Prepared> {
    let derived = Derived::of(model, form).map_err(|e| anyhow::anyhow!("{}", e.report()))?;
    prepare_derived(model, &derived, settings)
}

/// [`prepare`] with the equations already derived (they do not depend on the values of the
/// parameters or the initial state).
pub(crate) fn prepare_derived(
    model: &Model,
    derived: &Derived,
    settings: &RunSettings,
) -> anyhow::Result<Prepared> {
    let file = model.file.name().to_owned();
    let eom = match derived {
        Derived::Explicit(eom) => eom,
        Derived::MassMatrix(form) => {
            let run = MassMatrixRun::new(model, form, settings.jit && cfg!(feature = "jit"))?;
            let y0 = initial_state(&file, &model.initial, run.states())?;
            let system = System::MassMatrix(run);
            let outputs = OutputTape::new(model, system.states())?;
            let mut columns = vec!["t".to_owned()];
            columns.extend(system.state_names());
            columns.extend(system.reaction_names());
            columns.extend(outputs.iter().flat_map(|o| o.names.iter().cloned()));
            if settings.jit && !cfg!(feature = "jit") {
                bail!(
                    "--jit: this motus was built without native code (`--no-default-features`); build it \
                     with the default features (`cargo build --release`, or `--features jit`), or leave out --jit"
                );
            }
            return Ok(Prepared {
                system,
                y0,
                columns,
                file,
                outputs,
                projection: None,
                initial_move: 0.0,
                jit: settings.jit,
                stop_texts: record::watched(model).map(|c| c.text.clone()).collect(),
                extra_tape: None,
                #[cfg(feature = "jit")]
                native: Default::default(),
                held_run: Default::default(),
            });
        }
    };
    let time = model.problem.time;
    let extras: Vec<(String, motus_expr::Expr)> =
        record::watched(model).map(|c| (c.text.clone(), c.value.clone())).collect();
    // switches held (a restart at each, switching.rs; with [constraints] projected too)
    let parameters = model.parameter_values();
    let system = FirstOrderSystem::from_equations_held(eom, time, &parameters, &extras)
        .map_err(|e| anyhow::anyhow!("{file}: cannot compile the equations: {e}"))?;
    let y0 = initial_state(&file, &model.initial, system.states())?;
    if settings.jit && !cfg!(feature = "jit") && system.dimension() > 0 {
        bail!(
            "--jit: this motus was built without native code (`--no-default-features`); build it \
             with the default features (`cargo build --release`, or `--features jit`), or leave out --jit"
        );
    }
    let outputs = OutputTape::new(model, system.states())?;
    let mut columns = vec!["t".to_owned()];
    columns.extend(system.state_names());
    columns.extend(system.reaction_names());
    columns.extend(outputs.iter().flat_map(|o| o.names.iter().cloned()));
    // implicit constraints: the initial state projected onto them too
    let projection =
        projection::Projection::new(model, &system).map_err(|e| anyhow::anyhow!("{file}: {e:#}"))?;
    let (mut y0, mut initial_move) = (y0, 0.0);
    if let Some(p) = &projection {
        initial_move = project_initial(p, settings.t0, &mut y0);
    }
    let extra_tape = Some(Arc::new(system.extra_tape().clone()));
    Ok(Prepared {
        system: System::Explicit(system),
        y0,
        columns,
        file,
        outputs,
        projection,
        initial_move,
        jit: settings.jit,
        stop_texts: record::watched(model).map(|c| c.text.clone()).collect(),
        extra_tape,
        #[cfg(feature = "jit")]
        native: Default::default(),
        held_run: Default::default(),
    })
}

/// `[outputs]` compiled: each a function of `t`, the states and the parameters.
pub(crate) struct OutputTape {
    tape: motus_compile::Tape,
    parameters: Vec<f64>,
    names: Vec<String>,
}

impl OutputTape {
    /// `model`'s outputs over `states` at its parameter values; `None` without `[outputs]`.
    fn new(model: &Model, states: &[Symbol]) -> anyhow::Result<Option<OutputTape>> {
        if model.outputs.is_empty() {
            return Ok(None);
        }
        let file = model.file.name();
        let compile =
            |e: motus_compile::CompileError| anyhow::anyhow!("{file}: cannot compile the outputs: {e}");
        let parameters: Vec<Symbol> = model.parameters.iter().map(|p| p.symbol).collect();
        let inputs = motus_compile::Inputs::new(model.problem.time, states.to_vec(), parameters);
        let mut b = motus_compile::TapeBuilder::new(inputs).map_err(compile)?;
        let values = model
            .outputs
            .iter()
            .map(|o| b.expr(&o.expr, o.symbol.name()))
            .collect::<Result<Vec<_>, _>>()
            .map_err(compile)?;
        Ok(Some(OutputTape {
            tape: b.tape(&values).map_err(compile)?,
            parameters: model.parameters.iter().map(|p| p.value).collect(),
            names: model.outputs.iter().map(|o| o.symbol.to_string()).collect(),
        }))
    }
}

/// The initial state of `states` from the `[initial]` values `initial` (of `file`), every
/// value named.
fn initial_state(file: &str, initial: &[Initial], states: &[Symbol]) -> anyhow::Result<Vec<f64>> {
    let mut missing = Vec::new();
    let y0: Vec<f64> = states
        .iter()
        .map(|s| match motus_model::initial_value(initial, *s) {
            Some(v) => v,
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
    Ok(y0)
}

/// How a run ended; its rows went to the sink.
pub struct Ended {
    /// The condition that stopped the run (as written, its index, when).
    pub stop: Option<crate::Stop>,
    /// The crossings of the recorded conditions, in time order (up to the stop or failure).
    pub crossings: Vec<crate::Crossing>,
    pub stats: Stats,
    /// Why the run failed, if it did: the sink has the rows computed before.
    pub failure: Option<anyhow::Error>,
    /// Whether the failure is the sink's own (a write error): then its output is incomplete.
    pub sink_failed: bool,
}

/// Feeds the rows of the solver, completed with the reactions, to a [`RowSink`].
struct WithReactions<'a> {
    file: &'a str,
    system: &'a System,
    names: Vec<String>,
    reactions: Vec<f64>,
    outputs: Option<(&'a OutputTape, Vec<f64>)>,
    row: Vec<f64>,
    sink: &'a mut dyn RowSink,
    /// The recorded crossings so far, the number of stop conditions (the first events), the
    /// recorded conditions as written.
    crossings: Vec<crate::Crossing>,
    stops: usize,
    record_texts: Vec<String>,
    /// The error that stopped the solve: a reaction that is not finite, or the sink's.
    error: Option<(anyhow::Error, bool)>,
}

impl<'a> WithReactions<'a> {
    fn new(
        file: &'a str,
        system: &'a System,
        outputs: Option<&'a OutputTape>,
        sink: &'a mut dyn RowSink,
    ) -> Self {
        let names = system.reaction_names();
        let reactions = vec![0.0; names.len()];
        let outputs = outputs.map(|o| (o, vec![0.0; o.names.len()]));
        let extra = outputs.as_ref().map_or(0, |(_, v)| v.len());
        let row = Vec::with_capacity(1 + system.dimension() + names.len() + extra);
        let (crossings, stops, record_texts) = (Vec::new(), 0, Vec::new());
        Self {
            file,
            system,
            names,
            reactions,
            outputs,
            row,
            sink,
            error: None,
            crossings,
            stops,
            record_texts,
        }
    }

    /// The row at `(t, y)` to the sink.
    fn push(&mut self, t: f64, y: &[f64]) -> Result<(), (anyhow::Error, bool)> {
        self.fill(t, y)?;
        self.sink.row(&self.row).map_err(|e| (e, true))
    }

    /// The row at `(t, y)` into `self.row`; a reaction that is not finite is an error naming it
    /// (a silent `inf` column would be a wrong answer).
    fn fill(&mut self, t: f64, y: &[f64]) -> Result<(), (anyhow::Error, bool)> {
        if let Err(singular) = self.system.reactions(t, y, &mut self.reactions) {
            return Err((anyhow::anyhow!("{}: {singular}", self.file), false));
        }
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
        if let Some((tape, values)) = &mut self.outputs {
            tape.tape.eval(t, y, &tape.parameters, values);
            // an output without a value is an error naming it, as a reaction's is
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                let e = anyhow::anyhow!(
                    "{}: the output `{}` is not finite at t = {} ({}); check its expression",
                    self.file,
                    tape.names[i],
                    Num(t),
                    values[i]
                );
                return Err((e, false));
            }
            self.row.extend_from_slice(values);
        }
        Ok(())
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

    /// A recorded crossing: its row computed as an output row is, kept.
    fn crossing(&mut self, event: usize, t: f64, y: &[f64]) -> ControlFlow<()> {
        if let Err(e) = self.fill(t, y) {
            self.error = Some(e);
            return ControlFlow::Break(());
        }
        let index = event - self.stops;
        self.crossings.push(crate::Crossing {
            condition: self.record_texts[index].clone(),
            index,
            t,
            values: self.row.clone(),
        });
        ControlFlow::Continue(())
    }
}

/// Solve a prepared model, every row to `sink` as it is computed.
pub fn run_into(model: &Model, settings: &RunSettings, prepared: &Prepared, sink: &mut dyn RowSink) -> Ended {
    run_stopping_at(&model.stop_when, &model.record_when, settings, prepared, sink)
}

/// [`run_into`] with the stop conditions `stop_when` (those `prepared` was compiled with).
pub(crate) fn run_stopping_at(
    stop_when: &[motus_model::StopCondition],
    record_when: &[motus_model::StopCondition],
    settings: &RunSettings,
    prepared: &Prepared,
    sink: &mut dyn RowSink,
) -> Ended {
    let Prepared { system, y0, file, .. } = prepared;
    if let Some(p) = &prepared.projection {
        p.reset();
    }
    let mut options = Options::new(settings.t0, settings.t_end);
    options.method = settings.method;
    options.rtol = settings.rtol;
    options.atol = settings.atol;
    options.max_steps = settings.max_steps;
    options.max_step = settings.max_step;
    options.output = match settings.dt {
        Some(dt) => Output::Grid(dt),
        // a prescribed motion has no steps: its reactions on the default grid
        None if system.dimension() == 0 => Output::Grid((settings.t_end - settings.t0) / 200.0),
        None => Output::Steps,
    };
    if let System::Explicit(held) = system
        && held.switch_count() > 0
    {
        return switching::run(stop_when, record_when, prepared, held, &options, settings.jit, sink);
    }
    let mut rows = WithReactions::new(file, system, prepared.outputs.as_ref(), sink);
    rows.stops = stop_when.len();
    rows.record_texts = record_when.iter().map(|c| c.text.clone()).collect();
    let events = stop::events(stop_when, record_when, system.condition_values(&prepared.extra_tape));
    // native code computes the interpreter's bits (motus-compile's tests): only the speed differs
    // (the mass-matrix form was made native when compiled)
    // compiled once per prepared system, rebound to new parameters by `Prepared::rebind`
    #[cfg(feature = "jit")]
    let explicit_native = match system {
        System::Explicit(s) if settings.jit && s.dimension() > 0 => {
            prepared.native.get_or_init(|| s.jit_rhs().map_err(|e| e.to_string())).as_ref().map(Some)
        }
        _ => Ok(None),
    };
    #[cfg(feature = "jit")]
    let native = match explicit_native {
        Ok(native) => native,
        Err(e) => {
            let failure =
                anyhow::anyhow!("{file}: cannot compile to native code: {e} (--interpreter runs without it)");
            let stats = Stats::default();
            return Ended {
                stop: None,
                crossings: Vec::new(),
                stats,
                failure: Some(failure),
                sink_failed: false,
            };
        }
    };
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        #[cfg(feature = "jit")]
        if let Some(native) = &native {
            return native.call(t, y, dy);
        }
        match system {
            System::Explicit(s) => s.rhs(t, y, dy),
            System::MassMatrix(m) => m.system.rhs(t, y, dy),
        }
    };
    // implicit constraints: projected after each accepted step, the drift measured at the rows
    let projection = prepared.projection.as_ref();
    let ode = projection::Projected { dim: system.dimension(), rhs, projection };
    let mut watched = projection::Watched { inner: &mut rows, projection };
    match solve_into(&ode, y0, &options, &events, &mut watched) {
        Ok(done) => Ended {
            // the stop conditions are the first events: the event's index is the condition's
            stop: done.stop.map(|s| crate::Stop { condition: s.name, index: s.event, t: s.t }),
            crossings: std::mem::take(&mut rows.crossings),
            stats: done.stats,
            failure: None,
            sink_failed: false,
        },
        Err(f) => {
            let (failure, sink_failed) = match (f.error, rows.error.take()) {
                (SolveError::Halted { .. }, Some((e, sink))) => (e, sink),
                (error, _) => (solve_error(file, system, error), false),
            };
            let crossings = std::mem::take(&mut rows.crossings);
            Ended { stop: None, crossings, stats: f.stats, failure: Some(failure), sink_failed }
        }
    }
}

/// A failure of the solver, with the equation or state it concerns named.
fn solve_error(file: &str, system: &System, error: SolveError) -> anyhow::Error {
    // the mass-matrix form's NaN derivative: `M` was singular there
    if let System::MassMatrix(m) = system
        && let Some(singular) = m.system.take_singular()
    {
        return anyhow::anyhow!("{file}: {singular}; the model may be at a singular configuration");
    }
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

/// Keeps the rows in memory.
#[derive(Default)]
pub(crate) struct Collect {
    pub(crate) rows: Vec<Vec<f64>>,
}

impl RowSink for Collect {
    fn row(&mut self, row: &[f64]) -> anyhow::Result<()> {
        self.rows.push(row.to_vec());
        Ok(())
    }
}
