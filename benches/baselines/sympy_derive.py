"""Baseline for benches/derive.rs: SymPy deriving the equations of motion of the bundled models.

For each model the whole pipeline is what a SymPy user would write by hand from the model file
(the forces, fixed coordinates and frame are transcribed below; the parameters and their
`positive` flags, and the unknown reactions, are read from the TOML):

  kinematics with sympy.physics.vector (ReferenceFrame, dynamicsymbols, Vector.dt),
  forces as vectors, the Newton-Euler components (m*a - F) . e_i on the model's basis,
  sympy.linsolve for the free coordinates' second derivatives and the unknown reactions,
  then trigsimp(simplify(.)) of each result.

Parameters are Symbols with positive=True unless the TOML says `positive = false` (then no
assumption at all); coordinates are dynamicsymbols and reactions plain Symbols. linsolve and
simplify work on the dynamicsymbols; afterwards (still timed) the coordinates and their first
derivatives are replaced by plain Symbols named `q` and `q'`, so that count_ops counts `phi'`
as one leaf, as motus does (SymPy counts phi(t) as 1 and Derivative(phi(t), t) as 2).

Each result is checked numerically, at random points, against the equation in the model file's
header comment (the chapter's equation): OK or MISMATCH.

Run:  python3 benches/baselines/sympy_derive.py            # table
      python3 benches/baselines/sympy_derive.py --json     # one JSON object per model per line
      python3 benches/baselines/sympy_derive.py foucault   # some models only
Needs `pip install sympy` (written against SymPy 1.14) and Python 3.11 (tomllib).
Time per model: the median of 5 runs (3 if the first takes over 1 s, 1 over 6 s), with SymPy's
cache cleared before each run; wall time (perf_counter, median_ms) and this process's CPU time
(process_time, cpu_ms: less sensitive to a loaded machine). The whole script takes ~35 s.
"""
import argparse
import re
import json
import os
import random
import statistics
import sys
import time
import tomllib
from pathlib import Path

import sympy as sp
from sympy.physics.vector import ReferenceFrame, dynamicsymbols

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
MODELS = [
    "pendulum-cylindrical",
    "pendulum-intrinsic",
    "earth-relative",
    "damped-oscillator",
    "projectile-drag",
    "charged-particle",
    "slider-rotating",
    "spherical-pendulum",
    "foucault",
    "bead-on-wire",
    "slider-spring",
    "pendulum-moving-support",
    "two-charges",
]

t = dynamicsymbols._t


# ---------------------------------------------------------------------------------------------
# Symbols from the model file


class Model:
    def __init__(self, name):
        self.name = name
        self.toml = tomllib.loads((EXAMPLES / f"{name}.toml").read_text())

    def symbols(self):
        """Parameters (positive unless marked otherwise) and unknown reactions, as a dict."""
        s = {}
        for p, spec in self.toml.get("parameters", {}).items():
            # `positive = false`: no assumption (Symbol(p, positive=False) would assert "p is not positive")
            s[p] = sp.Symbol(p, positive=True) if spec.get("positive", True) else sp.Symbol(p)
        for u in self.toml.get("unknowns", {}):
            s[u] = sp.Symbol(u)
        return s

    def unknowns(self, s):
        return [s[u] for u in self.toml.get("unknowns", {})]


def components(m, acc, force, basis):
    """Newton-Euler component equations (m*a - F) . e = 0 on the basis, trivial ones dropped."""
    eqs = [(m * acc - force).dot(e) for e in basis]
    return [e for e in eqs if e != 0]


# ---------------------------------------------------------------------------------------------
# The derivations: each returns (component equations, quantities to solve for, coordinates)


def pendulum_cylindrical(M):
    # Cylindrical coordinates about the pin, N.x down; e_r, e_phi, e_z = B.x, B.y, B.z; r = l, z = 0.
    s = M.symbols()
    m, g, l, T = s["m"], s["g"], s["l"], s["T"]
    phi = dynamicsymbols("phi")
    N = ReferenceFrame("N")
    B = ReferenceFrame("B")
    B.orient_axis(N, N.z, phi)
    pos = l * B.x
    acc = pos.dt(N).dt(N)
    force = m * g * N.x - T * B.x
    eqs = components(m, acc, force, [B.x, B.y, B.z])
    return eqs, [phi.diff(t, 2), T], [phi]


def pendulum_intrinsic(M):
    # The bob on the circle of radius l, arc length s from the lowest point, theta = s/l:
    # e_t = B.y (increasing s), e_n = -B.x (toward the pin); forces as in the model file.
    s = M.symbols()
    m, g, l, T = s["m"], s["g"], s["l"], s["T"]
    sc = dynamicsymbols("s")
    N = ReferenceFrame("N")  # N.x down
    B = ReferenceFrame("B")
    B.orient_axis(N, N.z, sc / l)
    e_t, e_n = B.y, -B.x
    acc = (l * B.x).dt(N).dt(N)
    force = -m * g * (sp.sin(sc / l) * e_t + sp.cos(sc / l) * e_n) + T * e_n
    eqs = components(m, acc, force, [e_t, e_n])
    return eqs, [sc.diff(t, 2), T], [sc]


def earth_relative(M):
    # Earth frame E (i south, j east, k up) turning with Omega about the inertial N; only the
    # Coriolis term is kept: m*a_rel = F - 2*m*w x v_rel.
    s = M.symbols()
    m, g, Om, lam = s["m"], s["g"], s["Omega"], s["lambda"]
    Q, R, S = s["Q"], s["R"], s["S"]
    x, y, z = dynamicsymbols("x y z")
    N = ReferenceFrame("N")
    E = ReferenceFrame("E")
    E.set_ang_vel(N, Om * (-sp.cos(lam) * E.x + sp.sin(lam) * E.z))
    pos = x * E.x + y * E.y + z * E.z
    vel = pos.dt(E)
    acc = vel.dt(E)
    coriolis = -2 * m * (E.ang_vel_in(N) ^ vel)
    force = Q * E.x + R * E.y + S * E.z - m * g * E.z + coriolis
    eqs = components(m, acc, force, [E.x, E.y, E.z])
    return eqs, [x.diff(t, 2), y.diff(t, 2), z.diff(t, 2)], [x, y, z]


def damped_oscillator(M):
    s = M.symbols()
    m, k_s, c, F0, w, g, Nr = (s[n] for n in ("m", "k_s", "c", "F0", "w", "g", "N"))
    x = dynamicsymbols("x")
    N = ReferenceFrame("N")
    pos = x * N.x  # y = z = 0
    vel = pos.dt(N)
    acc = vel.dt(N)
    force = (-k_s * x + F0 * sp.cos(w * t)) * N.x - c * vel - m * g * N.z + Nr * N.z
    eqs = components(m, acc, force, [N.x, N.y, N.z])
    return eqs, [x.diff(t, 2), Nr], [x]


def projectile_drag(M):
    s = M.symbols()
    m, g, c = s["m"], s["g"], s["c"]
    x, y = dynamicsymbols("x y")
    N = ReferenceFrame("N")
    pos = x * N.x + y * N.y  # z = 0
    vel = pos.dt(N)
    acc = vel.dt(N)
    force = -m * g * N.y - c * vel.magnitude() * vel
    eqs = components(m, acc, force, [N.x, N.y, N.z])
    return eqs, [x.diff(t, 2), y.diff(t, 2)], [x, y]


def charged_particle(M):
    s = M.symbols()
    q, m, E, B, g = s["q"], s["m"], s["E"], s["B"], s["g"]
    x, y, z = dynamicsymbols("x y z")
    N = ReferenceFrame("N")
    pos = x * N.x + y * N.y + z * N.z
    vel = pos.dt(N)
    acc = vel.dt(N)
    force = q * E * N.z + q * (vel ^ (-B * N.z)) - m * g * N.z
    eqs = components(m, acc, force, [N.x, N.y, N.z])
    return eqs, [x.diff(t, 2), y.diff(t, 2), z.diff(t, 2)], [x, y, z]


def slider(M, spring):
    # Table frame Tb turning at omega about N.z; the block at x*i + a*j in it; the inertial
    # acceleration (every fictitious term) on the table's basis.
    s = M.symbols()
    m, W, om, a, Nr, R = s["m"], s["W"], s["omega"], s["a"], s["N"], s["R"]
    x = dynamicsymbols("x")
    N = ReferenceFrame("N")
    Tb = ReferenceFrame("Tb")
    Tb.orient_axis(N, N.z, om * t)
    pos = x * Tb.x + a * Tb.y
    acc = pos.dt(N).dt(N)
    force = -Nr * Tb.y + R * Tb.z - W * Tb.z
    if spring:
        force += -s["k_s"] * (x - a) * Tb.x
    eqs = components(m, acc, force, [Tb.x, Tb.y, Tb.z])
    return eqs, [x.diff(t, 2), Nr, R], [x]


def slider_rotating(M):
    return slider(M, spring=False)


def slider_spring(M):
    return slider(M, spring=True)


def spherical_frames(parent, theta, phi):
    """Spherical basis e_r, e_theta, e_phi = B.z, B.x, B.y: phi about parent.z, then theta about A.y."""
    A = ReferenceFrame("A")
    A.orient_axis(parent, parent.z, phi)
    B = ReferenceFrame("B")
    B.orient_axis(A, A.y, theta)
    return B


def spherical_pendulum(M):
    # N.z down; spherical coordinates about the pivot, r = l.
    s = M.symbols()
    m, g, l, T = s["m"], s["g"], s["l"], s["T"]
    theta, phi = dynamicsymbols("theta phi")
    N = ReferenceFrame("N")
    B = spherical_frames(N, theta, phi)
    pos = l * B.z
    acc = pos.dt(N).dt(N)
    force = m * g * N.z - T * B.z
    eqs = components(m, acc, force, [B.z, B.x, B.y])
    return eqs, [theta.diff(t, 2), phi.diff(t, 2), T], [theta, phi]


def foucault(M):
    # Earth frame E turning with (6.107) about the inertial N; spherical coordinates about the
    # suspension point in E (theta from E.z, skyward), r = l; only the Coriolis term is kept.
    s = M.symbols()
    m, g, l, Om, lam, T = s["m"], s["g"], s["l"], s["Omega"], s["lambda"], s["T"]
    theta, phi = dynamicsymbols("theta phi")
    N = ReferenceFrame("N")
    E = ReferenceFrame("E")
    E.set_ang_vel(N, Om * (-sp.cos(lam) * E.x + sp.sin(lam) * E.z))
    B = spherical_frames(E, theta, phi)
    pos = l * B.z
    vel = pos.dt(E)
    acc = vel.dt(E)
    coriolis = -2 * m * (E.ang_vel_in(N) ^ vel)
    force = -T * B.z - m * g * E.z + coriolis
    eqs = components(m, acc, force, [B.z, B.x, B.y])
    return eqs, [theta.diff(t, 2), phi.diff(t, 2), T], [theta, phi]


def bead_on_wire(M):
    # Cylindrical coordinates, phi = omega*t and z = c*r^2/2 held by the wire; N.z up.
    s = M.symbols()
    m, g, c, om, Nr, Bn = s["m"], s["g"], s["c"], s["omega"], s["N"], s["B"]
    r = dynamicsymbols("r")
    N = ReferenceFrame("N")
    B = ReferenceFrame("B")
    B.orient_axis(N, N.z, om * t)
    pos = r * B.x + c * r**2 / 2 * B.z
    acc = pos.dt(N).dt(N)
    force = -m * g * N.z + Nr * (-c * r * B.x + B.z) / sp.sqrt(1 + c**2 * r**2) + Bn * B.y
    eqs = components(m, acc, force, [B.x, B.y, B.z])
    return eqs, [r.diff(t, 2), Nr, Bn], [r]


def pendulum_moving_support(M):
    # Inertial frame N (N.x down); the support at x0*sin(Omega*t) along N.y (so that
    # a_O = -x0*Omega^2*sin(Omega*t)*j), the bob at l*e_r from it.
    s = M.symbols()
    m, g, l, x0, Om, T = (s[n] for n in ("m", "g", "l", "x0", "Omega", "T"))
    phi = dynamicsymbols("phi")
    N = ReferenceFrame("N")
    B = ReferenceFrame("B")
    B.orient_axis(N, N.z, phi)
    pos = x0 * sp.sin(Om * t) * N.y + l * B.x
    acc = pos.dt(N).dt(N)
    force = m * g * N.x - T * B.x
    eqs = components(m, acc, force, [B.x, B.y, B.z])
    return eqs, [phi.diff(t, 2), T], [phi]


def two_charges(M):
    s = M.symbols()
    kq, q1, q2, m1, m2 = (s[n] for n in ("kq", "q1", "q2", "m1", "m2"))
    x1, y1, x2, y2 = dynamicsymbols("x1 y1 x2 y2")
    N = ReferenceFrame("N")
    p1 = x1 * N.x + y1 * N.y  # z1 = z2 = 0
    p2 = x2 * N.x + y2 * N.y
    d = p1 - p2
    f12 = kq * q1 * q2 * d.normalize() / d.magnitude() ** 2  # on P1, from P2
    eqs = components(m1, p1.dt(N).dt(N), f12, [N.x, N.y, N.z])
    eqs += components(m2, p2.dt(N).dt(N), -f12, [N.x, N.y, N.z])
    acc = [q.diff(t, 2) for q in (x1, y1, x2, y2)]
    return eqs, acc, [x1, y1, x2, y2]


DERIVATIONS = {
    "pendulum-cylindrical": pendulum_cylindrical,
    "pendulum-intrinsic": pendulum_intrinsic,
    "earth-relative": earth_relative,
    "damped-oscillator": damped_oscillator,
    "projectile-drag": projectile_drag,
    "charged-particle": charged_particle,
    "slider-rotating": slider_rotating,
    "spherical-pendulum": spherical_pendulum,
    "foucault": foucault,
    "bead-on-wire": bead_on_wire,
    "slider-spring": slider_spring,
    "pendulum-moving-support": pendulum_moving_support,
    "two-charges": two_charges,
}


# ---------------------------------------------------------------------------------------------
# The pipeline (timed): derivation, linsolve, simplify + trigsimp, plain symbols for reporting


def pipeline(M, stages):
    t0 = time.perf_counter()
    eqs, targets, coords = DERIVATIONS[M.name](M)
    t1 = time.perf_counter()
    (solution,) = sp.linsolve(eqs, targets)
    t2 = time.perf_counter()
    simplified = [sp.trigsimp(sp.simplify(e)) for e in solution]
    stages.append((t1 - t0, t2 - t1, time.perf_counter() - t2))
    plain = {}
    for q in coords:
        n = q.func.__name__
        plain[q.diff(t)] = sp.Symbol(n + "'")
        plain[q] = sp.Symbol(n)
    names = [f"{q.expr.func.__name__}''" if isinstance(q, sp.Derivative) else str(q) for q in targets]
    return [(n, e.xreplace(plain)) for n, e in zip(names, simplified)]


def run(M, reps):
    """Median wall time (perf_counter), median CPU time of this process (process_time, less
    sensitive to a loaded machine), median stage times (derive, linsolve, simplify+trigsimp),
    number of runs, result."""
    wall, cpu, stages = [], [], []
    while True:
        sp.core.cache.clear_cache()
        start, start_cpu = time.perf_counter(), time.process_time()
        result = pipeline(M, stages)
        wall.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
        if reps is None:  # adaptive: decided by the first run
            reps = 5 if wall[0] < 1 else 3 if wall[0] < 6 else 1
        if len(wall) >= reps:
            med = [statistics.median(st) for st in zip(*stages)]
            return statistics.median(wall), statistics.median(cpu), med, len(wall), result


# ---------------------------------------------------------------------------------------------
# Checks against the equations in the model files' header comments


def sym(*names):
    return [sp.Symbol(n) for n in names]


def ddt2(expr, coords):
    """Second time derivative of expr(q): coords = [(q, q', q'')], q'' possibly an expression."""
    d1 = sum(sp.diff(expr, q) * qd for q, qd, _ in coords)
    return sum(sp.diff(d1, q) * qd + sp.diff(d1, qd) * qdd for q, qd, qdd in coords)


def expect(name, s, r):
    """Pairs (label, sympy side, chapter side) that must agree; s: parameters, r: results."""
    p = {k: v for k, v in s.items()}
    if name in ("pendulum-cylindrical",):
        phi, phid = sym("phi", "phi'")
        m, g, l = p["m"], p["g"], p["l"]
        return [
            ("phi''", r["phi''"], -g / l * sp.sin(phi)),
            ("T", r["T"], m * l * (phid**2 + g / l * sp.cos(phi))),
        ]
    if name == "pendulum-intrinsic":
        s_, sd = sym("s", "s'")
        m, g, l = p["m"], p["g"], p["l"]
        return [
            ("s''", r["s''"], -g * sp.sin(s_ / l)),
            ("T", r["T"], m * sd**2 / l + m * g * sp.cos(s_ / l)),
        ]
    if name == "earth-relative":
        xd, yd, zd = sym("x'", "y'", "z'")
        m, g, Om, lam, Q, R, S = (p[n] for n in ("m", "g", "Omega", "lambda", "Q", "R", "S"))
        return [
            ("x''", m * r["x''"], Q + 2 * m * Om * yd * sp.sin(lam)),
            ("y''", m * r["y''"], R - 2 * m * Om * (xd * sp.sin(lam) + zd * sp.cos(lam))),
            ("z''", m * r["z''"], S - m * g + 2 * m * Om * yd * sp.cos(lam)),
        ]
    if name == "damped-oscillator":
        x, xd = sym("x", "x'")
        m, k, c, F0, w, g = (p[n] for n in ("m", "k_s", "c", "F0", "w", "g"))
        return [
            ("x''", m * r["x''"] + c * xd + k * x, F0 * sp.cos(w * t)),
            ("N", r["N"], m * g),
        ]
    if name == "projectile-drag":
        xd, yd = sym("x'", "y'")
        m, g, c = p["m"], p["g"], p["c"]
        v = sp.sqrt(xd**2 + yd**2)
        return [("x''", r["x''"], -c * v / m * xd), ("y''", r["y''"], -g - c * v / m * yd)]
    if name == "charged-particle":
        x, y, xd, yd = sym("x", "y", "x'", "y'")
        q, m, E, B, g, R, v = (p[n] for n in ("q", "m", "E", "B", "g", "R", "v"))
        c, om = q / m, q / m * B
        # (6.75a): x'' = c*x' x B + c*E + g with B = -B*k, E = E*k, g = -g*k
        out = [
            ("x'' (6.75a)", r["x''"], -c * B * yd),
            ("y'' (6.75a)", r["y''"], c * B * xd),
            ("z'' (6.75a)", r["z''"], c * E - g),
        ]
        # (6.75f): with the first integrals x' = -omega*y, y' = omega*(x - R) + v of (6.75b, c)
        first = {xd: -om * y, yd: om * (x - R) + v}
        out += [
            ("x'' (6.75f)", r["x''"].subs(first), om**2 * (R - v / om) - om**2 * x),
            ("y'' (6.75f)", r["y''"].subs(first), -(om**2) * y),
        ]
        return out
    if name in ("slider-rotating", "slider-spring"):
        x, xd = sym("x", "x'")
        m, W, om, a = p["m"], p["W"], p["omega"], p["a"]
        if name == "slider-rotating":
            xdd = om**2 * x
        else:
            p2 = p["k_s"] / m
            eta2 = om**2 / p2
            xdd = a * p2 - p2 * (1 - eta2) * x  # (6.77b)
        return [
            ("x''", r["x''"], xdd),
            ("N", r["N"], m * (a * om**2 - 2 * om * xd)),
            ("R", r["R"], W),
        ]
    if name == "spherical-pendulum":
        th, thd, ph, phd = sym("theta", "theta'", "phi", "phi'")
        m, g, l = p["m"], p["g"], p["l"]
        return [
            ("theta''", r["theta''"], phd**2 * sp.sin(th) * sp.cos(th) - g / l * sp.sin(th)),
            ("phi''", r["phi''"], -2 * thd * phd * sp.cos(th) / sp.sin(th)),
            ("T", r["T"], m * (l * thd**2 + l * sp.sin(th) ** 2 * phd**2 + g * sp.cos(th))),
        ]
    if name == "foucault":
        th, thd, ph, phd = sym("theta", "theta'", "phi", "phi'")
        m, g, l, Om, lam = (p[n] for n in ("m", "g", "l", "Omega", "lambda"))
        T = r["T"]
        cs = [(th, thd, r["theta''"]), (ph, phd, r["phi''"])]
        X = l * sp.sin(th) * sp.cos(ph)
        Y = l * sp.sin(th) * sp.sin(ph)
        Z = l + l * sp.cos(th)
        d = lambda e: sum(sp.diff(e, q) * qd for q, qd, _ in cs)  # noqa: E731
        Xd, Yd, Zd = d(X), d(Y), d(Z)
        return [
            ("(6.113a)", m * ddt2(X, cs), -T * X / l + 2 * m * Om * Yd * sp.sin(lam)),
            ("(6.113b)", m * ddt2(Y, cs), -T * Y / l - 2 * m * Om * (Xd * sp.sin(lam) + Zd * sp.cos(lam))),
            ("(6.113c)", m * ddt2(Z, cs), T * (l - Z) / l - m * g + 2 * m * Om * Yd * sp.cos(lam)),
        ]
    if name == "bead-on-wire":
        rr, rd = sym("r", "r'")
        m, g, c, om = p["m"], p["g"], p["c"], p["omega"]
        return [
            ("r''", r["r''"], rr * (om**2 - g * c - c**2 * rd**2) / (1 + c**2 * rr**2)),
            ("N", r["N"], m * (g + c * rd**2 + c * om**2 * rr**2) / sp.sqrt(1 + c**2 * rr**2)),
            ("B", r["B"], 2 * m * om * rd),
        ]
    if name == "pendulum-moving-support":
        phi = sp.Symbol("phi")
        g, l, x0, Om = p["g"], p["l"], p["x0"], p["Omega"]
        # (6.81e); T is not printed in the chapter
        return [("phi''", r["phi''"] + g / l * sp.sin(phi), x0 * Om**2 / l * sp.cos(phi) * sp.sin(Om * t))]
    if name == "two-charges":
        x1, y1, x2, y2 = sym("x1", "y1", "x2", "y2")
        kq, q1, q2, m1, m2 = (p[n] for n in ("kq", "q1", "q2", "m1", "m2"))
        dist3 = ((x1 - x2) ** 2 + (y1 - y2) ** 2) ** sp.Rational(3, 2)
        k = kq * q1 * q2 * (1 / m1 + 1 / m2) / dist3
        return [
            ("momentum x", m1 * r["x1''"] + m2 * r["x2''"], 0),
            ("momentum y", m1 * r["y1''"] + m2 * r["y2''"], 0),
            ("relative x", r["x1''"] - r["x2''"], k * (x1 - x2)),
            ("relative y", r["y1''"] - r["y2''"], k * (y1 - y2)),
        ]
    raise KeyError(name)


def check(M, result, points=3, seed=1):
    """Compare both sides of every expected equation at random points: 'OK' or 'MISMATCH: ...'."""
    s = M.symbols()
    pairs = expect(M.name, s, dict(result))
    rng = random.Random(seed)
    bad = []
    for label, lhs, rhs in pairs:
        diff = sp.sympify(lhs) - sp.sympify(rhs)
        free = sorted(diff.free_symbols | sp.sympify(lhs).free_symbols, key=str)
        for _ in range(points):
            # positive symbols in [0.3, 2], others in [-2, 2]; angles away from sin = 0 enough
            pt = {v: rng.uniform(0.3, 2.0) if v.is_positive else rng.uniform(-2.0, 2.0) for v in free}
            a, b = complex(sp.N(sp.sympify(lhs).subs(pt))), complex(sp.N(sp.sympify(rhs).subs(pt)))
            if abs(a - b) > 1e-9 * max(1.0, abs(a), abs(b)):
                bad.append(f"{label}: {a} != {b}")
                break
    return "OK" if not bad else "MISMATCH: " + "; ".join(bad)


# ---------------------------------------------------------------------------------------------


def motus_ops(text):
    """count_ops of a motus expression (text syntax: `^` for powers, `q'` for rates), parsed
    without evaluation so that it is counted as motus prints it."""
    from sympy.parsing.sympy_parser import parse_expr

    text = re.sub(r"([A-Za-z_][A-Za-z0-9_]*)('+)", lambda m: m.group(1) + "_d" * len(m.group(2)), text)
    text = text.replace("^", "**")
    functions = {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp", "log", "sqrt", "abs", "sign"}
    # every name becomes `v_name` (`lambda` is a Python keyword; only the counts matter)
    text = re.sub(r"[A-Za-z_][A-Za-z0-9_]*", lambda m: m.group(0) if m.group(0) in functions | {"pi"} else "v_" + m.group(0), text)
    names = {n: sp.Symbol(n) for n in re.findall(r"v_[A-Za-z0-9_]*", text)}
    names.update({"abs": sp.Abs, "sign": sp.sign, "pi": sp.pi})
    return int(sp.count_ops(parse_expr(text, local_dict=names, evaluate=False)))


def load_motus(binary, names):
    """{model: {result name (`phi''`, `T`): ops}} from `motus derive --format json` of each model."""
    import subprocess

    out = {}
    for name in names:
        path = EXAMPLES / f"{name}.toml"
        m = json.loads(subprocess.run([binary, "derive", str(path), "--format", "json"], check=True,
                                      capture_output=True, text=True).stdout)
        results = {e["lhs"]: motus_ops(e["rhs"]) for e in m["equations"]}
        results.update({r["name"]: motus_ops(r["expr"]) for r in m["reactions"]})
        out[name] = results
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("models", nargs="*", help="models to run (default: all)")
    ap.add_argument("--json", action="store_true", help="one JSON object per model per line")
    ap.add_argument("--reps", type=int, help="runs per model (default: 5, 3 or 1 by the first run)")
    ap.add_argument(
        "--compare",
        metavar="MOTUS",
        help="the motus binary (e.g. target/release/motus): also count the operations of its results "
        "(`motus derive --format json`) with the same count_ops, and print them side by side",
    )
    args = ap.parse_args()
    names = args.models or MODELS
    motus = load_motus(args.compare, names) if args.compare else {}
    info = sys.stderr if args.json else sys.stdout
    print(f"SymPy {sp.__version__}, load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores", file=info)
    wall = time.perf_counter()
    rows = []
    for name in names:
        M = Model(name)
        median, cpu, stages, runs, result = run(M, args.reps)
        status = check(M, result)
        ops = [(n, int(sp.count_ops(e))) for n, e in result]
        rows.append((name, median, cpu, runs, status, ops))
        if args.json:
            record = {
                "model": name,
                "median_ms": round(median * 1e3, 3),
                "cpu_ms": round(cpu * 1e3, 3),
                "runs": runs,
                "check": status,
                "results": [{"name": n, "ops": o, "expr": str(e)} for (n, e), (_, o) in zip(result, ops)],
            }
            print(json.dumps(record), flush=True)
            if status != "OK":
                print(f"{name}: {status}", file=sys.stderr)
        else:
            derive, solve, simplify = (x * 1e3 for x in stages)
            print(
                f"\n{name}: median {median * 1e3:.1f} ms wall, {cpu * 1e3:.1f} ms CPU ({runs} runs; "
                f"derive {derive:.1f}, linsolve {solve:.1f}, simplify+trigsimp {simplify:.1f} ms); check {status}"
            )
            for (n, e), (_, o) in zip(result, ops):
                print(f"    [{o:2d} ops] {n} = {e}")
            sys.stdout.flush()
    if motus:
        print("\n| model | result | SymPy ops | motus ops |", file=info)
        print("|---|---|---:|---:|", file=info)
        for name, _, _, _, _, ops in rows:
            for n, k in ops:
                mine = motus.get(name, {}).get(n)
                print(f"| {name} | {n} | {k} | {mine if mine is not None else '-'} |", file=info)
    if not args.json:
        print(f"\n| model | median ms (wall) | CPU ms | runs | check | ops per result |")
        print("|---|---:|---:|---:|---|---|")
        for name, median, cpu, runs, status, ops in rows:
            o = ", ".join(f"{n} {k}" for n, k in ops)
            print(f"| {name} | {median * 1e3:.1f} | {cpu * 1e3:.1f} | {runs} | {status} | {o} |")
    print(
        f"\ntotal {time.perf_counter() - wall:.1f} s, load average {os.getloadavg()[0]:.2f}",
        file=info,
    )


if __name__ == "__main__":
    main()
