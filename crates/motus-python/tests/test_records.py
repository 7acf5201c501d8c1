"""Recorded crossings from Python (issue 14): `simulate(record_when=[...])` on `Model` and
`Compiled` returns the crossings (time, condition index and text, the state by column name) as
NumPy arrays and as a DataFrame, equal bit for bit to `motus simulate --crossings FILE.csv`;
the pendulum's period from its crossings equals the closed form and `analyze()`'s period.

The binary is $MOTUS_BIN, else target/debug/motus of the workspace: missing, the tests fail.
"""

import csv
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest
from scipy.special import ellipk

import motus

ROOT = pathlib.Path(__file__).resolve().parents[3]
PENDULUM = ROOT / "examples" / "pendulum-cylindrical.toml"
# one condition true when phi' turns negative (at phi's maxima), one when phi turns negative
RECORDED = ["phi' < 0", "phi < 0"]


@pytest.fixture(scope="module")
def motus_bin():
    path = pathlib.Path(os.environ.get("MOTUS_BIN", ROOT / "target" / "debug" / "motus"))
    assert path.is_file(), f"the motus binary is missing at {path}: build it (cargo build) or set MOTUS_BIN"
    return str(path)


def cli_crossings(motus_bin, tmp_path, *flags):
    """`motus simulate --crossings`: the header and the rows of the CSV, as text."""
    out = tmp_path / "crossings.csv"
    args = [motus_bin, "simulate", str(PENDULUM), "--quiet", "--out", str(tmp_path / "run.csv"), "--crossings", str(out)]
    for c in RECORDED:
        args += ["--record-when", c]
    done = subprocess.run([*args, *flags], capture_output=True, text=True, cwd=ROOT, timeout=600)
    assert done.returncode == 0, done.stderr
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("compiled", [False, True], ids=["Model", "Compiled"])
def test_crossings_equal_the_cli_csv(motus_bin, tmp_path, compiled):
    header, rows = cli_crossings(motus_bin, tmp_path, "--t-end", "12", "--set", "phi=2.5")
    m = motus.load(PENDULUM)
    runner = m.compile() if compiled else m
    r = runner.simulate(t_end=12, set={"phi": 2.5}, record_when=RECORDED)
    c = r.crossings
    # several crossings of each condition, in time order
    assert len(c) == len(rows) and len(rows) >= 6, rows
    assert set(c.condition) == set(RECORDED)
    assert np.all(np.diff(c.t) > 0)
    assert header == ["condition", *r.names] and c.names == r.names
    assert c.condition == [row[0] for row in rows]
    assert list(c.index) == [RECORDED.index(row[0]) for row in rows]
    assert c.index.dtype == np.int64
    for j, name in enumerate(c.names):
        # the CSV's numbers are Rust's shortest round-trip text: parsed, the same f64
        assert np.array_equal(c[name], np.array([float(row[j + 1]) for row in rows])), name
    df = c.to_pandas()
    assert list(df.columns) == header and len(df) == len(rows)
    assert list(df["condition"]) == c.condition
    assert np.array_equal(df["phi'"].to_numpy(), c["phi'"])
    # the crossings are rows of the run: phi' is ~0 at phi's maxima, phi ~0 at its zeros
    for cond, column in zip(RECORDED, ["phi'", "phi"]):
        at = np.array(c.condition) == cond
        assert np.all(np.abs(c[column][at]) < 1e-9), (cond, c[column][at])


def test_the_model_s_record_when_and_none():
    m = motus.from_toml(PENDULUM.read_text().replace("t_end = 10.0", "t_end = 10.0\nrecord_when = [\"phi < 0\"]"))
    c = m.simulate().crossings
    assert len(c) >= 3 and set(c.condition) == {"phi < 0"} and set(c.index) == {0}
    # a condition given here replaces the model's
    assert set(m.simulate(record_when="phi' < 0").crossings.condition) == {"phi' < 0"}
    none = motus.load(PENDULUM).simulate().crossings
    assert len(none) == 0 and none.names[0] == "t" and len(none.t) == 0


def test_pendulum_period_from_crossings_equals_the_closed_form_and_analyze():
    """(6.99g): the period of the pendulum theta'' + p^2*sin(theta) = 0 (6.67b), p^2 = g/l,
    from rest at theta0 is tau = 4*K(k)/p with k = sin(theta0/2) (K the complete elliptic
    integral of the first kind, scipy's ellipk(m) with m = k^2). The times phi turns negative
    are one period apart."""
    m = motus.load(PENDULUM)
    params = m.parameters
    phi0 = 0.5  # the model's [initial] (phi' = 0)
    closed = 4.0 * ellipk(math.sin(phi0 / 2) ** 2) / math.sqrt(params["g"] / params["l"])
    analyzed = m.analyze()
    period = analyzed["first_integral"]["period"]
    assert abs(period - closed) < 1e-9, (period, closed)
    r = m.simulate(t_end=30, record_when="phi < 0", rtol=1e-13, atol=1e-14)
    t = r.crossings.t
    # from rest at phi0 > 0, phi first reaches 0 a quarter period in, then once a period
    assert len(t) == int((30 - closed / 4) // closed) + 1, t
    assert abs(t[0] - closed / 4) < 1e-9, (t[0], closed / 4)
    spans = np.diff(t)
    assert np.max(np.abs(spans - closed)) < 1e-9, spans - closed
    assert np.max(np.abs(spans - period)) < 1e-9
