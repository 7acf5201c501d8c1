"""Baseline for benches/simplify.rs: SymPy deriving and simplifying the projections of the
Cartesian acceleration onto the cylindrical (6.4) and spherical (6.5) bases.

Run: python3 benches/baselines/sympy_projections.py   (needs `pip install sympy`)
Prints the median of 5 runs per system, in milliseconds, and the results.
"""
import statistics
import time

import sympy as sp

t = sp.symbols("t")


def projections(system):
    if system == "cylindrical":
        r, phi, z = (sp.Function(n)(t) for n in ("r", "phi", "z"))
        pos = sp.Matrix([r * sp.cos(phi), r * sp.sin(phi), z])
        basis = [
            sp.Matrix([sp.cos(phi), sp.sin(phi), 0]),
            sp.Matrix([-sp.sin(phi), sp.cos(phi), 0]),
            sp.Matrix([0, 0, 1]),
        ]
    else:
        r, th, ph = (sp.Function(n)(t) for n in ("r", "theta", "phi"))
        pos = r * sp.Matrix([sp.sin(th) * sp.cos(ph), sp.sin(th) * sp.sin(ph), sp.cos(th)])
        basis = [
            sp.Matrix([sp.sin(th) * sp.cos(ph), sp.sin(th) * sp.sin(ph), sp.cos(th)]),
            sp.Matrix([sp.cos(th) * sp.cos(ph), sp.cos(th) * sp.sin(ph), -sp.sin(th)]),
            sp.Matrix([-sp.sin(ph), sp.cos(ph), 0]),
        ]
    a = pos.diff(t, 2)
    return [sp.simplify(a.dot(e)) for e in basis]


for system in ("cylindrical", "spherical"):
    times = []
    for _ in range(5):
        sp.core.cache.clear_cache()
        start = time.perf_counter()
        result = projections(system)
        times.append(time.perf_counter() - start)
    print(f"{system}: median {statistics.median(times) * 1e3:.1f} ms")
    for e in result:
        print("   ", e)
