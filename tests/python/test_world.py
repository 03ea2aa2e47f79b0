"""Worlds stepped from Python: the same doubles as the runs (full precision, not the
CSV's ten digits), variables read and written by type, id and name, and lookups of what
is not there raising with the name."""

import numpy as np
import pytest

import mobshift
from conftest import model

MODULE = model("mob", "module.yaml")
ENV = model("mob", "env-test.yaml")
SPRING = (1.2e6, 1.7e6, 1.5e10)


def stepped_rows(w, n):
    """The output row at t = 0 and after each of n steps."""
    names = w.output_names()
    rows = [list(w.outputs().values())]
    for _ in range(n):
        w.step()
        rows.append(list(w.outputs().values()))
    return names, np.array(rows)


def test_simulate_world_is_the_run_to_the_bit():
    r = mobshift.simulate(MODULE, ENV, duration=100, spring=SPRING)
    with mobshift.World.simulate(MODULE, ENV, spring=SPRING) as w:
        names, rows = stepped_rows(w, 200)
        assert names == list(r.columns) and w.output_units() == r.units
        for j, n in enumerate(names):
            assert np.array_equal(rows[:, j], r.columns[n]), n
        assert w.time == 100.0


def test_run_world_is_the_run_to_the_bit():
    scen = model("mob", "scenario-drive-off.yaml")
    r = mobshift.run(MODULE, ENV, scenario=scen, duration=60, warmup=0)
    with mobshift.World.run(MODULE, ENV, scenario=scen) as w:
        names, rows = stepped_rows(w, 120)
        assert names == list(r.columns)
        for j, n in enumerate(names):
            assert np.array_equal(rows[:, j], r.columns[n]), n
        assert w.mode("Thruster", 0) == "running"
        assert len(w.ids("Thruster")) == 8


def test_get_set_by_name():
    with mobshift.World.simulate(MODULE, ENV) as w, mobshift.World.simulate(MODULE, ENV) as v:
        assert w.hash == v.hash
        assert w.get("Module", 0, "x") == 0.0 and w["Module", 0, "env_scale"] == 1.0
        w.set("Module", 0, "X_ext", 5e6)  # a push north in body axes (heading 0)
        w.step(40), v.step(40)
        assert w.get("Module", 0, "x") > v.get("Module", 0, "x") + 0.01
        assert w.hash != v.hash
        assert w["Module", 0, "X_ext"] == 5e6
        w["Module", 0, "X_ext"] = 0.0
        assert "x" in w.vars("Module") and "Module" in w.types
        assert w.transitions > 0 and w.time == 20.0


def test_lookup_errors_name_what_is_missing():
    with mobshift.World.simulate(MODULE, ENV) as w:
        with pytest.raises(mobshift.LookupFailed, match="no type 'Boat'"):
            w.get("Boat", 0, "x")
        with pytest.raises(mobshift.LookupFailed, match="no live Module with id 3"):
            w.get("Module", 3, "x")
        with pytest.raises(mobshift.LookupFailed, match="no variable 'speed'"):
            w.set("Module", 0, "speed", 1)
        with pytest.raises(KeyError):
            w.ids("Boat")


def test_world_trace_and_run_until():
    with mobshift.World.run(MODULE, ENV, scenario=model("mob", "scenario-thruster-failure.yaml")) as w:
        w.trace()
        w.run_until("1h")
        w.step(2)
        recs = w.trace_records()
        assert w.time == 3601.0
        assert any(r["type"] == "Thruster" and r["to"] == "stopped" for r in recs)
        assert w.mode("Thruster", 0) == "stopped"


def test_same_seed_same_bits_other_seed_other():
    a = mobshift.simulate(MODULE, ENV, duration=60, seed=7)
    b = mobshift.simulate(MODULE, ENV, duration=60, seed=7)
    c = mobshift.simulate(MODULE, ENV, duration=60, seed=8)
    assert all(np.array_equal(a.columns[k], b.columns[k]) for k in a.columns)
    assert not np.array_equal(a.columns["zeta"], c.columns["zeta"])
