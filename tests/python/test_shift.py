"""A SHIFT run from Python traces the same transitions as `mobshift shift --trace`, the
same text to the last digit (times at %.17g), and a bad program names its position."""

import os

import pytest

import mobshift
from conftest import SOURCE, assert_same_text, model

PROGRAMS = os.path.join(SOURCE, "tests", "shift", "programs")


def cli_trace(cli, tmp_path, args):
    path = tmp_path / "trace.jsonl"
    cli(["shift"] + args + ["--trace", path, "--quiet"])
    return path.read_text()


def test_ball_located(cli, tmp_path):
    """The README's example: event location, bounces at located instants."""
    ball = os.path.join(PROGRAMS, "ball.hs")
    text = cli_trace(cli, tmp_path, [ball, "--semantics", "located", "--step", "0.01",
                                     "--until", "3"])
    r = mobshift.shift.run(ball, semantics="located", step=0.01, until=3)
    assert_same_text(r.trace_text, text, "trace")
    assert len(r.trace) > 0
    assert r.time == 3
    assert r.trace[0]["type"] and "from" in r.trace[0]
    r.world.close()


def test_road_defines_and_continue_sweep(cli, tmp_path):
    """The road of models/shift/road.hs with -DN=50, the continue sweep, 2000 steps."""
    road = model("shift", "road.hs")
    text = cli_trace(cli, tmp_path, [road, "-DN=50", "--step", "0.01", "--steps", "2000",
                                     "--sweep", "continue"])
    r = mobshift.shift.run(road, defines=["N=50"], step=0.01, steps=2000, sweep="continue")
    assert_same_text(r.trace_text, text, "trace")
    assert len(r.trace) > 100
    assert r.transitions == r.world.transitions
    r.world.close()


def test_native_mob_module(cli, tmp_path):
    """Three C-implemented MOB modules watched by a SHIFT supervisor (--module, --env)."""
    prog = os.path.join(PROGRAMS, "mob_line.hs")
    mod, env = model("mob", "module.yaml"), model("mob", "env-test.yaml")
    text = cli_trace(cli, tmp_path, [prog, "--module", mod, "--env", env, "--step", "0.5",
                                     "--until", "300"])
    r = mobshift.shift.run(prog, module=mod, env=env, step=0.5, until=300)
    assert_same_text(r.trace_text, text, "trace")
    w = r.world
    assert "Module" in w.types and len(w.ids("Module")) == 3
    w.close()


def test_bytecode_equals_native():
    """code='bytecode' and code='native' (when a compiler is there) trace the same."""
    ball = os.path.join(PROGRAMS, "ball.hs")
    a = mobshift.shift.run(ball, code="bytecode", until=2)
    try:
        b = mobshift.shift.run(ball, code="native", until=2)
    except mobshift.MobshiftError as e:
        pytest.skip(f"no C compiler for native code: {e}")
    assert_same_text(a.trace_text, b.trace_text, "trace")


def test_source_error_names_its_position(cli, tmp_path):
    bad = tmp_path / "bad.hs"
    bad.write_text("type Ball {\n  output number x;\n  flow default { x' = y; };\n}\n")
    p = cli(["shift", bad], check=False)
    assert p.returncode == 1
    with pytest.raises(mobshift.InputError) as e:
        mobshift.shift.run(str(bad))
    assert (e.value.file, e.value.line, e.value.col) == (str(bad), 3, 18)
    assert "continuous" in e.value.message
    # every diagnostic, as the CLI prints them (its last line counts them)
    assert e.value.text.splitlines() == p.stderr.splitlines()[:-1]


def test_zeno_is_a_run_error():
    with pytest.raises(mobshift.RunError) as e:
        mobshift.shift.run(os.path.join(PROGRAMS, "zeno.hs"), until=10)
    assert "Zeno" in str(e.value) or "zeno" in str(e.value).lower()
