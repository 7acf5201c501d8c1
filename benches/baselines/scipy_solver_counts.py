"""SciPy's step and evaluation counts for the problems of `solver_statistics` (tests/simulate.rs),
recorded in tests/data/oracles/scipy_dop853_counts.json for that test to compare with.

Each case is the test's: a bundled model, the same parameter and initial-value overrides, the
same t_end, output step, rtol = 1e-10, atol and max_step, and the same stop condition. The
right-hand side is the one motus derives (`motus derive FILE --format json`, its text turned
into a Python expression evaluated with `math`), in motus's state order [q1, q1', q2, ...],
so that both solvers integrate the same function and differ only in the stepper.

Per case, from `scipy.integrate.DOP853` stepped by hand (no dense output, a stop condition
checked at the end of each accepted step, as the crossings of these problems are monotone):

    accepted  the number of `step()` calls
    rejected  (nfev - 2) / 12 - accepted: SciPy's DOP853 costs f(t0, y0), one evaluation in
              `select_initial_step`, and 12 per attempt, accepted or rejected (`rk_step`: 11
              stages after the first and f(t + h, y_new)), and nothing else without dense output
    nfev_solve_ivp  `sol.nfev` of `solve_ivp(..., method="DOP853", t_eval=grid, events=stop)`,
              what a SciPy user pays for the same output: 3 more per step with a grid time in
              (t, t + h] (`_dense_output_impl`), and per step where the stop fires.

Run (from the repository root, after `cargo build`):
    python3 benches/baselines/scipy_solver_counts.py [--motus target/debug/motus] [--out FILE]
Needs NumPy and SciPy (`python3 -m venv /tmp/venv && /tmp/venv/bin/pip install scipy numpy`),
Python 3.11.
"""
import argparse
import json
import math
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import scipy
from scipy.integrate import DOP853, solve_ivp

ROOT = Path(__file__).resolve().parents[2]
RTOL = 1e-10


def case(label, model, t_end, dt, atol, max_step=None, stop=None, **overrides):
    return dict(label=label, model=model, t_end=t_end, dt=dt, atol=atol, max_step=max_step,
                stop=stop, overrides=overrides)


def slider_spring(label, omega):
    t_end = 10.0 if omega < 10.0 else 2.0 if omega == 10.0 else 1.0
    return case(label, "slider-spring.toml", t_end, t_end / 200.0, 1e-12, omega=omega)


def damped(label, c, max_step=None):
    return case(label, "damped-oscillator.toml", 10.0, 0.05, 1e-22, max_step, F0=0.0, c=c)


def earth(label, omega, t_end):
    zero = {k: 0.0 for k in ["Q", "R", "S", "x", "y", "z", "x'", "y'", "z'"]}
    return case(label, "earth-relative.toml", t_end, t_end / 200.0, 1e-30, Omega=omega, **zero)


# The cases of `solver_statistics`, in its order and with its labels (keep them in step).
CASES = [
    case("falling-stokes (6.34)", "falling-stokes.toml", 5.0, 0.025, 1e-12),
    case("projectile-stokes (6.37), to impact", "projectile-stokes.toml", 10.0, 0.05, 1e-12,
         stop=("y", "<")),
    case("charged-particle (6.75i)", "charged-particle.toml", 10.0, 0.05, 1e-12,
         R=1.5, x=1.5, y=0.0, z=0.0, **{"x'": 0.0, "y'": 2.0, "z'": 0.0}),
    case("slider-rotating (6.76e)", "slider-rotating.toml", 0.5, 0.0025, 1e-12),
    slider_spring("slider-spring eta = 0.5 (6.77j)", 5.0),
    slider_spring("slider-spring eta = 1 (6.77k)", 10.0),
    slider_spring("slider-spring eta = 2 (6.77m)", 20.0),
    damped("damped zeta = 0.1 (6.86f)", 0.4),
    damped("damped zeta = 1 (6.86n)", 4.0),
    damped("damped zeta = 1.25 (6.86l)", 5.0),
    damped("damped zeta = 2.5 (6.86l), max_step", 10.0, 0.25),
    case("damped crossing (6.86m)", "damped-oscillator.toml", 2.0, 0.01, 1e-12, stop=("x", "<"),
         F0=0.0, c=10.0, x=0.1, **{"x'": -2.0}),
    case("forced undamped (6.92c)", "forced-oscillator.toml", 20.0, 0.1, 1e-12, c=0.0, Omega=1.5),
    case("forced zeta = 0.1 (6.90c)", "forced-oscillator.toml", 20.0, 0.1, 1e-12, c=0.4, Omega=1.5),
    case("forced at resonance", "forced-oscillator.toml", 20.0, 0.1, 1e-12, c=0.0, Omega=2.0),
    earth("earth-relative (6.112g-i)", 7.292e-5, 5.0),
    earth("earth-relative Omega = 0.1", 0.1, 20.0),
    case("foucault-small (6.113o), 20 min", "foucault-small.toml", 1200.0, 5.0, 1e-12,
         Omega=7.292e-5),
    case("foucault-small Omega = 0.1", "foucault-small.toml", 200.0, 0.5, 1e-12, Omega=0.1),
    case("relativistic (6.25)", "relativistic-constant-force.toml", 5.0, 0.025, 1e-12),
]


FUNCTIONS = ["sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp",
             "log", "sqrt"]


def name(symbol):
    """A motus symbol as a Python name: `x'` is `v_x_d` (the prefix keeps `lambda` apart from
    Python's keyword)."""
    return "v_" + symbol.replace("'", "_d")


def python_expr(text):
    """motus's printed syntax to Python: `^` is `**`, symbols renamed by `name`."""
    def ident(m):
        word = m.group(0)
        return word if word in FUNCTIONS or word in ("abs", "pi") else name(word)
    text = re.sub(r"[A-Za-z_][A-Za-z_0-9]*'*", ident, text)
    return text.replace("^", "**")


def problem(c, motus):
    path = ROOT / "examples" / c["model"]
    derived = json.loads(subprocess.run([motus, "derive", str(path), "--format", "json"],
                                        check=True, capture_output=True, text=True).stdout)
    with open(path, "rb") as f:
        initial = {k: float(v) for k, v in tomllib.load(f).get("initial", {}).items()}
    values = dict(derived["parameters"])
    for k, v in c["overrides"].items():
        (values if k in values else initial)[k] = v
    coords = derived["free_coordinates"]
    state = [s for q in coords for s in (q, q + "'")]
    env = {name(k): v for k, v in values.items()}
    env.update({k: getattr(math, k) for k in FUNCTIONS + ["pi"]})
    env["abs"] = abs
    rhs = {e["coordinate"]: compile(python_expr(e["rhs"]), e["coordinate"], "eval")
           for e in derived["equations"]}
    names = [name(s) for s in state]

    def f(t, y):
        local = dict(env, v_t=t, **dict(zip(names, y)))
        out = []
        for q in coords:
            out += [local[name(q + "'")], eval(rhs[q], {"__builtins__": {}}, local)]
        return out

    y0 = np.array([initial.get(s, 0.0) for s in state])
    stop = None
    if c["stop"]:
        i = state.index(c["stop"][0])
        stop = lambda t, y: y[i]  # noqa: E731  (the condition `q < 0`)
        stop.terminal, stop.direction = True, -1
    return f, y0, stop


def grid(c):
    n = round(c["t_end"] / c["dt"])
    return [k * c["dt"] for k in range(n)] + [c["t_end"]]


def counts(c, motus):
    f, y0, stop = problem(c, motus)
    max_step = c["max_step"] or np.inf
    solver = DOP853(f, 0.0, y0, c["t_end"], max_step=max_step, rtol=RTOL, atol=c["atol"])
    accepted = 0
    while solver.status == "running":
        solver.step()
        if solver.status == "failed":
            sys.exit(f"{c['label']}: SciPy failed at t = {solver.t}")
        accepted += 1
        if stop and stop(solver.t, solver.y) < 0:
            break
    attempts, rest = divmod(solver.nfev - 2, 12)
    assert rest == 0, (c["label"], solver.nfev)
    sol = solve_ivp(f, (0.0, c["t_end"]), y0, method="DOP853", t_eval=grid(c), rtol=RTOL,
                    atol=c["atol"], max_step=max_step, events=stop)
    assert sol.success, (c["label"], sol.message)
    return dict(label=c["label"], accepted=accepted, rejected=attempts - accepted,
                nfev_steps=solver.nfev, nfev_solve_ivp=int(sol.nfev))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--motus", default=str(ROOT / "target" / "debug" / "motus"))
    ap.add_argument("--out", default=str(ROOT / "tests" / "data" / "oracles" / "scipy_dop853_counts.json"))
    a = ap.parse_args()
    record = dict(
        about="SciPy's DOP853 counts for the cases of solver_statistics (tests/simulate.rs), "
              "written by benches/baselines/scipy_solver_counts.py",
        scipy=scipy.__version__, numpy=np.__version__, python=sys.version.split()[0], rtol=RTOL,
        cases=[counts(c, a.motus) for c in CASES])
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(record, indent=1) + "\n")
    for r in record["cases"]:
        print(f"{r['label']:<38} steps {r['accepted']:>5}  rejected {r['rejected']:>3}  "
              f"nfev {r['nfev_steps']:>6}  solve_ivp {r['nfev_solve_ivp']:>6}")


if __name__ == "__main__":
    main()
