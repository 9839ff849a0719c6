"""Every Python example of the README and the user guide runs as written."""
import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
DOCS = ("README.md", "docs/user-guide.md")


def _blocks():
    for doc in DOCS:
        text = (ROOT / doc).read_text()
        for k, code in enumerate(re.findall(r"```python\n(.*?)```", text, flags=re.S)):
            yield pytest.param(code, id=f"{doc}#{k + 1}")


def test_the_docs_have_examples():
    assert len(list(_blocks())) >= 2


@pytest.mark.parametrize("code", list(_blocks()))
def test_python_example_runs_as_written(code, tmp_path):
    env = dict(os.environ, NUMBA_NUM_THREADS="1", MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True,
                       timeout=1800)  # a hang guard, not a speed bound
    assert p.returncode == 0, p.stderr[-3000:]
