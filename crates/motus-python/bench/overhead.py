"""The per-call overhead of motus from Python (docs/performance.md "Python overhead"): a
compiled model's `rhs(t, y)` and a short `simulate` from Python, against the same calls made
in Rust by the extension itself (`_rhs_seconds`, `_simulate_seconds`: no Python objects). The
goal is under 20 us of overhead per call. Also `Model.simulate` (derives and compiles on every
call) against `Model::simulate` in Rust, and the pendulum's `rhs(t, y)` against a lambdified
SymPy right-hand side of (6.67b), `phi'' = -g*sin(phi)/l`.

    cd crates/motus-python && maturin develop --release     # a release build of the module
    python crates/motus-python/bench/overhead.py            # from the repository root

Prints the fastest of several batches (under load the other batches measure other processes'
time slices) and the load average (a measurement, not a test).
"""

import os
import sys
import time

import numpy as np
import sympy

import motus

# many short batches: under load, the fastest of them is the one no other process interrupted
BATCHES = 50


def per_call(f, n):
    times = []
    for _ in range(BATCHES):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        times.append((time.perf_counter() - t0) / n)
    return min(times)


def fastest(f):
    return min(f() for _ in range(BATCHES))


def row(what, python, rust):
    print(f"{what:<44} {python * 1e6:9.2f} {rust * 1e6:9.2f} {(python - rust) * 1e6:9.2f}")


def main():
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; Python {sys.version.split()[0]}")
    print(f"{'call (us per call)':<44} {'Python':>9} {'Rust':>9} {'overhead':>9}")
    for name in ["pendulum-cylindrical", "double-pendulum"]:
        c = motus.load(f"examples/{name}.toml").compile()
        f = c.rhs()
        y = np.array(f.y0) + 0.1
        python = per_call(lambda: f(0.0, y), 200)
        rust = fastest(lambda: c._native._rhs_seconds(motus._options({}), 0.0, list(y), 200))
        row(f"{name}: rhs(t, y)", python, rust)
        del f  # gives its compiled system back (a live rhs holds one)
        # a short run: to t = 0.01 on the solver's own steps (a few steps, a few rows)
        short = {"t_end": 0.01, "dt": 0.0}
        python = per_call(lambda: c.simulate(**short), 200)
        rust = fastest(lambda: c._native._simulate_seconds(motus._options(short), 200))
        row(f"{name}: simulate(t_end=0.01) [{len(c.simulate(**short))} rows]", python, rust)
        # a set value per call (what a Python loop of a sweep does)
        python = per_call(lambda: c.simulate(t_end=0.01, dt=0.0, set={"g": 9.8}), 200)
        rust = fastest(lambda: c._native._simulate_seconds(motus._options({**short, "set": {"g": 9.8}}), 200))
        row(f"{name}: simulate(t_end=0.01, set=g)", python, rust)
        # one compiled system for the runs, one more while the first rhs held its own
        assert c.compilations <= 2, c.compilations
        # without compile(): each call derives and compiles (milliseconds: 2 calls a batch)
        m = motus.load(f"examples/{name}.toml")
        python = per_call(lambda: m.simulate(**short), 2)
        rust = fastest(lambda: m._native._simulate_seconds(motus._options(short), 2))
        row(f"{name}: Model.simulate(t_end=0.01), uncompiled", python, rust)
    # the pendulum's rhs against a lambdified SymPy one, [w, -g*sin(phi)/l] (6.67b)
    m = motus.load("examples/pendulum-cylindrical.toml")
    f = m.rhs()
    y = np.array([0.7, 0.3])
    phi, w, g, l = sympy.symbols("phi w g l")
    lam = sympy.lambdify((sympy.Symbol("t"), (phi, w), g, l), [w, -g * sympy.sin(phi) / l], "numpy")
    pars = (m.parameters["g"], m.parameters["l"])
    print(f"pendulum: m.rhs()(t, y) {per_call(lambda: f(0.0, y), 2000) * 1e6:.2f} us per call, a lambdified "
          f"SymPy rhs {per_call(lambda: np.array(lam(0.0, y, *pars)), 2000) * 1e6:.2f} us per call")


if __name__ == "__main__":
    main()
