//! The pipeline of one model: [`Model`] loaded, its [`Equations`] derived, [`Compiled`], and
//! simulated into a [`Trajectory`].

use crate::error::Error;
use crate::simulation::{self, Collect, Derivation, Form, Settings};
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
        self.inner.parameters.iter().map(|(p, v)| (p.to_string(), *v)).collect()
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
        let derived = Derivation::of(&self.inner, form)?;
        Ok(Compiled { model: self.inner.clone(), derived, pool: Default::default() })
    }

    /// Derive, compile and solve, the settings defaulting to the model's `[simulate]`.
    pub fn simulate(&self, settings: &Settings) -> Result<Trajectory, Error> {
        self.compile_form(settings.form)?.simulate(settings)
    }

    /// The analysis of `motus analyze` (equilibria, stability, closed forms, forced response)
    /// with its default options, in the form `motus analyze` chooses
    /// ([`crate::analysis::choose_form`]: the mass-matrix form where `M` couples accelerations).
    /// A model the analysis refuses (`[constraints]`, equations too large) is an
    /// [`Error::Analysis`] with the reason.
    ///
    /// ```
    /// let m = motus::Model::load("examples/damped-oscillator.toml")?;
    /// let analysis = m.analyze()?;
    /// assert!(!analysis.to_text().is_empty());
    /// # Ok::<(), motus::Error>(())
    /// ```
    pub fn analyze(&self) -> Result<motus_analysis::Analysis, Error> {
        use crate::analysis::{AnalysedForm, Options, analyze, analyze_mass_matrix, choose_form};
        let file = self.inner.file.name();
        let options = Options::default();
        match choose_form(&self.inner)? {
            AnalysedForm::Explicit(eom) => analyze(&self.inner, &eom, &options),
            AnalysedForm::MassMatrix(form) => analyze_mass_matrix(&self.inner, &form, &options),
            AnalysedForm::Refused(why) => {
                return Err(Error::Analysis(format!("{file}: not analysed: {why}")));
            }
        }
        .map_err(|e| Error::Analysis(format!("{file}: {e}")))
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
    derived: Derivation,
    pool: std::sync::Arc<Pool>,
}

/// The compiled systems not in use by a run.
#[derive(Default)]
struct Pool(std::sync::Mutex<Vec<simulation::Prepared>>);

impl std::fmt::Debug for Pool {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.0.lock().map(|p| p.len()).unwrap_or(0);
        f.debug_struct("Pool").field("idle", &n).finish()
    }
}

impl Compiled {
    /// Whether the equations are in the mass-matrix form (else explicit).
    pub fn is_mass_matrix(&self) -> bool {
        matches!(self.derived, Derivation::MassMatrix(_))
    }

    /// The model as read (before any settings).
    pub(crate) fn model(&self) -> &motus_model::Model {
        &self.model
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
    /// before any row (settings, initial state, compilation).
    pub(crate) fn run_into(
        &self,
        settings: &Settings,
        sink: &mut dyn simulation::RowSink,
    ) -> Result<(RunEnded, Vec<String>, Option<f64>), Error> {
        let (model, run) = settings.apply(&self.model)?;
        let prepared = self.take(&model, &run)?;
        let ended = simulation::run_into(&model, &run, &prepared, sink);
        let (columns, drift) = (prepared.columns.clone(), prepared.drift());
        self.give_back(prepared);
        let (stop, crossings) = (ended.stop, ended.crossings);
        Ok((RunEnded { stop, crossings, stats: ended.stats, failure: ended.failure }, columns, drift))
    }

    /// The columns of a run with `settings` (`t`, the states, the reactions, the `[outputs]`):
    /// compiling for it if no run did yet.
    pub(crate) fn columns(&self, settings: &Settings) -> Result<Vec<String>, Error> {
        let (model, run) = settings.apply(&self.model)?;
        let prepared = self.take(&model, &run)?;
        let columns = prepared.columns.clone();
        self.give_back(prepared);
        Ok(columns)
    }

    fn give_back(&self, prepared: simulation::Prepared) {
        if let Ok(mut pool) = self.pool.0.lock() {
            pool.push(prepared);
        }
    }

    /// A compiled system for `model` (this one's, with its run's values) from the pool, or a
    /// new one.
    fn take(
        &self,
        model: &motus_model::Model,
        run: &simulation::RunSettings,
    ) -> Result<simulation::Prepared, Error> {
        let idle = self.pool.0.lock().ok().and_then(|mut pool| pool.pop());
        if let Some(mut prepared) = idle
            && prepared.rebind(model, run).map_err(compile_error)?
        {
            return Ok(prepared);
        }
        simulation::prepare_derived(model, &self.derived, run).map_err(compile_error)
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
pub struct Rhs {
    prepared: simulation::Prepared,
    t0: f64,
    t_end: f64,
}

impl Rhs {
    /// The state names, in the order of `y`.
    pub fn states(&self) -> Vec<String> {
        self.prepared.system.state_names()
    }

    /// The initial state at [`t0`](Rhs::t0), from the model and the settings' overrides.
    pub fn y0(&self) -> &[f64] {
        &self.prepared.y0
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
        let n = self.prepared.dimension();
        if y.len() != n || dy.len() != n {
            return Err(Error::settings(format!("the state has {n} entries, not {}", y.len())));
        }
        match &self.prepared.system {
            simulation::System::Explicit(s) => s.rhs(t, y, dy),
            simulation::System::MassMatrix(m) => m.system.rhs(t, y, dy),
        }
        Ok(())
    }
}

impl Compiled {
    /// The right-hand side at the parameter values and initial state of `settings`.
    pub fn rhs(&self, settings: &Settings) -> Result<Rhs, Error> {
        let (model, run) = settings.apply(&self.model)?;
        let prepared = simulation::prepare_derived(&model, &self.derived, &run).map_err(compile_error)?;
        Ok(Rhs { prepared, t0: run.t0, t_end: run.t_end })
    }
}

impl Model {
    /// [`Compiled::rhs`] of this model in the settings' form.
    pub fn rhs(&self, settings: &Settings) -> Result<Rhs, Error> {
        self.compile_form(settings.form)?.rhs(settings)
    }
}
