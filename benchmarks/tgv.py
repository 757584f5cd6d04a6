"""The 2D Taylor-Green vortex, Re = 100 (``sphv bench tgv``): accuracy against cost for each
pair-dissipation kind, with and without particle shifting (the set-up and the error measures are
those of the verification case R2, verification/cases/taylor_green.py).

Reported at t_end: L1 = mean | |u| - |u_exact| | / mean |u_exact|, the kinetic-energy ratio to the
exact one, steps and wall time per step.  Issue 11's goal: L1 <= 2 % at 50 x 50, <= 1 % at
100 x 100, kinetic energy within 2 % at t = 2.  Results: ``OUT/tgv.json``.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

from .common import echo, save

#: name -> (dissipation spec, regularisation spec, taylor_green's other options)
COMBOS = {"none": ({"model": "none"}, "none", {}), "monaghan": ({"model": "monaghan"}, "none", {}),
          "riemann": ({"model": "riemann"}, "none", {}),
          "riemann-acoustic": ({"model": "riemann", "limiter": False}, "none", {}),
          "none+shifting": ({"model": "none"}, {"model": "shifting"}, {}),
          "monaghan+shifting": ({"model": "monaghan"}, {"model": "shifting"}, {}),
          "riemann+shifting": ({"model": "riemann"}, {"model": "shifting"}, {}),
          "riemann(U*)+shifting": ({"model": "riemann", "continuity": True}, {"model": "shifting"}, {}),
          "riemann(reconstructed)+shifting, corrected, pairwise viscosity": (
              {"model": "riemann", "reconstruction": "linear"}, {"model": "shifting"},
              {"gradient": "corrected", "viscosity": "pairwise"}),
          # R2's goal combination: the reconstructed jump, the shift without its velocity correction, the
          # corrected gradient, the pair Laplacian
          "riemann(reconstructed)+shifting(uncorrected), corrected, pairwise viscosity": (
              {"model": "riemann", "reconstruction": "linear"}, {"model": "shifting", "correct": False},
              {"gradient": "corrected", "viscosity": "pairwise"})}


def main(quick=False, out=Path("reports/bench")):
    from verification.cases.taylor_green import taylor_green
    sizes, t_end = ((25,), 0.5) if quick else ((25, 50), 2.0)
    for _, (d, r, kw) in COMBOS.items():               # compile each combination once, outside the timings
        taylor_green(8, d, r, t_end=0.01, **kw)
    rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%S"), "t_end": t_end, "runs": []}
    for name, (diss, reg, kw) in COMBOS.items():
        for n in sizes:
            err, s, wall = taylor_green(n, diss, reg, t_end, **kw)
            row = {"combination": name, "n": n, "L1": err["L1"], "kinetic_energy_ratio": err["kinetic_energy_ratio"],
                   "energy_error": err["energy"], "regularisation_energy": err["regularisation_energy"],
                   "steps": s.stats.steps, "wall_s": wall, "step_s": err["step_s"]}
            rec["runs"].append(row)
            echo(row)
    save(out, "tgv", rec)
    return rec


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
