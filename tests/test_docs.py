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


#: every page a user reads for commands
PAGES = ("README.md", "benchmarks/README.md", *(str(p.relative_to(ROOT)) for p in sorted((ROOT / "docs").glob("*.md"))))
#: the subcommands whose first argument is a case
CASE_ARGUMENT = {"run", "show-config", "reference", "sweep", "clock-study"}


def _commands():
    """(page, subcommand, the words after it) of every `evapsph ...` in a page's code."""
    for page in PAGES:
        text = (ROOT / page).read_text()
        code = "\n".join(re.findall(r"```[a-z]*\n(.*?)```", text, flags=re.S) + re.findall(r"`([^`\n]+)`", text))
        for line in code.splitlines():
            for m in re.finditer(r"\bevapsph ([a-z][a-z-]*)([^|#`]*)", line):
                yield page, m.group(1), m.group(2).split()


def test_every_documented_command_option_and_case_exists():
    import argparse

    from evapsph.cli import parser
    from evapsph.config import builtin_cases

    subparsers = next(a for a in parser()._actions if isinstance(a, argparse._SubParsersAction)).choices
    cases = set(builtin_cases())
    seen, bad = 0, []
    for page, command, words in _commands():
        if command not in subparsers:
            if command in ("is", "and", "the"):  # prose: "evapsph is ..."
                continue
            bad.append(f"{page}: unknown command evapsph {command}")
            continue
        seen += 1
        options = {s for a in subparsers[command]._actions for s in a.option_strings}
        for w in words:
            opt = w.split("=", 1)[0].rstrip(",;.)")
            if opt.startswith("--") and opt not in options:
                bad.append(f"{page}: evapsph {command} has no option {opt}")
        first = next((w for w in words if not w.startswith("-")), None)
        if command in CASE_ARGUMENT and first and re.fullmatch(r"[a-z0-9]+(-[a-z0-9]+)+", first.rstrip(",;.)")):
            if first.rstrip(",;.)") not in cases:
                bad.append(f"{page}: evapsph {command} {first}: no such case")
    assert seen > 20 and not bad, bad


def test_every_case_the_readme_lists_exists():
    from evapsph.config import builtin_cases

    table = (ROOT / "README.md").read_text().split("## Cases", 1)[1].split("\n## ", 1)[0]
    named = set(re.findall(r"^\| `([a-z0-9-]+)`", table, flags=re.M)) | set(re.findall(r", `([a-z0-9-]+)` \|", table))
    assert len(named) >= 10 and named <= set(builtin_cases()), named - set(builtin_cases())
