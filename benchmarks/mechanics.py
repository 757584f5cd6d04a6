"""Mechanics benchmark (``sphv bench mechanics``).

A 3D block of 47^3 = 103 823 particles of 36NHTU at 1380 K (cubic spline, h = 1.3 dx, ~75
neighbours), small random velocities, neighbour list built once (its rebuild is timed apart).
Step time, particle-steps per second, with 1 and 2 threads, for scenes that switch modules on:

    conduction        pairwise conduction only
    fluid             mechanics without strength (EOS + Newtonian viscosity), no conduction
    solid             mechanics with the elastic-plastic solid (radial return), no conduction
    thermo-mechanics  solid mechanics + pairwise conduction + the enthalpy phase model
    solid-riemann     the solid with the riemann pair dissipation instead of Monaghan's (cost ratio)
    solid-half, thermo-mechanics-half   the same with each pair evaluated once (pair_loop: half)

as a ratio to the pair-loop ceiling's sweep (benchmarks/ceiling.py) timed in the same process, each step right
after a ceiling sweep (the median of the pairs' ratios: ``interleaved``; target for the full
thermo-mechanical step: >= 0.3 with 2 threads), the same against the ceiling's loop compiled without
fastmath as sphv's are (``*_ratio_strict``: benchmarks.conduction.strict_sweep), and the memory per particle (particle arrays plus the
neighbour list) in bytes.  Results: ``OUT/mechanics.json``.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from .common import echo, save, threads
from .conduction import _ceiling, _median_time, ceiling_sweep, interleaved


#: the scenes timed; "-half": the same with each pair evaluated once (pair_loop: half)
KINDS = ("conduction", "fluid", "solid", "thermo-mechanics", "solid-riemann", "solid-half", "thermo-mechanics-half")


def _scene(kind, p, kern, h, mats):
    from sphv.neighbours import Domain
    from sphv.registry import REGISTRY
    from sphv.solver import Solver
    dom = Domain.open()
    mods = []
    phase = "none"
    half = kind.endswith("-half")
    kind = kind.removesuffix("-half")
    if kind in ("fluid", "solid", "thermo-mechanics", "solid-riemann"):
        diss = REGISTRY.get("dissipation", "riemann")() if kind == "solid-riemann" else None
        mods.append(REGISTRY.get("mechanics", "seed")(kern, h, 3, dom, mats, eos="mie-gruneisen",
                                                        strength=kind != "fluid", dissipation=diss,
                                                        pair_loop="half" if half else "gather"))
    if kind in ("conduction", "thermo-mechanics"):
        mods.append(REGISTRY.get("thermal", "pairwise")(kern, h, 3, dom))
    if kind == "thermo-mechanics":
        phase = "enthalpy"
    return Solver(p, mods, kernel=kern, h=h, domain=dom, phase=phase, integrator="euler")


def run(nside=47, repeats=5):
    import numba

    from sphv.kernels import KERNELS
    from sphv.particles import lattice, make_particles
    from verification.cases.common import seed_material
    steel, _ = seed_material()
    dx = 1e-7
    rng = np.random.default_rng(0)
    x = lattice([0.0] * 3, [nside * dx] * 3, dx)
    x += 0.01 * dx * rng.standard_normal(x.shape)
    n = x.shape[0]
    kern = KERNELS["cubic"]
    h = 1.3 * dx
    ceil, path = _ceiling()
    out = {"particles": n, "ceiling": path, "runs": [], "memory_bytes_per_particle": {}}
    solvers = {}
    for kind in KINDS:
        p = make_particles(x, dx ** 3, [steel], 0, 1380.0, 3)
        p["v"] = rng.normal(0.0, 1.0, (n, 3))
        s = _scene(kind, p, kern, h, [steel])
        solvers[kind] = s
        arrays = sum(a.nbytes for a in s.p.fields.values())
        out["memory_bytes_per_particle"][kind] = {"arrays": arrays / n,
                                                  "neighbour_list": (s.nl.nbr.nbytes + s.nl.off.nbytes) / n}
    t0 = time.perf_counter()
    solvers["solid"].rebuild()
    out["neighbour_rebuild_s"] = time.perf_counter() - t0
    for count in sorted({1, min(2, numba.get_num_threads())}):
        with threads(count) as used:
            row = {"threads": used}
            cfn = ceiling_sweep(ceil, x / dx) if ceil is not None else None
            sfn = ceiling_sweep(ceil, x / dx, strict=True) if ceil is not None else None
            tcs, tss = [], []
            for kind, s in solvers.items():
                dt = 1e-16
                s.step(dt)                       # warm (compiled, caches filled)
                if cfn is None:
                    ts = _median_time(lambda: s.step(dt), repeats)
                else:                            # each step timed right after a ceiling sweep (interleaved)
                    ratio, ts, tc = interleaved(cfn, lambda: s.step(dt), repeats)
                    row[f"{kind}_ratio"] = ratio
                    tcs.append(tc)
                    # and against the same loop compiled without fastmath, as sphv's loops are
                    row[f"{kind}_ratio_strict"], _, tsc = interleaved(sfn, lambda: s.step(dt), repeats)
                    tss.append(tsc)
                row[f"{kind}_step_s"] = ts
                row[f"{kind}_steps_per_s"] = n / ts
            if tcs:
                row["ceiling_loops_per_s"] = n / float(np.median(tcs))
                row["ceiling_strict_loops_per_s"] = n / float(np.median(tss))
            out["runs"].append(row)
    return out


def main(quick=False, out=Path("reports/bench")):
    rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%S")}
    print("3D step time with modules switched on and off ...", flush=True)
    rec.update(run(nside=30 if quick else 47))
    for row in rec["runs"]:
        echo(row)
    print("memory per particle (bytes):", json.dumps(rec["memory_bytes_per_particle"]))
    print(f"neighbour rebuild: {rec['neighbour_rebuild_s']:.3f} s")
    save(out, "mechanics", rec)
    return rec


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
