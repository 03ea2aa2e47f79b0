"""Bad input from Python: an exception naming the file, line and column of the first
error, with every diagnostic as the CLI prints them; bad arguments as ArgumentError."""

import pytest

import mobshift
from conftest import model

MODULE = model("mob", "module.yaml")
ENV = model("mob", "env-test.yaml")


def test_bad_module_names_the_position(cli, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(MODULE).read().replace("scale: ", "scale: big #", 1))
    line = next(i for i, s in enumerate(bad.read_text().splitlines(), 1) if s.startswith("scale:"))
    with pytest.raises(mobshift.InputError) as e:
        mobshift.read_module(str(bad))
    err = e.value
    assert (err.file, err.line, err.col) == (str(bad), line, 8)
    assert "scale" in err.message and "big" in err.message
    assert str(err).startswith(f"{bad}:{line}:8: ")
    assert err.position == f"{bad}:{line}:8"
    p = cli(["simulate", bad, "--env", ENV, "--quiet"], check=False)
    assert p.returncode == 1 and p.stderr.rstrip("\n") == err.text


def test_missing_file():
    with pytest.raises(mobshift.InputError) as e:
        mobshift.read_env("/nonexistent/env.yaml")
    assert e.value.file == "/nonexistent/env.yaml" and e.value.line == 0


def test_wrong_kind(tmp_path):
    with pytest.raises(mobshift.InputError) as e:
        mobshift.read_env(MODULE)  # a module file read as an environment
    assert e.value.file == MODULE and e.value.line > 0 and "environment" in e.value.message
    env = mobshift.read_env(ENV)
    with pytest.raises(mobshift.ArgumentError, match="a module file is needed"):
        mobshift.simulate(env, env)


def test_bad_arguments():
    with pytest.raises(mobshift.ArgumentError, match="not a whole number of steps"):
        mobshift.simulate(MODULE, ENV, duration=10.2)
    with pytest.raises(mobshift.ArgumentError, match=r"dt must be in \(0, 60\]"):
        mobshift.simulate(MODULE, ENV, duration=60, dt=0)
    with pytest.raises(ValueError, match="warm-up"):
        mobshift.run(MODULE, ENV, duration="5min")  # the default warm-up is 10 min
    with pytest.raises(mobshift.ArgumentError, match="not a duration"):
        mobshift.simulate(MODULE, ENV, duration="3 fortnights")
    with pytest.raises(mobshift.ArgumentError, match="spring"):
        mobshift.simulate(MODULE, ENV, duration=60, spring=(1, 2))


def test_bad_scenario_names_the_position(tmp_path):
    bad = tmp_path / "scen.yaml"
    bad.write_text("kind: scenario\nname: s\ncommands:\n  - at: 10\n    command: explode\n")
    with pytest.raises(mobshift.InputError) as e:
        mobshift.run(MODULE, ENV, scenario=str(bad), duration="11min")
    assert e.value.file == str(bad) and e.value.line >= 4 and e.value.col > 0
