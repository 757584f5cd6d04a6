"""The 2D elastic-plastic Taylor bar of PySPH's own example, rebuilt in sphv (``sphv bench bar``).

PySPH 1.0b2 ``examples/solid_mech/taylor_bar.py``: a 7.6 x 25.4 mm steel bar (21 x 67 = 1 407
particles at dx = 0.384848 mm), rho 7850 kg/m^3, G 80 GPa, Y0 0.6 GPa, Mie-Gruneisen c0 3630 m/s,
s 1.8, Gamma0 1.81, Wendland C2 with h = 2 dx, Monaghan alpha = beta = 0.5, XSPH 0.5, 2 000 fixed
steps of 1 ns with two evaluations a step (Heun here), at 200 m/s onto a rigid frictionless wall
(here the symmetry plane y = 0, the mirror of which is exactly that wall).

Reported: wall time of the stepping (compile excluded: one warm-up step first), with 1 and 2
threads, pair visits per second of the momentum sweep, and the bar's final height (the Taylor
test's answer, to see that the runs compared did the same thing).  The issue that asked for this
measured PySPH at 24.5-25.4 s (1 thread) and 14.1 s (2 threads) on this machine.

**The peer in the same run.**  With ``SPHV_PYSPH`` naming a Python that has PySPH 1.0b2 (``pip install
pysph==1.0b2`` in a virtual environment: Cython, compyle, cyarray, mako), the peer's own example is run
too (``python -m pysph.examples.solid_mech.taylor_bar --tf 2e-6 --disable-output``, ``--openmp`` with
OMP_NUM_THREADS for 2 threads; its "Run took" seconds, which leave out its code generation and
compilation), ROUNDS times per thread count, alternating with sphv's half-pair bar, and the median of the
pairs' ratios is quoted: this shared machine's speed drifts by a factor of 1.5 within minutes (2026-12-17:
PySPH 45.0, 42.9, 27.8 s in one half hour), so only a ratio of neighbouring runs means anything.  The peer's
example also carries its 80 rigid plate particles, which sphv replaces by the mirror plane.  Results:
``OUT/bar.json``.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .common import echo, save, threads

DX = 0.384848e-3
STEEL = {"name": "PySPH Taylor-bar steel", "density": "7850 kg/m^3", "heat_capacity": "460 J/(kg*K)",
         "conductivity": "50 W/(m*K)", "shear_modulus": "80 GPa", "youngs_modulus": "200 GPa",
         "yield_stress": "0.6 GPa", "sound_speed": "3630 m/s", "hugoniot_slope": 1.8, "gruneisen": 1.81}


def solver(pair_loop="gather"):
    from sphv.boundaries import Symmetry
    from sphv.kernels import KERNELS
    from sphv.materials import material_from_dict
    from sphv.neighbours import Domain
    from sphv.particles import make_particles
    from sphv.registry import REGISTRY
    from sphv.solver import Solver
    steel = material_from_dict(STEEL, "<benchmarks/bar.py>")
    i, j = np.meshgrid(np.arange(21), np.arange(67), indexing="ij")
    x = np.c_[(i.ravel() - 10) * DX, (j.ravel() + 0.5) * DX]
    p = make_particles(x, DX ** 2, [steel], 0, 300.0, 2)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 1] = -200.0
    kern = KERNELS["wendland2"]
    h = 2.0 * DX
    dom = Domain.open()
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 2, dom, [steel], eos="mie-gruneisen", alpha=0.5, beta=0.5,
                                              xsph=0.5, pair_loop=pair_loop)
    return Solver(p, [mech], kernel=kern, h=h, domain=dom, phase="none", integrator="heun",
                  symmetry=[Symmetry(1, 0.0, "lo")])


#: PySPH 1.0b2's wall time for this bar on this machine (the issue that asked for it: 24.5-25.4 s with 1
#: thread, 14.1 s with 2), used when no PySPH is at hand to time in the same run
PEER_S = {1: 24.95, 2: 14.1}


#: the environment variable naming a Python with PySPH 1.0b2, the peer's example's arguments, and how many
#: alternating pairs of runs (peer, sphv) are timed per thread count
PEER_ENV = "SPHV_PYSPH"
PEER_ARGS = ["-m", "pysph.examples.solid_mech.taylor_bar", "--tf", "2e-6", "--disable-output"]
ROUNDS = 3


def peer_seconds(python, nthreads, workdir):
    """PySPH's own Taylor-bar example, 2 000 steps of 1 ns: the seconds its solver loop took ("Run took")."""
    cmd = [python, *PEER_ARGS, "-d", str(workdir)] + (["--openmp"] if nthreads > 1 else [])
    env = {**os.environ, "OMP_NUM_THREADS": str(nthreads)}
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=workdir, timeout=3600)
    found = re.search(r"Run took:\s*([0-9.eE+-]+)", done.stdout + done.stderr)
    if done.returncode or not found:
        tail = (done.stdout + done.stderr).strip().splitlines()[-3:]
        raise RuntimeError(f"the peer's run failed ({' '.join(cmd)}, exit {done.returncode}): {' | '.join(tail)}")
    return float(found.group(1))


def _sphv_bar(nthreads, loop, steps):
    """(the stepping's wall time, the solver after it): sphv's bar, one warm-up step excluded."""
    with threads(nthreads) as used:
        s = solver(loop)
        s.run(1e-9, dt=1e-9)                        # warm-up: compiled (or loaded from the cache)
        t0 = time.perf_counter()
        s.run((steps + 1) * 1e-9, dt=1e-9)
        return time.perf_counter() - t0, s, used


def peer_interleaved(python, steps=2000, thread_counts=(1, 2), rounds=ROUNDS):
    """Per thread count: the peer's and sphv's (half-pair) times, run alternately, and the median of the
    pairs' ratios peer / sphv (the figure to quote: both runs of a pair see the machine alike)."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for t in thread_counts:
            peer_seconds(python, t, tmp)                # warm-up: its code generated and compiled
            ps, ss = [], []
            for r in range(rounds):
                for who in (("peer", "sphv") if r % 2 == 0 else ("sphv", "peer")):
                    if who == "peer":
                        ps.append(peer_seconds(python, t, tmp))
                    else:
                        ss.append(_sphv_bar(t, "half", steps)[0])
            rows.append({"threads": t, "peer_s": ps, "sphv_half_s": ss,
                         "ratio_median": float(np.median(np.array(ps) / np.array(ss)))})
    return rows


def run(steps=2000, thread_counts=(1, 2), repeats=5):
    from sphv.particles import lattice
    from .conduction import _ceiling, ceiling_rate
    ceil, path = _ceiling()
    xc = lattice([0.0] * 3, [30.0] * 3, 1.0)
    out = {"particles": 21 * 67, "steps": steps, "dt_s": 1e-9, "ceiling": path, "runs": []}
    for t, loop in ((t, loop) for t in thread_counts for loop in ("gather", "half")):
        wall, s, used = _sphv_bar(t, loop, steps)
        with threads(used):
            row = {"threads": used, "pair_loop": loop, "wall_s": wall, "step_s": wall / steps,
                   "pair_visits_per_s": 2 * steps * s.nl.n_pairs / wall,
                   "evaluations_per_s": 2 * steps * s.p.n_real / wall,
                   "final_height_mm": float(s.p.real("x")[:, 1].max() + 0.5 * DX) * 1e3,
                   "energy_error": s.energy_error(), "peer_s": PEER_S.get(used),
                   "speedup_vs_peer": PEER_S[used] / wall if used in PEER_S else None}
            if ceil is not None:
                row["ceiling_loops_per_s"] = ceiling_rate(ceil, xc, repeats)
                row["ratio_to_ceiling"] = row["evaluations_per_s"] / row["ceiling_loops_per_s"]
        out["runs"].append(row)
    return out


def main(quick=False, out=Path("reports/bench")):
    steps = 200 if quick else 2000
    rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%S"), **run(steps=steps)}
    for row in rec["runs"]:
        echo(row)
    python = os.environ.get(PEER_ENV)
    if python and not quick:
        rec["peer_measured"] = peer_interleaved(python, steps)
        for row in rec["peer_measured"]:
            echo(row)
    save(out, "bar", rec)
    return rec


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
