"""Plug-ins from outside sphv (tests/plugins_demo.py: a kernel, an EOS, a dissipation model and a
verification case registered through the public API, no edit of sphv), run in a process of their
own with a numba cache directory of their own: their types must not enter the cache index of
sphv's sweeps that every other run reads (sphv._cache)."""
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_plugins_in_their_own_process():
    env = dict(os.environ, NUMBA_CACHE_DIR=str(ROOT / ".numba_plugins_cache"))
    r = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(ROOT / "tests" / "plugins_demo.py")],
                       cwd=ROOT, env=env, capture_output=True, text=True, timeout=1200)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]
    assert re.search(r"\b7 passed", r.stdout), r.stdout[-2000:]
