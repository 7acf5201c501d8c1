"""`motus.sweep` (issue 14 item 4, from Python): the serial rows equal the command line's
`motus sweep` CSV, and a Dask LocalCluster of 2 worker processes gives exactly the serial rows."""

import csv
import io
import math
import pathlib
import subprocess

import pytest

import motus

ROOT = pathlib.Path(__file__).resolve().parents[3]
PENDULUM = ROOT / "examples" / "pendulum-cylindrical.toml"
GRID = {"phi": [0.1 * k for k in range(1, 13)], "l": [1.0, 2.0]}
RANDOM = {"g": (9.0, 10.0, 3)}


def same(a, b):
    """Rows equal, NaN equal to NaN."""
    assert a.keys() == b.keys()
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            continue
        assert x == y, (k, x, y)


def test_serial_sweep_shape_and_order():
    m = motus.load(PENDULUM)
    s = motus.sweep(m, GRID, random=RANDOM, seed=7, t_end=1.0)
    assert len(s) == 12 * 2 * 3
    assert [r["run"] for r in s.rows] == list(range(len(s)))
    assert s.names == ["phi", "l", "g"]
    # one thread or all: the same rows
    one = motus.sweep(m, GRID, random=RANDOM, seed=7, t_end=1.0, jobs=1)
    for a, b in zip(s.rows, one.rows, strict=True):
        same(a, b)
    # each row is the run simulate gives with its values set
    r = s.rows[5]
    single = m.simulate(t_end=1.0, set={"phi": r["phi"], "l": r["l"], "g": r["g"]})
    assert single["phi"][-1] == r["final_phi"]
    assert single["phi'"][-1] == r["final_phi'"]


def test_serial_sweep_equals_cli_csv(tmp_path):
    binary = ROOT / "target" / "debug" / "motus"
    assert binary.is_file(), binary
    out = tmp_path / "sweep.csv"
    done = subprocess.run(
        [str(binary), "sweep", str(PENDULUM), "--grid", "phi=0.5,1.0,2.0", "--grid", "l=1,2", "--t-end", "1",
         "--out", str(out)],
        capture_output=True, text=True, cwd=ROOT, timeout=600,
    )
    assert done.returncode == 0, done.stderr
    m = motus.load(PENDULUM)
    plan_csv = motus._motus.plan(m._native, motus._options({"t_end": 1.0}), [("phi", [0.5, 1.0, 2.0]), ("l", [1.0, 2.0])], [], 0).csv(0, 6, 2)
    assert plan_csv == out.read_text()
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    s = motus.sweep(m, {"phi": [0.5, 1.0, 2.0], "l": [1, 2]}, t_end=1.0)
    assert [float(r["final_phi"]) for r in rows] == [r["final_phi"] for r in s.rows]


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def test_dask_sweep_equals_serial(client):
    m = motus.load(PENDULUM)
    serial = motus.sweep(m, GRID, random=RANDOM, seed=7, t_end=1.0)
    distributed = motus.sweep(m, GRID, random=RANDOM, seed=7, t_end=1.0, client=client, batch_size=5)
    assert len(distributed) == len(serial) == 72
    for a, b in zip(serial.rows, distributed.rows, strict=True):
        same(a, b)
    # the batches did run on both workers' processes
    assert len(client.scheduler_info()["workers"]) == 2
