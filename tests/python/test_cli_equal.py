"""The Python results equal the CLI's files bit for bit, as far as the files carry bits.

The CLI prints its time series and summaries with printf's %.10g and its transition
times with %.17g (every bit of a double). So the strongest check these files allow is
made: every field of every CSV file equals the Python double printed with %.10g — the
same header, the same number of rows, the same digits — the transition log is the same
text (%.17g: the times to the bit), and the standard output is the same characters.
The Python doubles themselves are compared at full precision with a world stepped by
hand in test_world.py, and tests/eval/test_session.c compares the C API's columns bit
for bit with the library's outputs."""

import os

import pytest

import mobshift
from conftest import assert_same_text, assert_table_equal, g10, model, read_csv

MODULE = model("mob", "module.yaml")
SS5 = model("mob", "env-ss5.yaml")
SPRING = (1.2e6, 1.7e6, 1.5e10)


def test_simulate_equals_cli(cli, tmp_path):
    out = tmp_path / "sim"
    p = cli(["simulate", MODULE, "--env", SS5, "--duration", "10min", "--spring",
             "1.2e6,1.7e6,1.5e10", "--every", "3", "--quiet", "--out", out])
    r = mobshift.simulate(MODULE, SS5, duration="10min", spring=SPRING, every=3)
    assert_same_text(r.report, p.stdout, "stdout")
    assert_table_equal(r.tables["timeseries"], out / "timeseries.csv")
    header, rows = read_csv(out / "summary.csv")
    assert header == ["output", "unit", "mean", "std", "min", "max"]
    assert len(rows) == len(r.summary)
    for row, s in zip(rows, r.summary.values()):
        assert row == [s.name, s.unit] + [g10(s.values[f]) for f in ("mean", "std", "min", "max")]
    assert r.steps == 1200 and r.time == 600 and r.units["x"] == "m"
    assert r.transitions == []


def check_summary(r, path):
    header, rows = read_csv(path)
    assert header == ["metric", "unit", "value", "note"]
    assert [row[0] for row in rows] == list(r.summary)
    for row, s in zip(rows, r.summary.values()):
        assert row == [s.name, s.unit, g10(s.value), s.note]


def test_run_equals_cli(cli, tmp_path):
    """One module on DP through a thruster failure at 1 h (the shipped scenario)."""
    out = tmp_path / "dp"
    scen = model("mob", "scenario-thruster-failure.yaml")
    env = model("mob", "env-test.yaml")
    p = cli(["run", MODULE, "--env", env, "--scenario", scen, "--duration", "65min",
             "--warmup", "5min", "--every", "4", "--seed", "11", "--quiet", "--out", out])
    r = mobshift.run(MODULE, env, scenario=scen, duration="65min", warmup="5min", every=4,
                     seed=11)
    assert_same_text(r.report, p.stdout, "stdout")
    assert_table_equal(r.tables["timeseries"], out / "timeseries.csv")
    assert_same_text(r.transitions_text, (out / "transitions.jsonl").read_text(), "transitions")
    assert any(t.get("name") == "fp1" and t["to"] == "stopped" for t in r.transitions)
    check_summary(r, out / "summary.csv")
    assert r.summary["event_1_time"].value == 3600
    assert r.seed == 11


def test_run_mob_equals_cli(cli, tmp_path):
    """The MOB of three modules through the first 32 min of the shipped scenario (a
    thruster of m2 stops at 30 min)."""
    out = tmp_path / "mob"
    mob = model("mob", "mob-3.yaml")
    scen = model("mob", "scenario-mob-ss5.yaml")
    p = cli(["run", mob, "--env", SS5, "--scenario", scen, "--duration", "32min", "--warmup",
             "60", "--every", "7", "--quiet", "--out", out])
    r = mobshift.run(mob, SS5, scenario=scen, duration="32min", warmup=60, every=7)
    assert_same_text(r.report, p.stdout, "stdout")
    names = sorted(f[:-4] for f in os.listdir(out) if f.endswith(".csv") and f != "summary.csv")
    assert sorted(r.tables) == names == ["bridge_1", "bridge_2", "module_m1", "module_m2",
                                         "module_m3"]
    for name in names:
        assert_table_equal(r.tables[name], out / f"{name}.csv")
    assert_same_text(r.transitions_text, (out / "transitions.jsonl").read_text(), "transitions")
    check_summary(r, out / "summary.csv")
    assert "module_m2.x" in r.columns and r.units["bridge_1.rel_lateral"] == "m"


def test_defaults_are_the_clis(cli):
    """No duration, dt, warmup or seed given: the CLI's defaults (3 h, 0.5 s, 10 min, the
    file's seed), seen in the first line of the report."""
    r = mobshift.simulate(MODULE, model("mob", "env-calm.yaml"), every=10000)
    assert r.time == 10800 and r.steps == 21600 and r.seed == mobshift.read_env(
        model("mob", "env-calm.yaml")).seed
    assert ", dt 0.5 s, 21600 steps," in r.report


def test_pandas(tmp_path):
    pd = pytest.importorskip("pandas")
    r = mobshift.simulate(MODULE, SS5, duration=60, spring=SPRING)
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(r.columns)
    assert (df["x"].to_numpy() == r.columns["x"]).all() and df.attrs["units"]["psi"] == "rad"
    s = r.summary_frame()
    assert s.loc["x", "mean"] == r.summary["x"].mean
