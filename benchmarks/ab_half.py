"""A/B timing of the half-pair momentum sweep on real states (``python3 -m benchmarks.ab_half TREE_A TREE_B [CALLS]``).

:mod:`benchmarks.ab` times the gather sweep on synthetic lattices.  This one times
:func:`sphv.mechanics.halfpair.momentum_sweep_half` on the states of three runs: PySPH's Taylor bar
(benchmarks.bar, after 50 steps), the preview drop (quarter 3D, 12 per diameter) and the (r, z) drop at 32
per diameter (each after 150 steps), with every term those scenes switch on (dissipation, XSPH, the
fused conduction, surface tension's inputs).  The states are captured from the installed sphv; the two
codes compared are both imported as copies (``TREE_A/sphv`` as ``sphv_A``, ``TREE_B/sphv`` as ``sphv_B``,
each with its own numba cache), the named tuples of the terms rebuilt as each copy's own types.  Import
both sides the same way: a first version of this harness that called the installed code against a copy
read 0.72-0.81 for the same code on both sides (2026-12-17), a bias larger than any change it measured.
Check a harness with the same tree on both sides (``TREE_A = TREE_B``) first: it should read 1.00.

Prints, per state, both medians, the median of the pairs' B / A ratios (the figure to quote) and whether
the two give the same bits.  Use one thread (``NUMBA_NUM_THREADS=1``) unless the change is about threading.
"""
from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path

import numpy as np

from .ab import copy_package

ROOT = Path(__file__).resolve().parents[1]


def _copy(tree: Path, name: str):
    copy_package(tree, name)
    return importlib.import_module(name + ".mechanics.halfpair")


def _as(x, pkg):
    """A named tuple of the installed sphv as package ``pkg``'s own type (numba types them by class)."""
    t = type(x)
    if isinstance(x, tuple) and hasattr(t, "_fields") and t.__module__.startswith("sphv."):
        cls = getattr(importlib.import_module(pkg + t.__module__[4:]), t.__name__)
        return cls(*[_as(v, pkg) for v in x])
    return x


def states():
    """[(name, args, kwargs)] of the half-pair sweep's calls, captured from three runs of the installed sphv."""
    import sphv.mechanics.halfpair as hp
    from sphv.impact import build
    from sphv.scene import load_scene
    from sphv.solver import Solver
    from .bar import solver
    got = {}
    orig = hp.momentum_sweep_half

    def capture(*a, **k):
        got["call"] = (a, k)
        return orig(*a, **k)
    hp.momentum_sweep_half = capture
    out = []
    try:
        s = solver("half")
        s.run(50e-9, dt=1e-9)
        out.append(("Taylor bar", *got["call"]))
        for name, ov in (("quarter 3D, 12/D", {"drop.particles_per_diameter": 12}),
                         ("(r, z), 32/D", {"drop.particles_per_diameter": 32, "geometry": "axisymmetric"})):
            sc = load_scene(None, material=ROOT / "materials" / "36NHTU.yaml", overrides=ov)
            p, mods, kw, _ = build(sc)
            sv = Solver(p, mods, **kw)
            for _ in range(150):
                sv.step(sv.stable_dt())
            out.append((name, *got["call"]))
    finally:
        hp.momentum_sweep_half = orig
    return out


def main(argv):
    if len(argv) < 2:
        raise SystemExit("usage: python3 -m benchmarks.ab_half TREE_A TREE_B [CALLS]")
    mods = {"sphv_A": _copy(Path(argv[0]).resolve(), "sphv_A"), "sphv_B": _copy(Path(argv[1]).resolve(), "sphv_B")}
    calls = int(argv[2]) if len(argv) > 2 else 40
    for name, a, k in states():
        args = {pkg: (tuple(_as(x, pkg) for x in a), {kk: _as(v, pkg) for kk, v in k.items()}) for pkg in mods}
        outs = {}
        for pkg, mod in mods.items():
            aa = [x.copy() if isinstance(x, np.ndarray) else x for x in args[pkg][0]]
            mod.momentum_sweep_half(*aa, **args[pkg][1])            # compiled (or loaded) here
            outs[pkg] = [x for x in aa if isinstance(x, np.ndarray)]
        same = all(np.array_equal(u, w, equal_nan=True) for u, w in zip(outs["sphv_A"], outs["sphv_B"]))
        ts = {pkg: [] for pkg in mods}
        for r in range(calls):
            for pkg in (("sphv_A", "sphv_B") if r % 2 == 0 else ("sphv_B", "sphv_A")):
                t = time.perf_counter()
                mods[pkg].momentum_sweep_half(*args[pkg][0], **args[pkg][1])
                ts[pkg].append(time.perf_counter() - t)
        ta, tb = np.array(ts["sphv_A"]), np.array(ts["sphv_B"])
        print(f"{name}: A median {np.median(ta) * 1e3:.2f} ms, B median {np.median(tb) * 1e3:.2f} ms; B / A, median "
              f"of the pairs: {np.median(tb / ta):.3f}; same bits: {same}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
