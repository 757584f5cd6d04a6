"""The test suite compiles sphv's terms with ``SPHV_INLINE=never`` (tests/conftest.py), the runs and the
benchmarks with numba's inlining (``always``, the default): both flavours must give the same bits, or the
suite would be checking other numbers than the ones the study computes (sphv.jit).  Here the study's term
set (3D, the quintic, Monaghan's dissipation, artificial stress, XSPH, the fused conduction, mirror
ghosts) through both momentum sweeps, gather and half-pair, compiled each way, each flavour in a process
of its own on one numba cache folder: the second compiles its own code (its own cache files, sphv._cache)
instead of loading the first's."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

import sphv.jit
from tests.test_halfpair import _sweeps

ROOT = Path(__file__).resolve().parents[1]

_ARGS = (11, 300, 3, "quintic", "monaghan", False, True, True, True, True)
_RUN = f"""
import sys, numpy as np
import sphv.jit
assert sphv.jit.INLINE == sys.argv[1], sphv.jit.INLINE
from tests.test_halfpair import _sweeps
from sphv.mechanics.halfpair import _momentum_sweep_half
out, _ = _sweeps{_ARGS!r}
np.savez(sys.argv[2], **{{f"{{mode}}.{{k}}": a for mode, d in out.items() for k, a in d.items()}})
st = _momentum_sweep_half.stats
print(sum(st.cache_hits.values()), sum(st.cache_misses.values()))
"""


def test_both_inline_flavours_give_the_same_bits(tmp_path):
    assert sphv.jit.INLINE == os.environ["SPHV_INLINE"]
    res = {}
    cache = tmp_path / "numba_cache"
    for flavour in ("always", "never"):          # each compiled in a process of its own, on one empty cache
        f = tmp_path / f"{flavour}.npz"
        env = dict(os.environ, SPHV_INLINE=flavour, NUMBA_NUM_THREADS="1", NUMBA_CACHE_DIR=str(cache))
        r = subprocess.run([sys.executable, "-c", _RUN, flavour, str(f)], cwd=ROOT, env=env, capture_output=True,
                           text=True, timeout=900)
        assert r.returncode == 0, r.stderr[-2000:]
        assert r.stdout.split() == ["0", "1"], (flavour, r.stdout)       # the half sweep compiled, not loaded
        with np.load(f) as z:
            res[flavour] = {k: z[k] for k in z.files}
    assert res["always"].keys() == res["never"].keys() and len(res["never"]) == 12
    for k, a in res["always"].items():
        assert k.endswith("de_visc") or np.abs(a).max() > 0.0, k      # every output but the viscosity's is exercised
        assert np.array_equal(a, res["never"][k]), k
    half = sorted(p.name for p in cache.rglob("halfpair._momentum_sweep_half-*.nbi"))
    assert len(half) == 2 and sum(p.endswith(".inline-never.nbi") for p in half) == 1, half


def test_an_unknown_flavour_is_named_and_the_default_used():
    r = subprocess.run([sys.executable, "-c", "import sphv.jit as j; print(j.INLINE)"], cwd=ROOT,
                       env=dict(os.environ, SPHV_INLINE="sometimes"), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout.strip() == "always", r.stderr
    assert "SPHV_INLINE='sometimes'" in r.stderr and "always, never" in r.stderr
