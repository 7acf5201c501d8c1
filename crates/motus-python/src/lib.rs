//! `motus._motus`: the native half of the Python package `motus` (the pure-Python half,
//! python/motus/__init__.py, wraps it in the documented API). Everything goes through the
//! facade crate's library API (`motus::Model`, `Settings`, `Trajectory`, `Rhs`); expressions
//! reach Python as text, LaTeX and the SymPy source of motus-expr's printer.

use motus::expr::print::sympy::{BindingKind, Sympy};
use motus::expr::{Expr, Symbol, to_latex};
use motus::{Form, Method, Settings};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

mod sweep;

create_exception!(
    _motus,
    ModelError,
    PyException,
    "A mistake in a model, its settings or its run; the message is motus's diagnostic (file:line:column, the line, a hint)."
);

fn model_error(e: motus::Error) -> PyErr {
    ModelError::new_err(e.to_string())
}

/// A model loaded from a file or from TOML text.
#[pyclass(module = "motus._motus", name = "Model", frozen)]
struct PyModel {
    inner: motus::Model,
}

#[pyfunction]
fn load(path: &str) -> PyResult<PyModel> {
    motus::Model::load(path).map(|inner| PyModel { inner }).map_err(model_error)
}

#[pyfunction]
#[pyo3(signature = (text, name = "<model>"))]
fn from_toml(text: &str, name: &str) -> PyResult<PyModel> {
    motus::Model::from_toml_named(name, text).map(|inner| PyModel { inner }).map_err(model_error)
}

/// The settings of a run from Python keywords (`None`: the model's `[simulate]`, then motus's
/// defaults).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
struct RunOptions {
    t0: Option<f64>,
    t_end: Option<f64>,
    dt: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    method: Option<String>,
    max_steps: Option<usize>,
    max_step: Option<f64>,
    stop_when: Option<Vec<String>>,
    record_when: Option<Vec<String>>,
    set: Option<Vec<(String, f64)>>,
    form: Option<String>,
    native: Option<bool>,
}

impl RunOptions {
    /// The form asked for (`None`: auto).
    fn form(&self) -> PyResult<Form> {
        match &self.form {
            Some(f) => f.parse().map_err(PyValueError::new_err),
            None => Ok(Form::Auto),
        }
    }

    fn settings(&self) -> PyResult<Settings> {
        let mut s = Settings::default();
        if let Some(v) = self.t0 {
            s = s.t0(v);
        }
        if let Some(v) = self.t_end {
            s = s.t_end(v);
        }
        if let Some(v) = self.dt {
            s = s.dt(v);
        }
        if let Some(v) = self.rtol {
            s = s.rtol(v);
        }
        if let Some(v) = self.atol {
            s = s.atol(v);
        }
        if let Some(m) = &self.method {
            let method: Method = m.parse().map_err(|e| ModelError::new_err(format!("{e}")))?;
            s = s.method(method);
        }
        if let Some(v) = self.max_steps {
            s = s.max_steps(v);
        }
        if let Some(v) = self.max_step {
            s = s.max_step(v);
        }
        for c in self.stop_when.iter().flatten() {
            s = s.stop_when(c.clone());
        }
        for c in self.record_when.iter().flatten() {
            s = s.record_when(c.clone());
        }
        for (name, value) in self.set.iter().flatten() {
            s = s.set(name.clone(), *value);
        }
        s = s.form(self.form()?);
        if let Some(n) = self.native {
            s = s.native(n);
        }
        Ok(s)
    }
}

/// One expression for Python: its text, LaTeX and SymPy source.
fn expression<'py>(py: Python<'py>, printer: &mut Sympy, e: &Expr) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("text", e.to_string())?;
    d.set_item("latex", to_latex(e))?;
    d.set_item("sympy", printer.expr(e).map_err(|e| ModelError::new_err(e.to_string()))?)?;
    Ok(d)
}

#[pymethods]
impl PyModel {
    /// `name`, or the file name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// The parameters and their values, in the order of the file.
    #[getter]
    fn parameters(&self) -> Vec<(String, f64)> {
        self.inner.parameters()
    }

    /// The free coordinates, in the order of the state.
    #[getter]
    fn free_coordinates(&self) -> Vec<String> {
        self.inner.free_coordinates()
    }

    /// The explicit equations (`q'' = …`) and the reactions: a dict of lists of dicts
    /// (`lhs`, `rhs` each with `text`, `latex`, `sympy`), and the SymPy variables.
    fn derive<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let eqs = self.inner.derive().map_err(model_error)?;
        let eom = eqs.inner();
        let mut printer = Sympy::new(self.inner.inner().problem.time, &eom.free_coordinates);
        let equations = PyList::empty(py);
        for e in &eom.equations {
            let d = PyDict::new(py);
            d.set_item("coordinate", e.coordinate.to_string())?;
            let lhs: Symbol = e.coordinate.derivative().derivative();
            d.set_item("lhs", expression(py, &mut printer, &Expr::sym(lhs))?)?;
            d.set_item("rhs", expression(py, &mut printer, &e.rhs)?)?;
            equations.append(d)?;
        }
        let reactions = PyList::empty(py);
        for r in &eom.reactions {
            let d = PyDict::new(py);
            d.set_item("name", r.name.to_string())?;
            d.set_item("lhs", expression(py, &mut printer, &Expr::sym(r.name))?)?;
            d.set_item("rhs", expression(py, &mut printer, &r.expr)?)?;
            reactions.append(d)?;
        }
        let bindings = PyList::empty(py);
        for b in printer.bindings() {
            let kind = match b.kind {
                BindingKind::Time => "time",
                BindingKind::Function => "function",
                BindingKind::Symbol => "symbol",
            };
            bindings.append((b.ident.clone(), b.name.clone(), kind))?;
        }
        let out = PyDict::new(py);
        out.set_item("model", self.inner.name())?;
        out.set_item(
            "free_coordinates",
            eom.free_coordinates.iter().map(|q| q.to_string()).collect::<Vec<_>>(),
        )?;
        out.set_item("equations", equations)?;
        out.set_item("reactions", reactions)?;
        out.set_item("bindings", bindings)?;
        out.set_item("sympy_preamble", printer.preamble())?;
        Ok(out)
    }

    /// Simulate: `(names, columns as NumPy arrays, stop or None, stats)`; the solve runs
    /// without the GIL.
    fn simulate<'py>(&self, py: Python<'py>, options: RunOptions) -> PyResult<Bound<'py, PyDict>> {
        let settings = options.settings()?;
        let model = self.inner.clone();
        let run = py.detach(move || model.simulate(&settings)).map_err(model_error)?;
        trajectory(py, run)
    }

    /// Derive once (in `form`: auto, explicit or mass-matrix) for many runs; the first run
    /// compiles, the next ones rebind the parameters and the initial state.
    #[pyo3(signature = (form = None))]
    fn compile(&self, py: Python<'_>, form: Option<String>) -> PyResult<PyCompiled> {
        let form: Form = match form {
            Some(f) => f.parse().map_err(PyValueError::new_err)?,
            None => Form::Auto,
        };
        let model = self.inner.clone();
        let inner = py.detach(move || model.compile_form(form)).map_err(model_error)?;
        Ok(PyCompiled { inner })
    }

    /// The mean time of `n` runs of the Rust library's `simulate` alone (no Python objects):
    /// the baseline of the overhead bench (crates/motus-python/bench/overhead.py).
    fn _simulate_seconds(&self, py: Python<'_>, options: RunOptions, n: usize) -> PyResult<f64> {
        let settings = options.settings()?;
        let model = self.inner.clone();
        py.detach(move || {
            let start = std::time::Instant::now();
            for _ in 0..n {
                model.simulate(&settings)?;
            }
            Ok(start.elapsed().as_secs_f64() / n.max(1) as f64)
        })
        .map_err(model_error)
    }

    /// The analysis as the JSON text of `motus analyze --format json`.
    fn analyze_json(&self, py: Python<'_>) -> PyResult<String> {
        let model = self.inner.clone();
        let analysis = py.detach(move || model.analyze()).map_err(model_error)?;
        serde_json::to_string_pretty(&analysis).map_err(|e| ModelError::new_err(e.to_string()))
    }

    /// The right-hand side at the settings' parameter values.
    fn rhs(&self, options: RunOptions) -> PyResult<PyRhs> {
        let settings = options.settings()?;
        self.inner.rhs(&settings).map(|rhs| PyRhs { rhs }).map_err(model_error)
    }
}

/// A run as Python data: `stop`, `stats`, `drift`, the columns as NumPy arrays and the
/// `crossings`.
fn trajectory(py: Python<'_>, run: motus::Trajectory) -> PyResult<Bound<'_, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("crossings", crossings(py, &run)?)?;
    let stop = run.stop.as_ref().map(|s| (s.condition.clone(), s.index, s.t));
    out.set_item("stop", stop)?;
    let stats = PyDict::new(py);
    stats.set_item("accepted", run.stats.accepted)?;
    stats.set_item("rejected", run.stats.rejected)?;
    stats.set_item("rhs_evaluations", run.stats.rhs_evaluations)?;
    stats.set_item("jacobian_evaluations", run.stats.jacobian_evaluations)?;
    out.set_item("stats", stats)?;
    out.set_item("drift", run.drift)?;
    let columns = PyList::empty(py);
    for (name, values) in run.into_columns() {
        columns.append((name, PyArray1::from_vec(py, values)))?;
    }
    out.set_item("columns", columns)?;
    Ok(out)
}

/// The crossings of the recorded conditions (`record_when`), in time order: `condition` (the
/// texts), `index` (among the run's recorded conditions) and the rows at the crossings as
/// columns named as the trajectory's (`t` first), as NumPy arrays.
fn crossings<'py>(py: Python<'py>, run: &motus::Trajectory) -> PyResult<Bound<'py, PyDict>> {
    let found = run.crossings();
    let out = PyDict::new(py);
    out.set_item("condition", found.iter().map(|c| c.condition.as_str()).collect::<Vec<_>>())?;
    let index: Vec<i64> = found.iter().map(|c| c.index as i64).collect();
    out.set_item("index", PyArray1::from_vec(py, index))?;
    let columns = PyList::empty(py);
    for (j, name) in run.names().iter().enumerate() {
        let values: Vec<f64> = found.iter().map(|c| c.values[j]).collect();
        columns.append((name, PyArray1::from_vec(py, values)))?;
    }
    out.set_item("columns", columns)?;
    Ok(out)
}

/// A model derived once (`motus::Compiled`): its runs and right-hand sides reuse the compiled
/// tapes and native code.
#[pyclass(module = "motus._motus", name = "Compiled", frozen)]
struct PyCompiled {
    inner: motus::Compiled,
}

#[pymethods]
impl PyCompiled {
    /// As `Model.simulate`, without deriving or compiling again (the form is this one's).
    fn simulate<'py>(&self, py: Python<'py>, options: RunOptions) -> PyResult<Bound<'py, PyDict>> {
        let settings = options.settings()?;
        let run = py.detach(|| self.inner.simulate(&settings)).map_err(model_error)?;
        trajectory(py, run)
    }

    /// The right-hand side at the settings' values, from the compiled systems.
    fn rhs(&self, options: RunOptions) -> PyResult<PyRhs> {
        let settings = options.settings()?;
        self.inner.rhs(&settings).map(|rhs| PyRhs { rhs }).map_err(model_error)
    }

    /// Whether the equations are in the mass-matrix form.
    #[getter]
    fn is_mass_matrix(&self) -> bool {
        self.inner.is_mass_matrix()
    }

    /// How many times the equations were compiled (`motus::Compiled::compilations`).
    #[getter]
    fn compilations(&self) -> usize {
        self.inner.compilations()
    }

    /// The mean time of `n` runs of `Compiled::simulate` in Rust alone (no Python objects):
    /// the baseline of the overhead bench (crates/motus-python/bench/overhead.py).
    fn _simulate_seconds(&self, py: Python<'_>, options: RunOptions, n: usize) -> PyResult<f64> {
        let settings = options.settings()?;
        py.detach(|| {
            let start = std::time::Instant::now();
            for _ in 0..n {
                std::hint::black_box(self.inner.simulate(std::hint::black_box(&settings))?);
            }
            Ok(start.elapsed().as_secs_f64() / n.max(1) as f64)
        })
        .map_err(model_error)
    }

    /// The mean time of `n` calls of `Rhs::eval` in Rust alone at `(t, y)`: the baseline of
    /// the overhead of `rhs(t, y)` from Python.
    fn _rhs_seconds(&self, options: RunOptions, t: f64, y: Vec<f64>, n: usize) -> PyResult<f64> {
        let settings = options.settings()?;
        let rhs = self.inner.rhs(&settings).map_err(model_error)?;
        let mut dy = vec![0.0; y.len()];
        let start = std::time::Instant::now();
        for _ in 0..n {
            rhs.eval(std::hint::black_box(t), std::hint::black_box(&y), &mut dy).map_err(model_error)?;
            std::hint::black_box(&dy);
        }
        Ok(start.elapsed().as_secs_f64() / n.max(1) as f64)
    }
}

/// `f(t, y)` for SciPy's `solve_ivp`: NumPy in, NumPy out.
#[pyclass(module = "motus._motus", name = "Rhs", unsendable)]
struct PyRhs {
    rhs: motus::Rhs,
}

#[pymethods]
impl PyRhs {
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let y = y.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        let mut dy = vec![0.0; y.len()];
        self.rhs.eval(t, y, &mut dy).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyArray1::from_vec(py, dy))
    }

    /// The state names, in the order of `y`.
    #[getter]
    fn states(&self) -> Vec<String> {
        self.rhs.states()
    }

    /// The initial state (NumPy array).
    #[getter]
    fn y0<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.rhs.y0())
    }

    #[getter]
    fn t0(&self) -> f64 {
        self.rhs.t0()
    }

    #[getter]
    fn t_end(&self) -> f64 {
        self.rhs.t_end()
    }
}

#[pymodule]
fn _motus(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ModelError", m.py().get_type::<ModelError>())?;
    m.add_class::<PyModel>()?;
    m.add_class::<PyRhs>()?;
    m.add_class::<PyCompiled>()?;
    m.add_class::<sweep::PyPlan>()?;
    m.add_function(wrap_pyfunction!(sweep::plan, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(from_toml, m)?)?;
    Ok(())
}
