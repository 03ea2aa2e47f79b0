"""Fixtures of the Python package's tests: the package from the source tree (or the one
installed), the CLI to compare with, the shipped models.

Environment (set by CTest, tests/CMakeLists.txt): MOBSHIFT_LIB (the built
libmobshift.so), MOBSHIFT_CLI (the built mobshift), MOBSHIFT_SOURCE_DIR (the sources)."""

import csv
import io
import os
import subprocess
import sys

import pytest

SOURCE = os.environ.get("MOBSHIFT_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SOURCE, "python"))

import mobshift  # noqa: E402  (after the path)


def model(*parts):
    """A shipped file: model('mob', 'module.yaml')."""
    return os.path.join(SOURCE, "models", *parts)


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI: cli(args) -> CompletedProcess (text, captured)."""
    path = os.environ.get("MOBSHIFT_CLI") or os.path.join(SOURCE, "build", "bin", "mobshift")
    if not os.path.exists(path):
        pytest.skip(f"no CLI at {path} (set MOBSHIFT_CLI)")

    def run(args, check=True):
        p = subprocess.run([path] + [str(a) for a in args], capture_output=True, text=True,
                           cwd=SOURCE)
        if check and p.returncode != 0:
            raise AssertionError(f"mobshift {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}")
        return p

    run.path = path
    return run


def read_csv(path):
    """A CSV file as (header, rows of str fields)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def g10(x):
    """A double as the CLI prints it in its CSV files (printf %.10g)."""
    return "%.10g" % x


def assert_table_equal(table, path):
    """Every field of the CLI's CSV file equals the Python value printed as the CLI
    prints it: the same header, the same rows, the same digits."""
    header, rows = read_csv(path)
    assert table.header() == header
    assert len(table) == len(rows), f"{path}: {len(rows)} rows, Python {len(table)}"
    cols = list(table.columns.values())
    for i, row in enumerate(rows):
        got = [g10(c[i]) for c in cols]
        if got != row:
            bad = [(header[j], row[j], got[j]) for j in range(len(row)) if row[j] != got[j]]
            raise AssertionError(f"{path} row {i + 2}: {bad[:5]}")


def csv_text(rows):
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(rows)
    return out.getvalue()


def assert_same_text(got, want, what="text"):
    """got == want, or an error naming the first line that differs (pytest's own diff of
    two long texts can take minutes)."""
    if got == want:
        return
    a, b = got.splitlines(), want.splitlines()
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            raise AssertionError(f"{what}: line {i + 1} differs:\n  python: {x}\n  cli:    {y}")
    raise AssertionError(f"{what}: {len(a)} lines from Python, {len(b)} from the CLI")
