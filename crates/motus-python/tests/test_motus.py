"""The Python package against the command line (issue 14 item 3): derive, simulate and analyze
of every bundled example equal to the `motus` binary's JSON; `to_sympy()` equal to the text
(numerically, at random points); `solve_ivp` on `m.rhs()` matching `m.simulate`; errors with
their location; hostile names.

The binary is $MOTUS_BIN, else target/debug/motus of the workspace: missing, the tests fail.
"""

import json
import keyword
import os
import pathlib
import random
import re
import subprocess

import numpy as np
import pytest
import sympy

import motus

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))


@pytest.fixture(scope="session")
def motus_bin():
    path = pathlib.Path(os.environ.get("MOTUS_BIN", ROOT / "target" / "debug" / "motus"))
    assert path.is_file(), f"the motus binary is missing at {path}: build it (cargo build) or set MOTUS_BIN"
    return str(path)


def cli(motus_bin, *args):
    done = subprocess.run([motus_bin, *map(str, args)], capture_output=True, text=True, cwd=ROOT, timeout=600)
    return done.returncode, done.stdout, done.stderr


def test_examples_are_bundled():
    assert len(EXAMPLES) >= 30, EXAMPLES


# ---- derive ----------------------------------------------------------------------------------


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_derive_equals_cli_json(motus_bin, path):
    code, out, err = cli(motus_bin, "derive", "--form", "explicit", "--format", "json", path)
    if code != 0:
        # a model the command line cannot derive fails the same way from Python
        with pytest.raises(motus.ModelError) as raised:
            motus.load(path).derive()
        assert str(raised.value).strip() == err.strip()
        return
    expected = json.loads(out)
    eqs = motus.load(path).derive()
    assert eqs.free_coordinates == expected["free_coordinates"]
    assert [(e.name, e.lhs.text, e.rhs.text) for e in eqs] == [
        (e["coordinate"], e["lhs"], e["rhs"]) for e in expected["equations"]
    ]
    assert [(r.name, r.rhs.text) for r in eqs.reactions] == [(r["name"], r["expr"]) for r in expected["reactions"]]


# ---- to_sympy: the printer's source against the text, at random points ---------------------

_TEXT_FUNCTIONS = {
    "sin": sympy.sin, "cos": sympy.cos, "tan": sympy.tan, "asin": sympy.asin, "acos": sympy.acos,
    "atan": sympy.atan, "atan2": sympy.atan2, "sinh": sympy.sinh, "cosh": sympy.cosh,
    "tanh": sympy.tanh, "exp": sympy.exp, "log": sympy.log, "abs": sympy.Abs, "sign": sympy.sign,
    "sqrt": sympy.sqrt, "pi": sympy.pi,
}


def text_to_sympy(text, symbols):
    """motus's text syntax read by SymPy directly (not through motus's printer): `x''` is the
    symbol `x__d2`, `x'` is `x__d1`, `^` is `**`."""
    from sympy.parsing.sympy_parser import parse_expr, standard_transformations

    src = re.sub(r"([A-Za-z_][A-Za-z0-9_]*)''", r"\1__d2", text)
    src = re.sub(r"([A-Za-z_][A-Za-z0-9_]*)'", r"\1__d1", src).replace("^", "**")
    names = set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", src)) - set(_TEXT_FUNCTIONS)
    local = {n: symbols.setdefault(n, sympy.Symbol(n)) for n in names}
    for n in [n for n in names if keyword.iskeyword(n)]:  # a parameter `lambda`
        src = re.sub(rf"\b{n}\b", f"kw__{n}", src)
        local[f"kw__{n}"] = local.pop(n)
    local.update(_TEXT_FUNCTIONS)
    return parse_expr(src, local_dict=local, transformations=standard_transformations)


def flatten_functions(e, symbols):
    """`Derivative(f(t), (t, k))` as the symbol `f__dk`, `f(t)` as `f`."""
    repl = {}
    for d in e.atoms(sympy.Derivative):
        f = d.expr.func.__name__
        repl[d] = symbols.setdefault(f"{f}__d{d.derivative_count}", sympy.Symbol(f"{f}__d{d.derivative_count}"))
    e = e.xreplace(repl)
    repl = {}
    for f in e.atoms(sympy.core.function.AppliedUndef):
        repl[f] = symbols.setdefault(f.func.__name__, sympy.Symbol(f.func.__name__))
    return e.xreplace(repl)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_to_sympy_equals_text(path):
    try:
        eqs = motus.load(path).derive()
    except motus.ModelError as e:
        # not derivable: test_derive_equals_cli_json checks that the command line fails alike
        assert ":" in str(e)
        return
    rng = random.Random(20261221)
    compared = 0
    for eq in list(eqs) + eqs.reactions:
        for ex in (eq.lhs, eq.rhs):
            symbols = {}
            a = flatten_functions(ex.to_sympy(), symbols)
            b = text_to_sympy(ex.text, symbols)
            free = sorted(a.free_symbols | b.free_symbols, key=str)
            fa, fb = sympy.lambdify(free, a, "mpmath"), sympy.lambdify(free, b, "mpmath")
            points = 0
            for _ in range(200):
                if points == 5:
                    break
                # values in (0.2, 1.5): inside the domains of sqrt, log, asin of the examples
                xs = [rng.uniform(0.2, 1.5) for _ in free]
                try:
                    va, vb = complex(fa(*xs)), complex(fb(*xs))
                except (ZeroDivisionError, ValueError):
                    continue
                assert abs(va - vb) <= 1e-9 * max(1.0, abs(va)), (ex.text, ex.sympy_source, xs, va, vb)
                points += 1
            assert points == 5, f"{ex.text}: fewer than 5 points evaluated"
            compared += 1
    assert compared == 2 * (len(eqs) + len(eqs.reactions))


def test_to_sympy_coordinates_are_functions_of_t():
    eqs = motus.load(ROOT / "examples" / "pendulum-cylindrical.toml").derive()
    t = sympy.Symbol("t")
    phi = sympy.Function("phi")(t)
    g, l = sympy.symbols("g l")
    (eq,) = list(eqs)
    assert eq.lhs.to_sympy() == sympy.Derivative(phi, (t, 2))
    assert sympy.simplify(eq.rhs.to_sympy() - (-g * sympy.sin(phi) / l)) == 0
    assert eq.to_sympy() == sympy.Eq(phi.diff(t, 2), -g * sympy.sin(phi) / l)
    assert "\\ddot{\\phi}" in eqs._repr_latex_()
    assert eq._repr_latex_().startswith("$")


def test_cli_sympy_format_is_the_same_printer(motus_bin):
    path = ROOT / "examples" / "pendulum-cylindrical.toml"
    code, out, err = cli(motus_bin, "derive", "--format", "sympy", "--form", "explicit", path)
    assert code == 0, err
    ns = {}
    exec(compile(out, "derive.py", "exec"), ns)  # the script the command line prints
    eq = motus.load(path).derive()[0]
    assert ns["accelerations"][0] == sympy.Eq(eq.lhs.to_sympy(), eq.rhs.to_sympy())
    assert eq.rhs.sympy_source in out
    assert set(ns["reactions"]) == {r.name for r in motus.load(path).derive().reactions}


def test_hostile_names_stay_names(tmp_path):
    # names that are Python keywords or names of the printer's own source: still just names
    m = motus.from_toml(
        """
name = "hostile"
[parameters]
m = 1.5
lambda = 2.0
Integer = 3.0
Symbol = 5.0
[coordinates]
system = "cartesian"
fixed = { y = "0", z = "0" }
[forces]
spring = "-(lambda*Integer + Symbol)*x*i"
[initial]
x = 1.0
"""
    )
    (eq,) = list(m.derive())
    assert "lambda" not in eq.rhs.sympy_source.replace("_motus_", "")
    e = eq.rhs.to_sympy()
    names = {s.name for s in e.free_symbols}
    assert {"lambda", "Integer", "Symbol"} <= names
    x = sympy.Function("x")(sympy.Symbol("t"))
    lam, integer, m0, mass = (sympy.Symbol(n) for n in ("lambda", "Integer", "Symbol", "m"))
    assert sympy.simplify(e - (-(lam * integer + m0) * x / mass)) == 0


# ---- simulate ------------------------------------------------------------------------------


def cli_run(motus_bin, path, tmp_path, *flags):
    out = tmp_path / "run.json"
    code, _, err = cli(motus_bin, "simulate", path, "--out", out, *flags)
    if code != 0:
        return None, err
    doc = json.loads(out.read_text())
    return doc, err


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_simulate_equals_cli_json(motus_bin, path, tmp_path):
    doc, err = cli_run(motus_bin, path, tmp_path)
    if doc is None:
        with pytest.raises(motus.ModelError) as raised:
            motus.load(path).simulate()
        assert str(raised.value).strip() in err
        return
    r = motus.load(path).simulate()
    header = doc.get("header", doc)
    assert r.names == header["columns"]
    rows = np.array(doc["rows"], dtype=float).reshape(-1, len(r.names))
    for j, name in enumerate(r.names):
        assert np.array_equal(r[name], rows[:, j], equal_nan=True), name
    if doc["stop"] is None:
        assert r.stop is None
    else:
        assert (r.stop[0], r.stop[2]) == (doc["stop"]["condition"], doc["stop"]["t"])
    assert r.stats["accepted"] == doc["stats"]["steps"]
    assert r.stats["rhs_evaluations"] == doc["stats"]["rhs_evaluations"]


def test_simulate_settings_and_pandas():
    m = motus.load(ROOT / "examples" / "pendulum-cylindrical.toml")
    r = m.simulate(t_end=2, dt=0.5, set={"phi": 2.5}, rtol=1e-9)
    assert list(r.t) == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert r["phi"][0] == 2.5
    df = r.to_pandas()
    assert list(df.columns) == r.names and len(df) == 5
    assert np.array_equal(df["phi'"].to_numpy(), r["phi'"])


def test_stop_when():
    m = motus.load(ROOT / "examples" / "pendulum-cylindrical.toml")
    r = m.simulate(t_end=10, set={"phi": 1.0}, stop_when="phi < 0")
    condition, index, t_stop = r.stop
    assert (condition, index) == ("phi < 0", 0)
    assert r.t[-1] == t_stop and 0 < t_stop < 10


# ---- analyze -------------------------------------------------------------------------------


# `motus analyze` and `Model::analyze` choose the same form (motus::analysis::choose_form); a model
# they do not analyse ([constraints]) is a normal answer in both, the same "not analysed" document,
# and one the CLI refuses (non-zero exit) is a ModelError with the same diagnostic. Every bundled
# example is compared: a model added to examples/ on which they disagree fails here.
@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_analyze_equals_cli_json(motus_bin, path):
    code, out, err = cli(motus_bin, "analyze", "--format", "json", path)
    if code != 0:
        with pytest.raises(motus.ModelError) as raised:
            motus.load(path).analyze()
        assert str(raised.value).strip() in err
        return
    assert motus.load(path).analyze() == json.loads(out)


# ---- rhs with SciPy ------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["pendulum-cylindrical", "damped-oscillator", "double-pendulum", "triple-pendulum"])
def test_solve_ivp_matches_simulate(name):
    from scipy.integrate import solve_ivp

    m = motus.load(ROOT / "examples" / f"{name}.toml")
    f = m.rhs(t_end=2.0)
    assert len(f.y0) == len(f.states) == 2 * len(m.free_coordinates)
    t_eval = np.linspace(f.t0, 2.0, 11)
    sol = solve_ivp(f, (f.t0, 2.0), f.y0, method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t_eval)
    assert sol.success
    r = m.simulate(t_end=2.0, dt=0.2, rtol=1e-12, atol=1e-12)
    assert np.allclose(r.t, t_eval, rtol=0, atol=1e-12)
    for i, s in enumerate(f.states):
        assert np.max(np.abs(sol.y[i] - r[s])) < 1e-8, s


def test_rhs_set_overrides_parameters():
    m = motus.load(ROOT / "examples" / "pendulum-cylindrical.toml")
    g, l = m.parameters["g"], m.parameters["l"]
    y = np.array([0.7, 0.3])
    assert np.allclose(m.rhs()(0.0, y), [0.3, -g / l * np.sin(0.7)], rtol=1e-15)  # (6.67b)
    assert np.allclose(m.rhs(set={"l": 2 * l})(0.0, y), [0.3, -g / (2 * l) * np.sin(0.7)], rtol=1e-15)
    with pytest.raises(ValueError):
        m.rhs()(0.0, np.array([1.0, 2.0, 3.0]))


# ---- errors --------------------------------------------------------------------------------


def test_model_error_carries_location():
    text = '''name = "bad"
[parameters]
m = 1.0
[coordinates]
system = "cartesian"
[forces]
weight = "-m*g*j +"
'''
    with pytest.raises(motus.ModelError) as raised:
        motus.from_toml(text, "bad.toml")
    assert issubclass(motus.ModelError, Exception)
    assert re.search(r"bad\.toml:7:\d+", str(raised.value)), str(raised.value)


def test_settings_error_is_model_error():
    m = motus.load(ROOT / "examples" / "pendulum-cylindrical.toml")
    with pytest.raises(motus.ModelError, match="nosuch"):
        m.simulate(set={"nosuch": 1.0})
    with pytest.raises(motus.ModelError):
        m.simulate(t_end=-1.0)


def test_load_missing_file():
    with pytest.raises(motus.ModelError):
        motus.load(ROOT / "examples" / "no-such-model.toml")


def test_a_refused_analysis_is_an_answer_in_both(motus_bin):
    """bead-hoop-implicit has [constraints]: exit 0 and a "not analysed" note from the CLI, the same
    document (not an exception) from the library."""
    path = ROOT / "examples" / "bead-hoop-implicit.toml"
    code, out, err = cli(motus_bin, "analyze", "--format", "json", path)
    assert code == 0, err
    answer = motus.load(path).analyze()
    assert answer["equilibria"] == [] and answer["notes"][0].startswith("not analysed: ")
    assert "[constraints]" in answer["notes"][0]
    assert answer == json.loads(out)
