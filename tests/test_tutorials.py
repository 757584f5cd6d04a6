"""The tutorials' commands, run as written: every ```bash and ```python block of docs/tutorials/*.md, page by
page in the order of the tutorials' index, in one working folder (a later lesson reads an earlier one's run),
and the README's Python example.  A block that fails fails the test with its output: a tutorial that no longer
works is a defect of the code or of the page."""
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TUTORIALS = ROOT / "docs" / "tutorials"
FENCE = re.compile(r"^```(bash|python)\n(.*?)^```", re.M | re.S)


def blocks(page: Path):
    """The page's runnable blocks, (language, code), in order."""
    return FENCE.findall(page.read_text())


def order():
    """The tutorial pages in the order the index lists them."""
    names = re.findall(r"\]\(([a-z-]+\.md)\)", (TUTORIALS / "index.md").read_text())
    return [TUTORIALS / n for n in dict.fromkeys(names)]


def _workdir(tmp_path):
    """A folder laid out as the repository's root for the commands: materials/ and docs/tutorials/."""
    shutil.copytree(ROOT / "materials", tmp_path / "materials")
    shutil.copytree(TUTORIALS, tmp_path / "docs" / "tutorials")
    return tmp_path


def run_block(lang, code, cwd, timeout=900):
    cmd = ["bash", "-euo", "pipefail", "-c", code] if lang == "bash" else [sys.executable, "-c", code]
    # one numba thread a process, as every test runs (tests/conftest.py): beside the other xdist worker, numba's
    # default two threads a process oversubscribe the two cores and its parallel regions wait on each other
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True, env=dict(os.environ, COLUMNS="150", NUMBA_NUM_THREADS="1"))
    try:
        out, _ = proc.communicate(timeout=timeout)
    finally:
        try:                                   # whatever the block left in the background (a Dask scheduler)
            os.killpg(proc.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
    return proc.returncode, out


def test_every_tutorial_page_is_listed_and_has_commands():
    pages = order()
    assert sorted(pages) == sorted(p for p in TUTORIALS.glob("*.md") if p.name != "index.md")
    for p in pages:
        assert any(lang == "bash" for lang, _ in blocks(p)), f"{p.name} has no command to run"


def test_the_tutorials_run_as_written(tmp_path):
    cwd = _workdir(tmp_path)
    for page in order():
        for k, (lang, code) in enumerate(blocks(page)):
            rc, out = run_block(lang, code, cwd)
            assert rc == 0, f"{page.name}, block {k + 1} ({lang}) exited {rc}:\n{code}\n--- output ---\n{out[-4000:]}"
            if page.name == "writing-a-scene.md" and "bad-scene.yaml" in code:
                # the bad input's message: the file, the key, the unit, and exit code 2 (no traceback)
                assert "bad-scene.yaml" in out and "drop.velocity" in out and "code 2" in out, out
                assert "Traceback" not in out
    assert (cwd / "runs" / "first" / "summary.json").is_file()
    assert (cwd / "runs" / "tutorial-speeds-cluster" / "sweep.csv").is_file()


def test_the_readme_python_example_runs(tmp_path):
    text = (ROOT / "README.md").read_text()
    code = [c for lang, c in FENCE.findall(text) if lang == "python"]
    assert len(code) == 1, "the README has one short Python example"
    cwd = _workdir(tmp_path)
    rc, out = run_block("python", code[0], cwd)
    assert rc == 0, out
    assert "spread" in out
