"""Figures of docs/performance.md ("From Python"): the per-call overhead of `m.simulate` from
Python beyond the solve, and `m.rhs()` per call against a lambdified SymPy right-hand side.

    .venv/bin/python scripts/python-overhead.py   # after `maturin develop --release`

Prints medians over repeated batches (no assertion: a measurement, not a test).
"""

import statistics
import time

import numpy as np
import sympy

import motus

m = motus.load("examples/pendulum-cylindrical.toml")


def per_call(f, n=300, batches=5):
    times = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        times.append((time.perf_counter() - t0) / n)
    return statistics.median(times)


# a tiny run: t_end one output step past t0, the solver's own steps (dt = 0)
tiny = per_call(lambda: m.simulate(t_end=1e-3, dt=0.0))
rust = statistics.median(m._native._simulate_seconds(motus._options({"t_end": 1e-3, "dt": 0.0}), 300) for _ in range(5))
print(f"m.simulate(t_end=1e-3) from Python: {tiny * 1e6:.1f} us per call")
print(f"the Rust library's Model::simulate alone: {rust * 1e6:.1f} us per call")
print(f"overhead of Python: {(tiny - rust) * 1e6:.1f} us per call")

f = m.rhs()
y = np.array([0.7, 0.3])
print(f"m.rhs()(t, y): {per_call(lambda: f(0.0, y), n=20000) * 1e6:.2f} us per call")

t = sympy.Symbol("t")
phi, w, g, l = sympy.symbols("phi w g l")
expr = [w, -g * sympy.sin(phi) / l]  # (6.67b)
lam = sympy.lambdify((t, (phi, w), g, l), expr, "numpy")
pars = (m.parameters["g"], m.parameters["l"])
lam_rhs = lambda t, y: np.array(lam(t, y, *pars))  # noqa: E731
print(f"lambdified SymPy rhs: {per_call(lambda: lam_rhs(0.0, y), n=20000) * 1e6:.2f} us per call")
