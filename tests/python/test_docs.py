"""docs/python.md's examples run as they are, from the source root."""

import contextlib
import io
import os
import re

import pytest

from conftest import SOURCE

DOC = os.path.join(SOURCE, "docs", "python.md")
BLOCKS = re.findall(r"```python\n(.*?)```", open(DOC).read(), re.S)


@pytest.mark.parametrize("i", range(len(BLOCKS)))
def test_example_runs(i, monkeypatch):
    monkeypatch.chdir(SOURCE)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(BLOCKS[i], f"{DOC} example {i + 1}", "exec"), {})
    assert out.getvalue()


def test_there_are_examples():
    assert len(BLOCKS) >= 5
