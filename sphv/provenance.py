"""Where and when a result was made: the machine, the package versions and the source revision, recorded
beside every verification report and benchmark so that a number on the documentation site names the run
that wrote it."""
from __future__ import annotations

import os
import platform
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def git_revision(root: Path = ROOT) -> str | None:
    """The checkout's commit (with ``+dirty`` when tracked files differ from it); None outside a git tree."""
    try:
        rev = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=root, capture_output=True, text=True,
                             timeout=10)
        if rev.returncode != 0:
            return None
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, timeout=10).stdout.strip()
        return rev.stdout.strip() + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def machine() -> dict:
    """CPU model, cores, numba's thread pool and compile flavour, Python and numba versions, the system."""
    import numba

    from .jit import INLINE
    cpu = platform.processor() or ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "numba_threads": numba.config.NUMBA_NUM_THREADS, "inline": INLINE,
            "python": platform.python_version(), "numba": numba.__version__, "system": platform.platform(),
            "revision": git_revision()}
