"""motus from Python: load a model, derive its equations of motion (text, LaTeX, SymPy),
simulate it into NumPy arrays, analyse it, and hand its right-hand side to SciPy.

    >>> import motus
    >>> m = motus.load("examples/pendulum-cylindrical.toml")
    >>> m.derive()[0].rhs.text
    '-g*sin(phi)/l'
    >>> r = m.simulate(t_end=10, set={"phi": 2.5})
    >>> r["phi"][:3]

The native half is ``motus._motus`` (Rust, PyO3); this module adds the Python objects. SymPy
and pandas are imported only when ``to_sympy()`` / ``to_pandas()`` are called.
"""

from __future__ import annotations

import json as _json

from . import _motus
from ._motus import ModelError

__all__ = [
    "ModelError", "Model", "Compiled", "Expression", "Equation", "Equations", "Result", "Crossings", "Sweep", "load",
    "from_toml", "sweep",
]

_RUN_KEYS = (
    "t0",
    "t_end",
    "dt",
    "rtol",
    "atol",
    "method",
    "max_steps",
    "max_step",
    "stop_when",
    "record_when",
    "set",
    "form",
    "native",
)


def _options(kwargs):
    unknown = set(kwargs) - set(_RUN_KEYS)
    if unknown:
        raise TypeError(f"unknown setting(s): {', '.join(sorted(unknown))}; expected {', '.join(_RUN_KEYS)}")
    options = {k: kwargs.get(k) for k in _RUN_KEYS}
    for key in ("stop_when", "record_when"):
        if isinstance(options[key], str):
            options[key] = [options[key]]
    if options["set"] is not None:
        options["set"] = [(str(k), float(v)) for k, v in dict(options["set"]).items()]
    return options


class _SympyNames:
    """The SymPy objects bound to the variables of the printer's source (one model)."""

    def __init__(self, bindings):
        self.bindings = list(bindings)
        self._namespace = None

    def namespace(self):
        if self._namespace is None:
            import sympy

            ns = {}
            time = [b for b in self.bindings if b[2] == "time"]
            t = sympy.Symbol(time[0][1]) if time else None
            for ident, name, kind in self.bindings:
                if kind == "function":
                    ns[ident] = sympy.Function(name)(t)
                else:
                    ns[ident] = sympy.Symbol(name)
            self._namespace = ns
        return self._namespace


class Expression:
    """One expression: ``.text`` (motus's syntax), ``.latex``, ``.sympy_source`` and
    ``.to_sympy()`` (coordinates as ``Function('phi')(t)``, rates as derivatives)."""

    def __init__(self, parts, names):
        self.text = parts["text"]
        self.latex = parts["latex"]
        self.sympy_source = parts["sympy"]
        self._names = names

    def to_sympy(self):
        """The expression in SymPy: the printer's source parsed by ``sympy.parse_expr``."""
        import sympy
        from sympy.parsing.sympy_parser import parse_expr

        return parse_expr(self.sympy_source, local_dict=dict(self._names.namespace()), global_dict=_sympy_globals(sympy))

    def __str__(self):
        return self.text

    def __repr__(self):
        return f"Expression({self.text!r})"

    def _repr_latex_(self):
        return f"${self.latex}$"


def _sympy_globals(sympy):
    # the names the printer's source uses, and nothing else (no builtins)
    names = [
        "Abs", "Derivative", "Function", "Integer", "Rational", "Symbol", "acos", "asin", "atan",
        "atan2", "cos", "cosh", "exp", "log", "nan", "pi", "sign", "sin", "sinh", "sqrt", "tan", "tanh",
    ]
    return {"__builtins__": {}, **{n: getattr(sympy, n) for n in names}}


class Equation:
    """``lhs = rhs``: an acceleration ``q''`` or a reaction, and its expression."""

    def __init__(self, d, names, kind):
        self.kind = kind
        self.name = d.get("coordinate") or d.get("name")
        self.lhs = Expression(d["lhs"], names)
        self.rhs = Expression(d["rhs"], names)

    def to_sympy(self):
        import sympy

        return sympy.Eq(self.lhs.to_sympy(), self.rhs.to_sympy())

    def __repr__(self):
        return f"Equation({self.lhs.text} = {self.rhs.text})"

    def _repr_latex_(self):
        return f"${self.lhs.latex} = {self.rhs.latex}$"


class Equations:
    """The derived equations: iterate (or index) the accelerations; ``.reactions``;
    ``_repr_latex_`` renders them all in Jupyter."""

    def __init__(self, d):
        names = _SympyNames(d["bindings"])
        self.model = d["model"]
        self.free_coordinates = list(d["free_coordinates"])
        self.accelerations = [Equation(e, names, "acceleration") for e in d["equations"]]
        self.reactions = [Equation(r, names, "reaction") for r in d["reactions"]]
        self.sympy_preamble = d["sympy_preamble"]

    def __iter__(self):
        return iter(self.accelerations)

    def __len__(self):
        return len(self.accelerations)

    def __getitem__(self, i):
        return self.accelerations[i]

    def __repr__(self):
        rows = [f"  {e.lhs.text} = {e.rhs.text}" for e in self.accelerations + self.reactions]
        return f"Equations of {self.model}:\n" + "\n".join(rows)

    def _repr_latex_(self):
        rows = [f"{e.lhs.latex} &= {e.rhs.latex}" for e in self.accelerations + self.reactions]
        return "$$\\begin{aligned}" + " \\\\ ".join(rows) + "\\end{aligned}$$"


class _Columns:
    """NumPy arrays by column name (``x.t``, ``x["phi"]``), in the order of ``x.names``: what a
    run (:class:`Result`) and its crossings (:class:`Crossings`) share. A subclass puts its own
    leading columns of ``to_pandas`` in ``_leading_columns``."""

    def __init__(self, d):
        self.names = [n for n, _ in d["columns"]]
        self._columns = dict(d["columns"])

    @property
    def t(self):
        return self._columns["t"]

    def __getitem__(self, name):
        try:
            return self._columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; the columns are {', '.join(self.names)}") from None

    def __contains__(self, name):
        return name in self._columns

    def __len__(self):
        return len(self.t)

    def _leading_columns(self):
        return {}

    def to_pandas(self):
        """The columns as a pandas DataFrame (pandas must be installed)."""
        import pandas

        return pandas.DataFrame({**self._leading_columns(), **{n: self._columns[n] for n in self.names}})


class Crossings(_Columns):
    """The crossings of a run's recorded conditions (``record_when``), in time order: NumPy
    arrays by column name as the run's (``c.t``, ``c["phi"]``), ``c.index`` (each crossing's
    condition among the recorded ones), ``c.condition`` (its text), ``c.to_pandas()`` (the
    columns of ``motus simulate --crossings``: ``condition``, then the run's)."""

    def __init__(self, d):
        super().__init__(d)
        self.index = d["index"]
        self.condition = list(d["condition"])

    def _leading_columns(self):
        return {"condition": self.condition}

    def __repr__(self):
        return f"Crossings({len(self)} of {sorted(set(self.condition))})"


class Result(_Columns):
    """A simulated run: NumPy arrays by column name (``r["phi"]``, ``r["phi'"]``, ``r.t``),
    ``r.stop`` (``(condition, index, t)`` or ``None``), ``r.stats``, ``r.crossings`` (the
    recorded conditions' crossings, :class:`Crossings`), ``r.to_pandas()``."""

    def __init__(self, d):
        super().__init__(d)
        self.crossings = Crossings(d["crossings"])
        self.stop = d["stop"]
        self.stats = d["stats"]
        self.drift = d["drift"]

    def __repr__(self):
        stop = f", stopped by {self.stop[0]!r} at t = {self.stop[2]:.6g}" if self.stop else ""
        return f"Result({len(self)} rows, columns {self.names}{stop})"


class Model:
    """A model (see docs/model-format.md). Picklable (by its TOML text), so it can be sent to
    Dask workers."""

    def __init__(self, native, text, file_name):
        self._native = native
        self._text = text
        self._file_name = file_name

    def __reduce__(self):
        return (from_toml, (self._text, self._file_name))

    @property
    def name(self):
        return self._native.name

    @property
    def parameters(self):
        return dict(self._native.parameters)

    @property
    def free_coordinates(self):
        return list(self._native.free_coordinates)

    def derive(self):
        """The explicit equations of motion (``q'' = …``) and the reactions."""
        return Equations(self._native.derive())

    def simulate(self, **settings):
        """Solve: ``t_end``, ``t0``, ``dt``, ``rtol``, ``atol``, ``method``, ``max_steps``,
        ``max_step``, ``stop_when`` (a condition or a list), ``record_when`` (a condition or a list
        whose every crossing is recorded in ``Result.crossings``), ``set`` (a dict of parameter or
        initial values, ``"x'"`` for a rate), ``form``, ``native``; unset ones come from the
        model's ``[simulate]``, then motus's defaults."""
        return Result(self._native.simulate(_options(settings)))

    def compile(self, form=None):
        """Derive the equations once (``form``: ``"auto"``, ``"explicit"`` or ``"mass-matrix"``)
        for many runs: a :class:`Compiled` whose ``simulate`` and ``rhs`` neither derive nor
        compile again (the first run compiles; the next ones rebind the parameters and the
        initial state)."""
        return Compiled(self._native.compile(form), self, form)

    def analyze(self):
        """The analysis of ``motus analyze --format json``, as dicts and lists."""
        return _json.loads(self._native.analyze_json())

    def rhs(self, **settings):
        """``f(t, y)`` for ``scipy.integrate.solve_ivp`` with the parameters bound (``set=``
        overrides them); ``.y0``, ``.t0``, ``.t_end`` and ``.states`` describe the run."""
        return self._native.rhs(_options(settings))

    def __repr__(self):
        return f"motus.Model({self.name!r})"


def _compiled(text, file_name, form):
    return from_toml(text, file_name).compile(form)


class Compiled:
    """A model derived once (``Model.compile()``), to simulate many times: ``simulate`` and
    ``rhs`` take the settings of ``Model.simulate`` (its form is fixed). Picklable (compiled
    again where it is unpickled)."""

    def __init__(self, native, model, form=None):
        self._native = native
        self.model = model
        self._form = form

    def __reduce__(self):
        return (_compiled, (self.model._text, self.model._file_name, self._form))

    @property
    def is_mass_matrix(self):
        """Whether the equations are in the mass-matrix form ``M q'' = f``."""
        return self._native.is_mass_matrix

    @property
    def compilations(self):
        """How many times the equations were compiled to tapes (and native code) so far."""
        return self._native.compilations

    def simulate(self, **settings):
        """As ``Model.simulate``, without deriving or compiling again."""
        return Result(self._native.simulate(_options(settings)))

    def rhs(self, **settings):
        """As ``Model.rhs``, from the compiled equations."""
        return self._native.rhs(_options(settings))

    def __repr__(self):
        form = "mass-matrix" if self.is_mass_matrix else "explicit"
        return f"motus.Compiled({self.model.name!r}, {form})"


def load(path):
    """Read the model file at ``path``."""
    path = str(path)
    native = _motus.load(path)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    return Model(native, text, path)


def from_toml(text, name="<model>"):
    """Read a model from its TOML text (``name`` names it in diagnostics)."""
    return Model(_motus.from_toml(text, name), text, name)


# ---- sweeps --------------------------------------------------------------------------------


class Sweep:
    """The rows of a sweep, one per run in run order: ``.rows`` (dicts with ``run``, the swept
    names, ``stop``, ``t``, ``final_STATE``, ``NAME_min``/``NAME_max`` per output, ``steps``,
    ``error``), ``.columns()`` as NumPy arrays, ``.to_pandas()``."""

    def __init__(self, names, states, outputs, rows):
        self.names = list(names)
        self.states = list(states)
        self.outputs = list(outputs)
        self.rows = [self._row(r) for r in rows]

    def _row(self, r):
        run, values, stop, t, state, lo, hi, steps, error = r
        d = {"run": run}
        d.update(zip(self.names, values))
        d["stop"] = stop if error is None else "failed"
        d["t"] = t
        for i, s in enumerate(self.states):
            d[f"final_{s}"] = state[i] if state else None
        for i, o in enumerate(self.outputs):
            d[f"{o}_min"] = lo[i] if lo else None
            d[f"{o}_max"] = hi[i] if hi else None
        d["steps"] = steps
        d["error"] = error
        return d

    def __len__(self):
        return len(self.rows)

    def columns(self):
        import numpy

        keys = list(self.rows[0]) if self.rows else []
        return {k: numpy.array([r[k] for r in self.rows]) for k in keys}

    def to_pandas(self):
        import pandas

        return pandas.DataFrame(self.rows)

    def __repr__(self):
        return f"Sweep({len(self.rows)} runs over {', '.join(self.names)})"


def _axes(grid, random):
    grid_axes = [(str(name), [float(v) for v in values]) for name, values in dict(grid or {}).items()]
    random_axes = [(str(name), float(lo), float(hi), int(n)) for name, (lo, hi, n) in dict(random or {}).items()]
    return grid_axes, random_axes


def _run_batch(model, options, grid_axes, random_axes, seed, start, stop):
    """One Dask task: the plan rebuilt on the worker (the model travels as its TOML text), the
    runs ``start..stop`` on one thread."""
    plan = _motus.plan(model._native, options, grid_axes, random_axes, seed)
    return plan.run_range(start, stop, 1)


def sweep(model, grid, random=None, seed=None, client=None, jobs=None, batch_size=None, **settings):
    """Simulate every combination of ``grid`` (``{name: values}``) and of the ``random`` draws
    (``{name: (low, high, count)}``, uniform in ``[low, high)``, ``seed`` as ``motus sweep
    --seed``; all random axes have one count and are drawn together), each run with
    ``settings`` (as ``simulate``'s). Without ``client`` the runs use ``jobs`` threads (all
    cores by default); with a ``dask.distributed`` client they go to its workers in batches of
    ``batch_size`` consecutive runs (default: four batches per worker). The rows are the same,
    in the same order, either way."""
    import os

    options = _options(settings)
    grid_axes, random_axes = _axes(grid, random)
    seed = 0 if seed is None else int(seed)
    plan = _motus.plan(model._native, options, grid_axes, random_axes, seed)
    n = len(plan)
    if client is None:
        rows = plan.run_range(0, n, int(jobs or os.cpu_count() or 1))
    else:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        size = int(batch_size or max(1, -(-n // (4 * workers))))
        starts = list(range(0, n, size))
        futures = [
            client.submit(_run_batch, model, options, grid_axes, random_axes, seed, a, min(a + size, n), pure=False)
            for a in starts
        ]
        rows = [row for part in client.gather(futures) for row in part]
    return Sweep(plan.names, plan.states, plan.outputs, rows)
