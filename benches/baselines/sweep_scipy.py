"""Baseline for the sweep benchmark of docs/performance.md ("Sweeps"): the simple pendulum of
examples/pendulum-cylindrical.toml swept over its initial angle and length, as a Python user
would write it without motus: the equation of motion derived once with SymPy (Lagrange's
equation of L = m*l^2*phi'^2/2 + m*g*l*cos(phi), i.e. (6.67b) phi'' = -(g/l)*sin(phi)), the
right-hand side lambdified once over (t, y, g, l) (`sympy.lambdify(..., "math")`), then a loop
of

    scipy.integrate.solve_ivp(f, (0, 10), [phi0, 0], method="DOP853", rtol=1e-10, atol=1e-12,
                              t_eval=linspace(0, 10, 201), args=(g, l))

over the grid phi0 = 0.1..3.0 (100 values) x l = 0.5..2 (100 values): the tolerances, method,
interval and output grid of `motus sweep examples/pendulum-cylindrical.toml --grid
phi=0.1:3.0:100 --grid l=0.5:2:100` (the model's t_end = 10, dt = t_end/200), keeping what a
sweep row keeps (the final state).

Run:  python3 benches/baselines/sweep_scipy.py [RUNS]
RUNS (default 10000) runs are timed, the first RUNS of the grid in motus's order (phi0 slowest);
the time is also given per run and scaled to 10,000 runs. Needs SymPy and SciPy (a venv:
`python3 -m venv V && V/bin/pip install scipy sympy`). Wall time with perf_counter and CPU time with
process_time (the machine is shared: compare CPU times); the load average is printed.
"""
import os
import sys
import time

import numpy as np
import scipy
import sympy as sp
from scipy.integrate import solve_ivp


def rhs():
    t, g, l, m = sp.symbols("t g l m", positive=True)
    phi = sp.Function("phi")(t)
    lagrangian = m * l**2 * phi.diff(t) ** 2 / 2 + m * g * l * sp.cos(phi)
    eq = sp.diff(lagrangian.diff(phi.diff(t)), t) - lagrangian.diff(phi)
    acc = sp.solve(eq, phi.diff(t, 2))[0]
    y0, y1 = sp.symbols("y0 y1")
    acc = sp.simplify(acc.subs(phi.diff(t), y1).subs(phi, y0))
    assert sp.simplify(acc + g / l * sp.sin(y0)) == 0, acc
    f = sp.lambdify((t, (y0, y1), g, l), [y1, acc], "math")
    return f


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
    f = rhs()
    phis = np.linspace(0.1, 3.0, 100)
    lengths = np.linspace(0.5, 2.0, 100)
    grid = [(p, l) for p in phis for l in lengths][:runs]
    t_eval = np.linspace(0.0, 10.0, 201)
    start, cpu = time.perf_counter(), time.process_time()
    finals = []
    for phi0, l in grid:
        sol = solve_ivp(f, (0.0, 10.0), [phi0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12,
                        t_eval=t_eval, args=(9.81, l))
        finals.append(sol.y[:, -1])
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu
    print(f"SciPy {scipy.__version__}, SymPy {sp.__version__}, NumPy {np.__version__}, Python {sys.version.split()[0]}")
    print(f"load average {os.getloadavg()}")
    print(f"{len(grid)} runs: {elapsed:.2f} s, {1e3 * elapsed / len(grid):.3f} ms per run, "
          f"{elapsed * 10000 / len(grid):.1f} s per 10,000 runs; CPU {cpu:.2f} s, "
          f"{cpu * 10000 / len(grid):.1f} s per 10,000 runs")
    print(f"first final state {finals[0]}, last {finals[-1]}")


if __name__ == "__main__":
    main()
