"""Baseline for the n-link pendulum (issue 13, docs/performance.md "n-link pendulum"): SymPy
mechanics' KanesMethod and PyDy's generated right-hand side, for the model of
tests/common/n_link.rs (bob i of mass m_i on a rod of length l_i hanging from bob i-1, the
angle q_i from the downward vertical, gravity g; m_i = 1 + 0.1 i, l_i = 1 - 0.05 i, g = 9.81).

The SymPy user's derivation (the PyDy n-link example): ReferenceFrame per link, Points located
with locatenew, Particles, gravity loads, KanesMethod(N, q, u, kd_eqs).kanes_equations(). The
rod tensions are NOT included (KanesMethod eliminates them; getting them needs one auxiliary
generalised speed per rod), while motus always derives them.

Measured per n:
  kanes_ms     time of kanes_equations alone (median of repeated runs, SymPy's cache cleared
               before each; wall perf_counter and this process's CPU time process_time)
  mm_ops       count_ops of the mass matrix and forcing (mass_matrix, forcing: M u' = f)
  inv_ops      count_ops of the explicit solve M^-1 f (LUsolve, n <= 4 only: it grows steeply)
  rhs_us       PyDy's generated right-hand side per call (generate_ode_function, the backend
               named: cython if it builds here, else lambdify), median over timed batches
  solve_ms     scipy.integrate.solve_ivp(method="DOP853", rtol=1e-10, atol=1e-13) over 10 s
               from the tests' initial state (q_i = 0.5 - 0.1 i, at rest) with that right-hand
               side, and its number of right-hand-side calls

Run:  /tmp/venv-mm/bin/python benches/baselines/n_link_sympy.py [N ...]   (default 1 2 4 8 16)
      --json for one JSON object per n per line; --backend lambdify to skip Cython.
Needs sympy (1.14), pydy (0.9.4), scipy, numpy, cython (in a venv, not in the repo).
"""
import argparse
import json
import statistics
import time

import numpy as np
import sympy as sp
import sympy.core.cache
from sympy.physics import mechanics as me
from scipy.integrate import solve_ivp


def build(n):
    q = me.dynamicsymbols(f"q1:{n + 1}")
    u = me.dynamicsymbols(f"u1:{n + 1}")
    m = sp.symbols(f"m1:{n + 1}", positive=True)
    l = sp.symbols(f"l1:{n + 1}", positive=True)
    g = sp.Symbol("g", positive=True)
    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)
    point = O
    particles, loads, kd = [], [], []
    for i in range(n):
        Ai = N.orientnew(f"A{i + 1}", "Axis", [q[i], N.z])
        Ai.set_ang_vel(N, u[i] * N.z)
        Pi = point.locatenew(f"P{i + 1}", l[i] * Ai.x)
        Pi.v2pt_theory(point, N, Ai)
        particles.append(me.Particle(f"Pa{i + 1}", Pi, m[i]))
        # N.x points down: gravity along +N.x
        loads.append((Pi, m[i] * g * N.x))
        kd.append(q[i].diff() - u[i])
        point = Pi
    return q, u, m, l, g, N, particles, loads, kd


def kanes(n):
    q, u, m, l, g, N, particles, loads, kd = build(n)
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    t0, c0 = time.perf_counter(), time.process_time()
    kane.kanes_equations(particles, loads)
    return kane, (q, u, m, l, g), time.perf_counter() - t0, time.process_time() - c0


def median_kanes(n, runs):
    walls, cpus = [], []
    kane = symbols = None
    for _ in range(runs):
        sympy.core.cache.clear_cache()
        kane, symbols, wall, cpu = kanes(n)
        walls.append(wall)
        cpus.append(cpu)
    return kane, symbols, statistics.median(walls), statistics.median(cpus)


def values(n):
    masses = [1.0 + 0.1 * i for i in range(1, n + 1)]
    lengths = [1.0 - 0.05 * i for i in range(1, n + 1)]
    return masses, lengths, 9.81


def rhs_function(kane, symbols, n, backend):
    from pydy.codegen.ode_function_generators import generate_ode_function

    q, u, m, l, g = symbols
    return generate_ode_function(
        kane.forcing,
        q,
        u,
        list(m) + list(l) + [g],
        mass_matrix=kane.mass_matrix,
        coordinate_derivatives=sp.Matrix(u),
        specifieds=None,
        generator=backend,
    )


def time_rhs(f, x0, p):
    f(x0, 0.0, p)
    batch = 2000
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        for _ in range(batch):
            f(x0, 0.0, p)
        times.append((time.perf_counter() - t0) / batch)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", nargs="*", type=int, default=[1, 2, 4, 8, 16])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--backend", default="cython", choices=["cython", "lambdify"])
    args = ap.parse_args()
    for n in args.n:
        runs = 5 if n <= 8 else 3
        kane, symbols, wall, cpu = median_kanes(n, runs)
        mm = kane.mass_matrix
        fo = kane.forcing
        mm_ops = int(sp.count_ops(mm)) + int(sp.count_ops(fo))
        inv_ops = None
        if n <= 4:
            inv_ops = int(sp.count_ops(mm.LUsolve(fo)))
        backend = args.backend
        try:
            f = rhs_function(kane, symbols, n, backend)
        except Exception as e:  # the Cython backend needs a C compiler and Python headers
            print(f"# n = {n}: the {backend} backend failed ({type(e).__name__}: {e}); using lambdify")
            backend = "lambdify"
            f = rhs_function(kane, symbols, n, backend)
        masses, lengths, gv = values(n)
        p = np.array(masses + lengths + [gv])
        x0 = np.array([0.5 - 0.1 * i for i in range(1, n + 1)] + [0.0] * n)
        rhs_s = time_rhs(f, x0, p)
        t0 = time.perf_counter()
        sol = solve_ivp(lambda t, x: f(x, t, p), (0.0, 10.0), x0, method="DOP853", rtol=1e-10, atol=1e-13)
        solve_s = time.perf_counter() - t0
        row = {
            "n": n,
            "kanes_ms": round(wall * 1e3, 2),
            "kanes_cpu_ms": round(cpu * 1e3, 2),
            "mm_ops": mm_ops,
            "inv_ops": inv_ops,
            "backend": backend,
            "rhs_us": round(rhs_s * 1e6, 2),
            "solve_ms": round(solve_s * 1e3, 1),
            "nfev": int(sol.nfev),
            "ok": bool(sol.success),
        }
        if args.json:
            print(json.dumps(row), flush=True)
        else:
            print(
                f"n = {n:2}: kanes_equations {row['kanes_ms']} ms (cpu {row['kanes_cpu_ms']} ms), "
                f"M and f {mm_ops} ops, M^-1 f {inv_ops} ops, {backend} rhs {row['rhs_us']} us/call, "
                f"DOP853 10 s {row['solve_ms']} ms ({row['nfev']} calls, {'ok' if row['ok'] else 'FAILED'})",
                flush=True,
            )


if __name__ == "__main__":
    main()
