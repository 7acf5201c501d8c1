"""The separable first integral from Python (session 12, `folds` item 5): `Model.analyze()`
returns the CLI's JSON, so a model of the separable form x'' = f(x)*g(x') has its
`separable_integral` there (motus-analysis separable.rs: with x'' = v*dv/dx the equation
separates, H(x') = Phi(x) + C with H = integral(x'/g(x'), x'), Phi = integral(f(x), x)).

The model is tests/data/integrals/relativistic-spring.toml: the relativistic mass of
Example 6.8, (6.25a) m = m0/sqrt(1 - x'^2/c^2), on the spring force -k_s*x*i, so
d(m*x')/dt = -k_s*x (6.25b) gives x'' = -(k_s/m0)*x*(1 - x'^2/c^2)^(3/2): by hand
f = -k_s*x/m0, g = (1 - x'^2/c^2)^(3/2), H = c^2/sqrt(1 - x'^2/c^2), Phi = -k_s*x^2/(2*m0),
C = H(x0') - Phi(x0), and the turning points x' = 0 at H(0) = c^2 = Phi(x) + C.

The binary is $MOTUS_BIN, else target/debug/motus of the workspace: missing, the test fails.
"""

import json
import math
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

import motus

ROOT = pathlib.Path(__file__).resolve().parents[3]
SPRING = ROOT / "tests" / "data" / "integrals" / "relativistic-spring.toml"
# the model's parameters and initial state
M0, C_LIGHT, K_S = 1.0, 1.0, 4.0
X0, V0 = 0.3, 0.5


def hand_h(v):
    return C_LIGHT**2 / math.sqrt(1 - v**2 / C_LIGHT**2)


def hand_phi(x):
    return -K_S * x**2 / (2 * M0)


@pytest.fixture(scope="module")
def motus_bin():
    path = pathlib.Path(os.environ.get("MOTUS_BIN", ROOT / "target" / "debug" / "motus"))
    assert path.is_file(), f"the motus binary is missing at {path}: build it (cargo build) or set MOTUS_BIN"
    return str(path)


def value(text, x, v):
    """A printed motus expression of `x`, `x'` and the parameters, evaluated (`^` is a power)."""
    names = {"x": x, "xdot": v, "m0": M0, "c": C_LIGHT, "k_s": K_S, "sqrt": math.sqrt, "abs": abs}
    python = re.sub(r"\bx'", "xdot", text).replace("^", "**")
    assert "'" not in python, text
    return eval(python, {"__builtins__": {}}, names)  # noqa: S307 (a printed expression of known names)


def test_the_separable_integral_is_in_analyze_and_equals_the_hand_form(motus_bin):
    answer = motus.load(SPRING).analyze()
    si = answer["separable_integral"]
    assert si["coordinate"] == "x"
    compared = 0
    for x, v in [(X0, V0), (-0.2, 0.7), (0.41, -0.1)]:
        assert value(si["f"], x, v) * value(si["g"], x, v) == pytest.approx(
            -(K_S / M0) * x * (1 - v**2 / C_LIGHT**2) ** 1.5, rel=1e-12
        )
        assert value(si["h"], x, v) == pytest.approx(hand_h(v), rel=1e-12)
        assert value(si["phi"], x, v) == pytest.approx(hand_phi(x), rel=1e-12, abs=1e-15)
        compared += 1
    assert compared == 3
    c = hand_h(V0) - hand_phi(X0)
    assert value(si["constant"], X0, V0) == pytest.approx(c, rel=1e-12)
    turning = math.sqrt((c - C_LIGHT**2) * 2 * M0 / K_S)
    assert sorted(si["turning_points"]) == pytest.approx([-turning, turning], rel=1e-9)
    # the CLI's JSON is the source: the same section there
    run = subprocess.run(
        [motus_bin, "analyze", "--format", "json", str(SPRING)], capture_output=True, text=True, check=False
    )
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["separable_integral"] == si


def test_the_integral_holds_along_the_simulated_run():
    """H(x'(t)) - Phi(x(t)) stays C on the solved trajectory (by hand H and Phi), x stays
    between the analysis' turning points, and x' turns negative once a period (6.99g's
    quadrature in the analysis)."""
    si = motus.load(SPRING).analyze()["separable_integral"]
    r = motus.load(SPRING).simulate(t_end=5.0, dt=0.01, rtol=1e-11, atol=1e-12, record_when="x' < 0")
    x, v = r["x"], r["x'"]
    assert len(r) == 501
    c = hand_h(V0) - hand_phi(X0)
    drift = max(abs(hand_h(vi) - hand_phi(xi) - c) for xi, vi in zip(x, v))
    assert drift < 1e-8
    low, high = sorted(si["turning_points"])
    assert low - 1e-9 <= np.min(x) and np.max(x) <= high + 1e-9
    # the run reaches both turning points (it lasts several periods)
    assert np.min(x) < low + 1e-3 and np.max(x) > high - 1e-3
    t = r.crossings.t
    assert len(t) == 2
    assert t[1] - t[0] == pytest.approx(si["period"], rel=1e-8)
