"""A/B timing of the momentum sweep in one process (``python3 -m benchmarks.ab OLD_TREE [CALLS]``).

Timings of separate runs on this shared machine scatter by +-20 %, far more than a change to the sweep's
inner loop is worth. This benchmark imports a second copy of sphv from OLD_TREE (a ``git worktree`` of
the older commit; its ``sphv`` package is copied to a temporary folder as ``sphv_old``, which works
because sphv's modules import each other relatively). It then calls the old and the new gather sweep in
turn on the same particles, ``CALLS`` times each (default 60), alternating which one goes first. It
checks that the two give the same bits, and prints per case the best and median times and the median of
the pairs' new/old ratios. That median is the figure to quote: a drift of the machine's speed hits both
calls of a pair alike. The cases are a jittered quintic lattice in 2D with and without the (r, z) axis
term (120 x 120) and in 3D with and without the corrected gradient (24^3), and the 3D lattice unjittered
(as a substrate at rest is: its shell of neighbours at exactly the support). They run the stress and
velocity-gradient terms only, so a change in the per-pair overhead shows most. Use one thread
(``NUMBA_NUM_THREADS=1``) unless the change is about threading. The old copy compiles into its own
cache on its first run.
"""
from __future__ import annotations

import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def copy_package(tree: Path, name: str) -> None:
    """``tree``'s sphv package importable as ``name`` (copied to a temporary folder; sphv's modules import
    each other relatively, so the copy is a package of its own, with its own numba cache)."""
    dst = Path(tempfile.gettempdir()) / f"sphv_ab_{name}"
    src = tree / "sphv"
    if not (src / "__init__.py").is_file():
        raise SystemExit(f"benchmarks.ab: {tree} has no sphv package (expected {src}/__init__.py)")
    # copy2 keeps the files' times, so numba's cache of the copy stays valid from one run to the next
    shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__"), copy_function=shutil.copy2,
                    dirs_exist_ok=True)
    sys.path.insert(0, str(dst))


def _old_package(tree: Path):
    copy_package(tree, "sphv_old")
    import sphv_old.mechanics.momentum as old
    return old


def _case(dim, n, axis, corrected, jitter=0.05):
    from sphv.kernels import KERNELS
    from sphv.neighbours import Domain, build
    from sphv.pairs import box_of
    from sphv.particles import lattice
    k = KERNELS["quintic"]
    h = 1.0
    pts = lattice([0.0] * dim, [float(n)] * dim, 1.0)
    N = pts.shape[0]
    rng = np.random.default_rng(0)
    x = np.zeros((N, 3))
    x[:, :dim] = pts + jitter * rng.standard_normal((N, dim))
    v = 0.01 * rng.standard_normal((N, 3))
    rho = 1.0 + 0.01 * rng.random(N)
    sig = 0.01 * rng.standard_normal((N, 6))
    B = None
    if corrected:
        B = np.zeros((N, 6))
        B[:, :3] = 1.0 + 0.01 * rng.random((N, 3))
    nl = build(x, 1.04 * k.support * h)
    out = (np.zeros((N, 3)), np.zeros((N, 9)), np.zeros(N))
    args = (box_of(Domain.open().length, dim), x, v, np.ones(N), rho, sig, B, N, nl.off, nl.nbr, k.kid, h,
            k.norm(dim, h) / h ** (dim + 1), None, None, None, None, *out, None, None)
    return args, (np.zeros((N, 2)) if axis else None), out, N


def main(argv):
    if not argv:
        raise SystemExit("usage: python3 -m benchmarks.ab OLD_TREE [CALLS]")
    old = _old_package(Path(argv[0]).resolve())
    calls = int(argv[1]) if len(argv) > 1 else 60
    import sphv.mechanics.momentum as new
    for dim, n, axis, corrected, jitter in ((2, 120, True, False, 0.05), (2, 120, False, False, 0.05),
                                            (3, 24, False, False, 0.05), (3, 24, False, True, 0.05),
                                            (3, 24, False, False, 0.0)):
        args, axis_q, out, N = _case(dim, n, axis, corrected, jitter)
        got = {}
        for name, mod in (("old", old), ("new", new)):
            mod.momentum_sweep(*args, axis_q=axis_q)
            got[name] = [a.copy() for a in out]
        same = all(np.array_equal(a, b) for a, b in zip(got["old"], got["new"]))
        ts = {"old": [], "new": []}
        for r in range(calls):
            for name in (("old", "new") if r % 2 == 0 else ("new", "old")):
                mod = old if name == "old" else new
                t = time.perf_counter()
                mod.momentum_sweep(*args, axis_q=axis_q)
                ts[name].append(time.perf_counter() - t)
        o, w = np.array(ts["old"]), np.array(ts["new"])
        print(f"{dim}D{' (r, z) axis term' if axis else ''}{' corrected' if corrected else ''}"
              f"{', unjittered' if jitter == 0 else ''}, {N} particles: "
              f"old best {o.min() * 1e3:.2f} / median {np.median(o) * 1e3:.2f} ms, new best {w.min() * 1e3:.2f} / "
              f"median {np.median(w) * 1e3:.2f} ms; new / old, median of the pairs: {np.median(w / o):.3f}; "
              f"same bits: {same}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
