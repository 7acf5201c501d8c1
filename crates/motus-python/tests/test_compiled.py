"""`Model.compile()` (issue 14, the per-run overhead): a `Compiled` whose `simulate` and `rhs`
give exactly what `Model.simulate` / `Model.rhs` give at the same settings, without deriving or
compiling again (`compilations` counts the compilations; no timing here), in the explicit and
the mass-matrix form and with [constraints]; picklable for Dask.
"""

import pathlib
import pickle

import numpy as np
import pytest

import motus

ROOT = pathlib.Path(__file__).resolve().parents[3]


def example(name):
    return str(ROOT / "examples" / f"{name}.toml")


def assert_same_runs(a, b):
    assert a.names == b.names
    assert len(a) > 1
    for name in a.names:
        # bit for bit: the same compiled system, rebound, computes the same numbers
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)
    assert a.stop == b.stop
    assert a.stats == b.stats


@pytest.mark.parametrize(
    "name, form, sets",
    [
        ("pendulum-cylindrical", "explicit", [{}, {"phi": 2.5}, {"l": 3.0, "phi'": 0.4}]),
        ("double-pendulum", "mass-matrix", [{}, {"l1": 1.5, "m2": 2.0}, {"g": 1.62}]),
        ("bead-hoop-implicit", None, [{}, {"a": 0.8}, {"Omega": 3.0}]),
    ],
)
def test_compiled_runs_equal_fresh_runs_and_compile_once(name, form, sets):
    m = motus.load(example(name))
    c = m.compile(form)
    assert c.is_mass_matrix == (form == "mass-matrix")
    assert c.compilations == 0
    for values in sets:
        settings = dict(t_end=1.0, dt=0.05, set=values)
        assert_same_runs(c.simulate(**settings), m.simulate(form=form, **settings))
    assert c.compilations == 1


def test_a_stop_condition_is_kept_by_the_compiled_system():
    c = motus.load(example("pendulum-cylindrical")).compile()
    stops = [c.simulate(t_end=10, set={"phi": phi0}, stop_when="phi < 0").stop for phi0 in (0.5, 1.0, 2.0)]
    assert [s[:2] for s in stops] == [("phi < 0", 0)] * 3
    # a quarter period of phi'' = -(g/l) sin(phi) (6.67b) grows with the amplitude
    assert stops[0][2] < stops[1][2] < stops[2][2]
    assert c.compilations == 1


def test_compiled_rhs_equals_the_models_and_reuses_the_compiled_system():
    m = motus.load(example("double-pendulum"))
    c = m.compile("mass-matrix")
    c.simulate(t_end=0.1)
    y = np.array([0.3, -0.2, 0.5, 0.1])
    for l1 in (1.0, 2.0):
        f = c.rhs(set={"l1": l1})
        np.testing.assert_array_equal(f(0.0, y), m.rhs(form="mass-matrix", set={"l1": l1})(0.0, y))
        del f  # gives its system back to the pool
    assert c.compilations == 1
    with pytest.raises(ValueError, match="y has 3 entries, not the 4 of the state"):
        c.rhs()(0.0, y[:3])


def test_a_compiled_model_pickles_and_compiles_where_it_is_unpickled():
    c = motus.load(example("pendulum-cylindrical")).compile("explicit")
    c.simulate(t_end=0.5)
    d = pickle.loads(pickle.dumps(c))
    assert d.compilations == 0 and not d.is_mass_matrix
    assert_same_runs(d.simulate(t_end=0.5, set={"phi": 1.0}), c.simulate(t_end=0.5, set={"phi": 1.0}))


def test_compiled_settings_errors_carry_the_diagnostic():
    c = motus.load(example("pendulum-cylindrical")).compile()
    with pytest.raises(motus.ModelError, match="did you mean `phi`"):
        c.simulate(set={"ph": 1.0})
    with pytest.raises(TypeError, match="unknown setting"):
        c.simulate(tend=1.0)
