//! The pipeline of one model: [`Model`] loaded, its [`Equations`] derived, [`Compiled`], and
//! simulated into a [`Trajectory`].

use crate::derivation::Derived;
use crate::error::Error;
use crate::simulation::{self, Collect, Form, RunValues, Settings};
use crate::trajectory::{Stop, Trajectory};
use motus_mechanics::EquationsOfMotion;

/// A model read from a file (see docs/model-format.md): the particles, forces, parameters,
/// initial state and `[simulate]` settings.
///
/// ```
/// // a projectile without drag, from y = 0 at 20 m/s upwards: it lands at 2*v0/g
/// let model = motus::Model::from_toml(r#"
///     name = "projectile"
///     [parameters]
///     m = 1.0
///     g = 9.81
///     [coordinates]
///     system = "cartesian"
///     fixed = { x = "0", z = "0" }
///     [forces]
///     weight = "-m*g*j"
///     [initial]
///     y = 0.0
///     "y'" = 20.0
/// "#)?;
/// let trajectory = model.simulate(&motus::Settings::default().t_end(10.0).stop_when("y < 0"))?;
/// let stop = trajectory.stop.as_ref().expect("it lands");
/// assert!((stop.t - 2.0 * 20.0 / 9.81).abs() < 1e-9);
/// let y = trajectory.column("y").unwrap();
/// assert!(*y.last().unwrap() < 0.0 && y.last().unwrap().abs() < 1e-12);
/// # Ok::<(), motus::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Model {
    inner: motus_model::Model,
}

impl Model {
    /// Read the model file at `path`.
    pub fn load(path: impl AsRef<std::path::Path>) -> Result<Model, Error> {
        Ok(Model { inner: motus_model::load(path)? })
    }

    /// Read a model from its TOML text (diagnostics name the file `<model>`).
    pub fn from_toml(text: &str) -> Result<Model, Error> {
        Model::from_toml_named("<model>", text)
    }

    /// Read a model from its TOML text, `file_name` naming it in diagnostics.
    pub fn from_toml_named(file_name: &str, text: &str) -> Result<Model, Error> {
        Ok(Model { inner: motus_model::parse_model(file_name, text)? })
    }

    /// The model as motus-model reads it (the crates' own types).
    pub fn inner(&self) -> &motus_model::Model {
        &self.inner
    }

    /// `name`, or the file name.
    pub fn name(&self) -> &str {
        &self.inner.name
    }

    /// The parameters and their values, in the order of the file.
    pub fn parameters(&self) -> Vec<(String, f64)> {
        self.inner.parameters.iter().map(|p| (p.symbol.to_string(), p.value)).collect()
    }

    /// The free coordinates, in the order of the state (`x` then `x'` per coordinate).
    pub fn free_coordinates(&self) -> Vec<String> {
        self.inner
            .problem
            .particles
            .iter()
            .flat_map(|p| p.placement.free_coordinates())
            .map(|q| q.to_string())
            .collect()
    }

    /// The equations of motion, solved for the accelerations and the reactions.
    ///
    /// ```
    /// let m = motus::Model::load("examples/pendulum-cylindrical.toml")?;
    /// let eqs = m.derive()?;
    /// let (phi, rhs) = &eqs.accelerations()[0];
    /// assert_eq!(phi, "phi''");
    /// assert_eq!(rhs, "-g*sin(phi)/l"); // (6.67b): phi'' = -(g/l) sin(phi)
    /// # Ok::<(), motus::Error>(())
    /// ```
    pub fn derive(&self) -> Result<Equations, Error> {
        Ok(Equations { eom: motus_model::derive_model(&self.inner)? })
    }

    /// Derive the equations once (in the form `motus derive --form auto` picks), to simulate
    /// them many times.
    pub fn compile(&self) -> Result<Compiled, Error> {
        self.compile_form(Form::Auto)
    }

    /// [`compile`](Model::compile) in the form asked for.
    pub fn compile_form(&self, form: Form) -> Result<Compiled, Error> {
        let derived = Derived::of(&self.inner, form)?;
        Ok(Compiled { model: self.inner.clone(), derived, pool: Default::default() })
    }

    /// Derive, compile and solve, the settings defaulting to the model's `[simulate]`.
    pub fn simulate(&self, settings: &Settings) -> Result<Trajectory, Error> {
        self.compile_form(settings.form)?.simulate(settings)
    }

    /// The analysis of `motus analyze` (equilibria, stability, closed forms, forced response)
    /// with its default options, in the form `motus analyze` chooses
    /// ([`crate::analysis::choose_form`]: the mass-matrix form where `M` couples accelerations).
    ///
    /// A model the analysis does not take up (`[constraints]`, equations too large) is a
    /// normal answer, [`Analyzed::Refused`] with the reason, as `motus analyze` prints it with
    /// exit status 0; an error is a model that cannot be derived or an analysis that fails
    /// (a switched force, [`Error::Analysis`]), as `motus analyze` exits with status 1.
    ///
    /// ```
    /// let m = motus::Model::load("examples/damped-oscillator.toml")?;
    /// let analysis = m.analyze()?;
    /// assert!(analysis.analysis().is_some_and(|a| a.closed_form.is_some()));
    /// let refused = motus::Model::load("examples/bead-hoop-implicit.toml")?.analyze()?;
    /// assert!(refused.refusal().is_some_and(|why| why.contains("[constraints]")));
    /// assert!(refused.to_text().starts_with("equilibria: not analysed: "));
    /// # Ok::<(), motus::Error>(())
    /// ```
    pub fn analyze(&self) -> Result<Analyzed, Error> {
        use crate::analysis::{Options, analyze_chosen, choose_form};
        let file = self.inner.file.name();
        analyze_chosen(&self.inner, &choose_form(&self.inner)?, &Options::default())
            .map_err(|e| Error::Analysis(format!("{file}: {e}")))
    }
}

/// What [`Model::analyze`] and `motus analyze` answer: the analysis, or why the model is not
/// analysed. Its text and JSON are the command line's.
#[derive(Clone, Debug)]
pub enum Analyzed {
    /// (boxed: an analysis is large, a refusal a line)
    Done(Box<motus_analysis::Analysis>),
    /// Not analysed, and why (the text after "not analysed: ").
    Refused(String),
}

impl Analyzed {
    /// The analysis, unless it was refused.
    pub fn analysis(&self) -> Option<&motus_analysis::Analysis> {
        match self {
            Analyzed::Done(a) => Some(a),
            Analyzed::Refused(_) => None,
        }
    }

    /// Why the model is not analysed, if it is not.
    pub fn refusal(&self) -> Option<&str> {
        match self {
            Analyzed::Done(_) => None,
            Analyzed::Refused(why) => Some(why),
        }
    }

    /// The text of `motus analyze`.
    pub fn to_text(&self) -> String {
        match self {
            Analyzed::Done(a) => a.to_text(),
            Analyzed::Refused(why) => format!("equilibria: not analysed: {why}\n"),
        }
    }
}

/// The JSON of `motus analyze --format json`.
impl serde::Serialize for Analyzed {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Analyzed::Done(a) => a.serialize(serializer),
            Analyzed::Refused(why) => crate::analysis::AnalysisRefused::new(why).serialize(serializer),
        }
    }
}

/// The derived equations of motion: each acceleration `q''` and each reaction as an
/// expression of `q`, `q'`, `t` and the parameters.
#[derive(Clone, Debug)]
pub struct Equations {
    eom: EquationsOfMotion,
}

impl Equations {
    /// `(q'', its expression)` per free coordinate, as text `motus simplify` reads back.
    pub fn accelerations(&self) -> Vec<(String, String)> {
        self.eom
            .equations
            .iter()
            .map(|e| (e.coordinate.derivative().derivative().to_string(), e.rhs.to_string()))
            .collect()
    }

    /// `(reaction, its expression)` per unknown reaction, as text.
    pub fn reactions(&self) -> Vec<(String, String)> {
        self.eom.reactions.iter().map(|r| (r.name.to_string(), r.expr.to_string())).collect()
    }

    /// The equations as motus-mechanics gives them (expressions as [`motus_expr::Expr`]).
    pub fn inner(&self) -> &EquationsOfMotion {
        &self.eom
    }
}

/// A model with its equations derived and compiled, ready to be simulated any number of times
/// with other parameter values and initial states: the derivation is done once, the tapes
/// (and the native code) are compiled by the first run and kept for the next ones (the
/// parameters are inputs of the tapes, not constants folded in). `Send + Sync`: threads share
/// one `Compiled`, each run taking a compiled system from a pool (one per thread at most);
/// clones share the pool.
///
/// ```
/// let compiled = motus::Model::load("examples/pendulum-cylindrical.toml")?.compile()?;
/// let t_end = |phi0: f64| -> Result<f64, motus::Error> {
///     let run = compiled.simulate(&motus::Settings::default().t_end(1.0).set("phi", phi0))?;
///     Ok(*run.column("t").unwrap().last().unwrap())
/// };
/// assert_eq!(t_end(0.1)?, 1.0);
/// assert_eq!(t_end(0.2)?, 1.0); // the second run reuses the first one's tapes
/// # Ok::<(), motus::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct Compiled {
    model: motus_model::Model,
    derived: Derived,
    pool: std::sync::Arc<Pool>,
}

/// The compiled systems not in use by a run, and how many were compiled.
#[derive(Default)]
struct Pool {
    idle: std::sync::Mutex<Vec<simulation::Prepared>>,
    compilations: std::sync::atomic::AtomicUsize,
}

impl Pool {
    fn give_back(&self, prepared: simulation::Prepared) {
        if let Ok(mut idle) = self.idle.lock() {
            idle.push(prepared);
        }
    }
}

impl std::fmt::Debug for Pool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.idle.lock().map(|p| p.len()).unwrap_or(0);
        f.debug_struct("Pool").field("idle", &n).finish()
    }
}

impl Compiled {
    /// Whether the equations are in the mass-matrix form (else explicit).
    pub fn is_mass_matrix(&self) -> bool {
        matches!(self.derived, Derived::MassMatrix(_))
    }

    /// The model as read (before any settings).
    pub(crate) fn model(&self) -> &motus_model::Model {
        &self.model
    }

    /// How many times the equations were compiled to a system (tapes, native code) for the
    /// runs and right-hand sides of this `Compiled` and its clones: once per thread that ran
    /// at the same time, plus once per change of engine or of stop conditions; other values of
    /// the parameters and of the initial state reuse a compiled system.
    ///
    /// ```
    /// let compiled = motus::Model::load("examples/double-pendulum.toml")?.compile()?;
    /// for phi in [0.1, 0.2, 0.3] {
    ///     compiled.simulate(&motus::Settings::default().t_end(0.1).set("l1", 1.0 + phi))?;
    /// }
    /// assert_eq!(compiled.compilations(), 1);
    /// # Ok::<(), motus::Error>(())
    /// ```
    pub fn compilations(&self) -> usize {
        self.pool.compilations.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Solve with `settings` (over the model's `[simulate]`, then the defaults; the form is
    /// this one's, whatever `settings` asks).
    pub fn simulate(&self, settings: &Settings) -> Result<Trajectory, Error> {
        let mut rows = Collect::default();
        let (ended, columns, drift) = self.run_into(settings, &mut rows)?;
        if let Some(failure) = ended.failure {
            return Err(Error::Solve(format!("{failure:#}")));
        }
        Ok(Trajectory::from_rows(columns, &rows.rows, ended.stop, ended.stats, drift, ended.crossings))
    }

    /// One run with `settings`, its rows to `sink`: how it ended (a failure of the solve is
    /// in it), the columns of the rows, the drift from `[constraints]`. An error here comes
    /// before any row (settings, initial state, compilation). The model is not copied (only
    /// a compilation copies it).
    pub(crate) fn run_into(
        &self,
        settings: &Settings,
        sink: &mut dyn simulation::RowSink,
    ) -> Result<(RunEnded, Vec<String>, Option<f64>), Error> {
        let (values, run) = settings.values(&self.model)?;
        let prepared = self.take(&values, &run)?;
        let (stop_when, record_when) = (values.stop_when(&self.model), values.record_when(&self.model));
        let ended = simulation::run_stopping_at(stop_when, record_when, &run, &prepared, sink);
        let (columns, drift) = (prepared.columns.clone(), prepared.drift());
        self.pool.give_back(prepared);
        let (stop, crossings) = (ended.stop, ended.crossings);
        Ok((RunEnded { stop, crossings, stats: ended.stats, failure: ended.failure }, columns, drift))
    }

    /// The columns of a run with `settings` (`t`, the states, the reactions, the `[outputs]`):
    /// compiling for it if no run did yet.
    pub(crate) fn columns(&self, settings: &Settings) -> Result<Vec<String>, Error> {
        let (values, run) = settings.values(&self.model)?;
        let prepared = self.take(&values, &run)?;
        let columns = prepared.columns.clone();
        self.pool.give_back(prepared);
        Ok(columns)
    }

    /// A compiled system for a run of `values` from the pool (rebound to them), or a new one.
    fn take(&self, values: &RunValues, run: &simulation::RunSettings) -> Result<simulation::Prepared, Error> {
        let idle = self.pool.idle.lock().ok().and_then(|mut pool| pool.pop());
        if let Some(mut prepared) = idle
            && prepared.rebind(&self.model, values, run).map_err(compile_error)?
        {
            return Ok(prepared);
        }
        self.pool.compilations.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let model = values.clone().applied_to(&self.model);
        simulation::prepare_derived(&model, &self.derived, run).map_err(compile_error)
    }
}

/// How a run of [`Compiled::run_into`] ended.
pub(crate) struct RunEnded {
    pub(crate) stop: Option<Stop>,
    pub(crate) crossings: Vec<crate::Crossing>,
    pub(crate) stats: motus_ode::Stats,
    pub(crate) failure: Option<anyhow::Error>,
}
/// A failure to prepare a run: the initial state incomplete, or the equations not compiled.
fn compile_error(e: anyhow::Error) -> Error {
    Error::Compile(format!("{e:#}"))
}

/// The first-order right-hand side `y' = f(t, y)` of a model at one run's parameter values,
/// for a solver outside motus (the Python package's `rhs()`, for SciPy's `solve_ivp`). The
/// states are those of [`Trajectory`] (`q, q'` per free coordinate); `[constraints]` are not
/// projected (only motus's own runs project).
///
/// It holds one of its [`Compiled`]'s systems, given back when it is dropped (the next
/// `rhs` or run reuses it).
pub struct Rhs {
    prepared: Option<simulation::Prepared>,
    pool: std::sync::Arc<Pool>,
    t0: f64,
    t_end: f64,
}

impl Drop for Rhs {
    fn drop(&mut self) {
        if let Some(prepared) = self.prepared.take() {
            self.pool.give_back(prepared);
        }
    }
}

impl Rhs {
    fn prepared(&self) -> &simulation::Prepared {
        self.prepared.as_ref().expect("an Rhs holds its system until it is dropped")
    }

    /// The state names, in the order of `y`.
    pub fn states(&self) -> Vec<String> {
        self.prepared().system.state_names()
    }

    /// The initial state at [`t0`](Rhs::t0), from the model and the settings' overrides.
    pub fn y0(&self) -> &[f64] {
        &self.prepared().y0
    }

    /// The run's start time.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// The run's end time.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// `dy = f(t, y)`; `y` and `dy` must have [`states`](Rhs::states)' length (else an error,
    /// never a panic). A singular mass matrix gives NaN.
    pub fn eval(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Error> {
        let prepared = self.prepared();
        let n = prepared.dimension();
        for (name, v) in [("y", y.len()), ("dy", dy.len())] {
            if v != n {
                return Err(Error::settings(format!("{name} has {v} entries, not the {n} of the state")));
            }
        }
        match &prepared.system {
            simulation::System::Explicit(s) => s.rhs(t, y, dy),
            simulation::System::MassMatrix(m) => m.system.rhs(t, y, dy),
        }
        Ok(())
    }
}

impl Compiled {
    /// The right-hand side at the parameter values and initial state of `settings` (a
    /// compiled system of the pool, as a run takes one).
    pub fn rhs(&self, settings: &Settings) -> Result<Rhs, Error> {
        let (values, run) = settings.values(&self.model)?;
        let prepared = self.take(&values, &run)?;
        Ok(Rhs { prepared: Some(prepared), pool: self.pool.clone(), t0: run.t0, t_end: run.t_end })
    }
}

impl Model {
    /// [`Compiled::rhs`] of this model in the settings' form.
    pub fn rhs(&self, settings: &Settings) -> Result<Rhs, Error> {
        self.compile_form(settings.form)?.rhs(settings)
    }
}
