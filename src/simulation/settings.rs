//! What a run is asked for ([`Settings`], builder style, every field defaulting to the model's
//! `[simulate]` and then to motus's defaults) and what it runs with ([`RunSettings`], resolved
//! and checked against the solver's bounds).

use super::stop::stop_condition;
use crate::error::{Error, Location};
use motus_expr::{Span, Symbol};
use motus_model::{Initial, Model, Parameter, Setting, StopCondition};
use motus_ode::{Method, Num};

/// The most output intervals a grid may have: 10^8 rows are gigabytes of CSV already; a finer
/// `dt` is refused before the run.
pub const MAX_GRID_ROWS: f64 = 1e8;

/// Native code is the default where this build has the JIT and Cranelift supports the host.
pub const NATIVE_BY_DEFAULT: bool =
    cfg!(all(feature = "jit", any(target_arch = "x86_64", target_arch = "aarch64")));

/// Which form of the equations a run integrates.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Form {
    /// The form `motus derive --form auto` prints: the mass-matrix form where `M` couples 3 or
    /// more accelerations with long entries (the explicit solve grows steeply there), else the
    /// explicit one (always with `[constraints]`, which are projected on the explicit system).
    #[default]
    Auto,
    /// `q'' = g(q, q', t)`, solved exactly for the accelerations and the reactions.
    Explicit,
    /// `M(q, t) q'' = f(q, q', t)`, `q''` solved numerically (LU) at each evaluation.
    MassMatrix,
}

impl std::str::FromStr for Form {
    type Err = String;
    fn from_str(s: &str) -> Result<Form, String> {
        match s.trim() {
            "auto" => Ok(Form::Auto),
            "explicit" => Ok(Form::Explicit),
            "mass-matrix" => Ok(Form::MassMatrix),
            other => Err(format!("`{other}` is not a form: expected auto, explicit or mass-matrix")),
        }
    }
}

/// A parameter or initial value set for one run.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Override {
    pub(crate) name: String,
    pub(crate) value: f64,
    /// The command line's `--set NAME=VALUE` and its value as typed, for its messages.
    pub(crate) written: Option<(String, String)>,
}

/// The settings of a simulation, each defaulting to the model's `[simulate]` and then to
/// motus's own default: `t0 = 0`, `t_end = 10`, `dt = (t_end - t0)/200`, DOP853, `rtol =
/// 1e-10`, `atol = 1e-12`, at most 10^6 steps, the model's stop conditions, native code where
/// the build has it.
///
/// ```
/// use motus::{Method, Settings};
/// let s = Settings::default().t_end(2.0).dt(0.01).method(Method::Dopri5).set("g", 9.8).stop_when("y < 0");
/// assert_eq!(s, Settings::default().stop_when("y < 0").set("g", 9.8).dt(0.01).t_end(2.0).method(Method::Dopri5));
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Settings {
    t0: Option<f64>,
    t_end: Option<f64>,
    dt: Option<f64>,
    method: Option<Method>,
    /// A method by name, parsed where `[simulate] method` is (the command line's `--method`).
    method_named: Option<String>,
    rtol: Option<f64>,
    atol: Option<f64>,
    max_steps: Option<usize>,
    max_step: Option<f64>,
    stop_when: Option<Vec<String>>,
    record_when: Option<Vec<String>>,
    pub(crate) overrides: Vec<Override>,
    pub(crate) form: Form,
    native: Option<bool>,
    /// Messages name the command line's flags (`--rtol`) rather than the setting.
    pub(crate) from_command_line: bool,
}

impl Settings {
    /// The start time.
    pub fn t0(mut self, t0: f64) -> Self {
        self.t0 = Some(t0);
        self
    }
    /// The end time.
    pub fn t_end(mut self, t_end: f64) -> Self {
        self.t_end = Some(t_end);
        self
    }
    /// The output interval; 0 for the solver's own steps.
    pub fn dt(mut self, dt: f64) -> Self {
        self.dt = Some(dt);
        self
    }
    pub fn method(mut self, method: Method) -> Self {
        self.method = Some(method);
        self
    }
    /// The relative tolerance.
    pub fn rtol(mut self, rtol: f64) -> Self {
        self.rtol = Some(rtol);
        self
    }
    /// The absolute tolerance.
    pub fn atol(mut self, atol: f64) -> Self {
        self.atol = Some(atol);
        self
    }
    /// The solver gives up after so many steps.
    pub fn max_steps(mut self, n: usize) -> Self {
        self.max_steps = Some(n);
        self
    }
    /// The largest step the solver may take.
    pub fn max_step(mut self, h: f64) -> Self {
        self.max_step = Some(h);
        self
    }
    /// A condition that ends the run, as `[simulate] stop_when` writes one (`"y < 0"`); the
    /// conditions given here replace the model's.
    pub fn stop_when(mut self, condition: impl Into<String>) -> Self {
        self.stop_when.get_or_insert_with(Vec::new).push(condition.into());
        self
    }
    /// A condition whose every crossing the run records without stopping, as
    /// `[simulate] record_when` writes one (`"phi' < 0"`): see
    /// [`Trajectory::crossings`](crate::Trajectory::crossings); the conditions given here
    /// replace the model's.
    pub fn record_when(mut self, condition: impl Into<String>) -> Self {
        self.record_when.get_or_insert_with(Vec::new).push(condition.into());
        self
    }
    /// A parameter's value, or a free coordinate's (`"x"`) or its rate's (`"x'"`) initial value.
    pub fn set(mut self, name: impl Into<String>, value: f64) -> Self {
        self.overrides.push(Override { name: name.into(), value, written: None });
        self
    }
    /// The form of the equations integrated by [`Model::simulate`](crate::Model::simulate)
    /// (a [`Compiled`](crate::Compiled) model has its form already).
    pub fn form(mut self, form: Form) -> Self {
        self.form = form;
        self
    }
    /// Native code (`true`, an error in a build without the `jit` feature) or the interpreter
    /// (`false`) for the right-hand side; the same numbers either way.
    pub fn native(mut self, native: bool) -> Self {
        self.native = Some(native);
        self
    }

    pub(crate) fn method_named(mut self, name: &str) -> Self {
        self.method_named = Some(name.to_owned());
        self
    }

    pub(crate) fn set_written(mut self, name: &str, value: f64, written: (String, String)) -> Self {
        self.overrides.push(Override { name: name.to_owned(), value, written: Some(written) });
        self
    }

    /// `model` with the overrides and stop conditions applied, and the settings resolved
    /// against its `[simulate]`.
    pub(crate) fn apply(&self, model: &Model) -> Result<(Model, RunSettings), Error> {
        let (values, run) = self.values(model)?;
        Ok((values.applied_to(model), run))
    }

    /// What a run with these settings changes of `model` (its parameter values, initial state
    /// and stop conditions), and the settings resolved against its `[simulate]`: what
    /// [`apply`](Settings::apply) gives, without copying the model.
    pub(crate) fn values(&self, model: &Model) -> Result<(RunValues, RunSettings), Error> {
        let mut values = RunValues {
            parameters: model.parameters.clone(),
            initial: model.initial.clone(),
            stop_when: None,
            record_when: None,
        };
        apply_overrides(model, &mut values, &self.overrides)?;
        if let Some(conditions) = &self.stop_when {
            values.stop_when = Some(
                conditions
                    .iter()
                    .map(|c| {
                        stop_condition(model, c, self.from_command_line)
                            .map_err(|e| Error::settings(format!("{e:#}")))
                    })
                    .collect::<Result<_, _>>()?,
            );
        }
        if let Some(conditions) = &self.record_when {
            values.record_when = Some(
                conditions
                    .iter()
                    .map(|c| {
                        super::stop::condition(model, c, super::stop::Purpose::Record, self.from_command_line)
                            .map_err(|e| Error::settings(format!("{e:#}")))
                    })
                    .collect::<Result<_, _>>()?,
            );
        }
        let run = self.resolve(model)?;
        Ok((values, run))
    }

    /// The settings of one run: these, then `model`'s `[simulate]`, then the defaults; each
    /// checked against the solver's bounds, the message naming where the value came from.
    pub(crate) fn resolve(&self, model: &Model) -> Result<RunSettings, Error> {
        let file = &model.simulate;
        let at = |span: Span| {
            let (line, column) = model.file.line_column(span.start);
            Location { file: model.file.name().to_owned(), line, column }
        };
        // the value: this override, or the file's (with its place), or none
        let pick = |mine: Option<f64>, theirs: &Option<Setting<f64>>| match (mine, theirs) {
            (Some(v), _) => Some((v, None)),
            (None, Some(s)) => Some((s.value, Some(at(s.span)))),
            (None, None) => None,
        };
        let fail = |message: String, location: Option<Location>| Error::Settings { message, location };
        let (t0, t0_at) = pick(self.t0, &file.t0).unwrap_or((0.0, None));
        if !t0.is_finite() {
            return Err(fail(format!("the start time t0 = {} must be finite", Num(t0)), t0_at));
        }
        let (t_end, t_end_at) = pick(self.t_end, &file.t_end).unwrap_or((10.0, None));
        if t_end.partial_cmp(&t0) != Some(std::cmp::Ordering::Greater) || !t_end.is_finite() {
            return Err(fail(
                format!(
                    "the end time t_end = {} must be finite and after the start time t0 = {} (the simulation runs forward in time)",
                    Num(t_end),
                    Num(t0)
                ),
                t_end_at,
            ));
        }
        let dt = match pick(self.dt, &file.dt) {
            Some((0.0, _)) => None,
            Some((dt, _)) if dt > 0.0 && dt.is_finite() => Some(dt),
            Some((dt, dt_at)) => {
                return Err(fail(
                    format!(
                        "the output interval dt = {} must be positive (or 0 for the solver's steps)",
                        Num(dt)
                    ),
                    dt_at,
                ));
            }
            None => Some((t_end - t0) / 200.0),
        };
        if let Some(dt) = dt
            && (t_end - t0) / dt > MAX_GRID_ROWS
        {
            return Err(fail(
                format!(
                    "the output interval dt = {} gives {} rows over [{}, {}], more than the limit of 10^8 \
                     (gigabytes of output); use a larger dt, or dt = 0 for the solver's own steps",
                    Num(dt),
                    Num(((t_end - t0) / dt).floor()),
                    Num(t0),
                    Num(t_end)
                ),
                file.dt.as_ref().filter(|_| self.dt.is_none()).map(|s| at(s.span)),
            ));
        }
        let method = match (self.method, &file.method) {
            (Some(m), _) => m,
            (None, _) if self.method_named.is_some() => {
                let name = self.method_named.as_deref().unwrap_or_default();
                name.parse::<Method>().map_err(|e| fail(e.to_string(), None))?
            }
            (None, Some(s)) => {
                s.value.parse::<Method>().map_err(|e| fail(e.to_string(), Some(at(s.span))))?
            }
            (None, None) => Method::default(),
        };
        let max_steps = match (self.max_steps, &file.max_steps) {
            (Some(n), _) => n,
            (None, Some(s)) if s.value > 0 => s.value as usize,
            (None, Some(s)) => {
                return Err(fail("[simulate] max_steps must be a positive integer".into(), Some(at(s.span))));
            }
            (None, None) => 1_000_000,
        };
        // the message names where the value came from
        let from_command_line = self.from_command_line;
        let where_from = |mine: Option<f64>, key: &str| match mine {
            Some(_) if from_command_line => format!("--{key}"),
            Some(_) => key.to_owned(),
            None => format!("[simulate] {key}"),
        };
        let (rtol, rtol_at) = pick(self.rtol, &file.rtol).unwrap_or((1e-10, None));
        if !(rtol > 10.0 * f64::EPSILON && rtol < 1.0) {
            return Err(fail(
                format!(
                    "{} = {}: a relative tolerance must be between 2.2e-15 (10 machine epsilons) and 1, e.g. 1e-8",
                    where_from(self.rtol, "rtol"),
                    Num(rtol)
                ),
                rtol_at,
            ));
        }
        let (atol, atol_at) = pick(self.atol, &file.atol).unwrap_or((1e-12, None));
        if !(atol > 0.0 && atol.is_finite()) {
            return Err(fail(
                format!(
                    "{} = {}: an absolute tolerance must be positive and finite, e.g. 1e-10",
                    where_from(self.atol, "atol"),
                    Num(atol)
                ),
                atol_at,
            ));
        }
        Ok(RunSettings {
            t0,
            t_end,
            dt,
            method,
            rtol,
            atol,
            max_steps,
            max_step: pick(self.max_step, &file.max_step).map(|(h, _)| h),
            jit: self.native.unwrap_or(NATIVE_BY_DEFAULT),
        })
    }
}

/// The settings of one run, resolved: `[simulate]`, then the overrides, then the defaults.
#[derive(Clone, Debug)]
pub struct RunSettings {
    pub t0: f64,
    pub t_end: f64,
    /// `None`: the solver's steps.
    pub dt: Option<f64>,
    pub method: Method,
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    pub max_step: Option<f64>,
    /// The right-hand side as native code (the `jit` feature) rather than interpreted.
    pub jit: bool,
}

/// What one run changes of its model: the parameter values and the initial state (the
/// overrides applied), and the stop conditions when the settings replace the model's.
#[derive(Clone, Debug)]
pub(crate) struct RunValues {
    pub(crate) parameters: Vec<Parameter>,
    /// The initial values, with the `[initial]` expressions still followed (a value set for a
    /// run replaces its own).
    pub(crate) initial: Vec<Initial>,
    pub(crate) stop_when: Option<Vec<StopCondition>>,
    pub(crate) record_when: Option<Vec<StopCondition>>,
}

impl RunValues {
    /// The stop conditions of the run: these, or `model`'s.
    pub(crate) fn stop_when<'a>(&'a self, model: &'a Model) -> &'a [StopCondition] {
        self.stop_when.as_deref().unwrap_or(&model.stop_when)
    }

    /// The recorded conditions of the run: these, or `model`'s.
    pub(crate) fn record_when<'a>(&'a self, model: &'a Model) -> &'a [StopCondition] {
        self.record_when.as_deref().unwrap_or(&model.record_when)
    }

    /// `model` with these values: a whole copy of the model, made only to compile it.
    pub(crate) fn applied_to(self, model: &Model) -> Model {
        let mut model = model.clone();
        model.parameters = self.parameters;
        model.initial = self.initial;
        if let Some(stop_when) = self.stop_when {
            model.stop_when = stop_when;
        }
        if let Some(record_when) = self.record_when {
            model.record_when = record_when;
        }
        model
    }
}

/// Set the parameters and initial values of `overrides` (of `model`) in `values`.
fn apply_overrides(model: &Model, values: &mut RunValues, overrides: &[Override]) -> Result<(), Error> {
    for o in overrides {
        let (name, value) = (o.name.trim(), o.value);
        let (label, value_text) = match &o.written {
            Some((whole, value)) => (format!("--set {whole}"), value.clone()),
            None => (format!("set {name} = {}", Num(value)), Num(value).to_string()),
        };
        if !value.is_finite() {
            return Err(Error::settings(format!("{label}: `{value_text}` is not a finite number")));
        }
        let symbol = motus_expr::parse(name).ok().and_then(|e| e.as_sym());
        let Some(symbol) = symbol else {
            return Err(Error::settings(format!("{label}: `{name}` is not a name")));
        };
        if let Some(p) = values.parameters.iter_mut().find(|p| p.symbol == symbol) {
            p.value = value;
            // `[initial]` values written as expressions of the parameters follow them
            let RunValues { parameters, initial, .. } = &mut *values;
            if let Err(q) = motus_model::evaluate_initial(parameters, initial) {
                return Err(Error::settings(format!(
                    "{label}: the initial value of `{q}` has no finite value with {name} = {value_text}"
                )));
            }
            continue;
        }
        let free: Vec<Symbol> =
            model.problem.particles.iter().flat_map(|p| p.placement.free_coordinates()).collect();
        if symbol.order() <= 1 && free.contains(&symbol.base()) {
            // a value set here replaces the file's expression, also when parameters change later
            match values.initial.iter_mut().find(|q| q.coordinate == symbol) {
                Some(q) => {
                    q.value = value;
                    q.expression = None;
                }
                None => {
                    values.initial.push(Initial { coordinate: symbol, value, expression: None, span: None })
                }
            }
            continue;
        }
        let mut names: Vec<String> = model.parameters.iter().map(|p| p.symbol.to_string()).collect();
        for q in &free {
            names.push(q.to_string());
            names.push(q.derivative().to_string());
        }
        let hint = motus_expr::suggest::nearest(name, names.clone())
            .map(|n| format!("did you mean `{n}`?"))
            .unwrap_or_else(|| format!("the names are {}", names.join(", ")));
        return Err(Error::settings(format!(
            "{label}: `{name}` is neither a parameter nor a free coordinate or its rate; {hint}"
        )));
    }
    Ok(())
}
