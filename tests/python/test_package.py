"""The package as users get it: installed offline with pip, the example script, and the
cost of a run from Python against the CLI's."""

import os
import resource
import shutil
import subprocess
import sys
import time

import mobshift
from conftest import SOURCE, model


def test_pip_install_offline(tmp_path):
    """`pip install --no-build-isolation` of a copy of python/ (the source tree is left
    untouched: setuptools writes its build files beside the sources) into a --target
    dir; the installed package imports and runs with MOBSHIFT_LIB."""
    src = tmp_path / "src"
    shutil.copytree(os.path.join(SOURCE, "python"), src,
                    ignore=shutil.ignore_patterns("__pycache__", "*.egg-info", "build"))
    target = tmp_path / "site"
    p = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation",
                        "--no-index", "--no-deps", "--quiet", "--target", str(target), str(src)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert (target / "mobshift" / "__init__.py").exists()
    code = ("import mobshift, sys; r = mobshift.simulate(sys.argv[1], sys.argv[2], duration=10);"
            "print(mobshift.__file__, r.steps)")
    env = dict(os.environ, PYTHONPATH=str(target), MOBSHIFT_LIB=mobshift.library_path)
    q = subprocess.run([sys.executable, "-c", code, model("mob", "module.yaml"),
                        model("mob", "env-test.yaml")], capture_output=True, text=True,
                       env=env, cwd=str(tmp_path))
    assert q.returncode == 0, q.stderr
    assert q.stdout.startswith(str(target)) and q.stdout.split()[1] == "20"


def test_missing_library_is_a_clear_import_error(tmp_path):
    env = dict(os.environ, MOBSHIFT_LIB=str(tmp_path / "nowhere.so"),
               PYTHONPATH=os.path.join(SOURCE, "python"))
    p = subprocess.run([sys.executable, "-c", "import mobshift"], capture_output=True,
                       text=True, env=env)
    assert p.returncode == 1 and "libmobshift.so not found" in p.stderr
    assert "MOBSHIFT_LIB" in p.stderr


def test_demo_script(tmp_path):
    """examples/python/demo.py runs (10 min of the demo case): the summary, the surge
    line, and a plot or the note that matplotlib is missing."""
    p = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", "demo.py"),
                        "--duration", "10min", "--plot", str(tmp_path / "surge.png")],
                       capture_output=True, text=True, cwd=str(tmp_path),
                       env=dict(os.environ, MOBSHIFT_LIB=mobshift.library_path))
    assert p.returncode == 0, p.stderr
    assert "600 s simulated, dt 0.5 s, 1200 steps" in p.stdout
    assert "surge: LF" in p.stdout
    try:
        import matplotlib  # noqa: F401

        assert (tmp_path / "surge.png").exists()
    except ImportError:
        assert "matplotlib is not installed: no plot" in p.stdout


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def test_cost_against_the_cli(cli, tmp_path):
    """A DP run of 40 min (4800 steps; the 3-hour figure is in docs/python.md) costs from
    Python what it costs the CLI writing its files: the process CPU of each, bound
    generously (a loaded CI machine) at 1.5 x the CLI's + 0.2 s."""
    mod, env = model("mob", "module.yaml"), model("mob", "env-ss5.yaml")
    c0 = children_cpu()
    cli(["run", mod, "--env", env, "--duration", "40min", "--quiet", "--out", tmp_path / "o"])
    cli_cpu = children_cpu() - c0
    p0 = time.process_time()
    r = mobshift.run(mod, env, duration="40min")
    py_cpu = time.process_time() - p0
    assert r.steps == 4800
    assert py_cpu <= 1.5 * cli_cpu + 0.2, f"Python {py_cpu:.3f} s CPU, CLI {cli_cpu:.3f} s"
