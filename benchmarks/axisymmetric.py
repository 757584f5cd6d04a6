"""Axisymmetric benchmark (``sphv bench axisymmetric``): the seed's 150 m/s drop, impact stage only,
in (r, z) and in 2D plane strain, in one process: the particle-evaluations per second of each (the
cost of a particle's evaluation, which issue 12 compares: an (r, z) run should cost what a 2D run of
the same particle count costs, within 1.3x), their ratio, the steps each takes (the (r, z) step is
halved beside the axis: the ring's breathing mode), and the pair-loop ceiling
(benchmarks/ceiling.py) on a 2D lattice of the (r, z) run's particle count.  Two 2D
runs: at the same particles per diameter (``2d``: twice the particles, the full width) and at the
even resolution whose particle count is nearest the (r, z) run's (``2d_equal_count``: the issue's
comparison; a run's fixed costs per step, the time-step reductions, the splat measures, weigh more
on fewer particles, so equal n/D flatters the larger 2D run).  ``--quick``: 16 per diameter instead
of 32.  Results: ``OUT/axisymmetric.json``."""
from __future__ import annotations

import json
import tempfile
from pathlib import Path

from .conduction import _ceiling, ceiling_rate


def main(quick=False, out=Path("reports/bench")):
    import numpy as np

    from sphv.impact import run_scene
    from sphv.particles import lattice
    from sphv.scene import scene_from_dict
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    from sphv.scene import explain
    ppd = 16 if quick else 32
    res = {"particles_per_diameter": ppd}
    n_rz = explain(scene_from_dict({"geometry": "axisymmetric", "drop": {"particles_per_diameter": ppd}}))["particles"]
    ppd_eq = min(range(8, 2 * ppd + 1, 2), key=lambda q: abs(explain(scene_from_dict(
        {"geometry": "2d", "drop": {"particles_per_diameter": q}}))["particles"] - n_rz))
    res["particles_per_diameter_2d_equal_count"] = ppd_eq
    for key, geometry, q in (("axisymmetric", "axisymmetric", ppd), ("2d", "2d", ppd), ("2d_equal_count", "2d", ppd_eq)):
        sc = scene_from_dict({"geometry": geometry, "drop": {"particles_per_diameter": q},
                              "thermal_stage": {"enabled": False}})
        run_scene(scene_from_dict({"geometry": geometry, "drop": {"particles_per_diameter": 8},
                                   "thermal_stage": {"enabled": False}, "stop": {"max_time": "2 ns"}}),
                  Path(tempfile.mkdtemp()) / "warm", quiet=True)          # compile outside the timing
        with tempfile.TemporaryDirectory() as tmp:
            s = run_scene(sc, Path(tmp) / "run", quiet=True)
        n, steps, wall = s["particles"], s["impact_steps"], s["wall_s"]["impact"]
        res[key] = {"particles_per_diameter": q, "particles": n, "impact_steps": steps, "wall_impact_s": wall,
                         "particle_evaluations_per_s": n * 2 * steps / wall, "spread_factor_max": s["spread_factor_max"],
                         "impact_time_s": s["impact_time_s"]}
    ceil, _ = _ceiling()
    n = res["axisymmetric"]["particles"]
    side = int(round(np.sqrt(n)))
    rate = ceiling_rate(ceil, lattice([0, 0], [side, side], 1.0), 5) if ceil is not None else float("nan")
    a, b = res["axisymmetric"], res["2d"]
    res["ceiling_particle_sweeps_per_s_2d"] = rate
    res["cost_per_particle_evaluation_axisymmetric_over_2d"] = b["particle_evaluations_per_s"] / a["particle_evaluations_per_s"]
    c = res["2d_equal_count"]
    res["cost_per_particle_evaluation_axisymmetric_over_2d_equal_count"] = (c["particle_evaluations_per_s"]
                                                                           / a["particle_evaluations_per_s"])
    res["2d_equal_count_evaluations_to_ceiling"] = c["particle_evaluations_per_s"] / rate
    res["axisymmetric_evaluations_to_ceiling"] = a["particle_evaluations_per_s"] / rate
    res["2d_evaluations_to_ceiling"] = b["particle_evaluations_per_s"] / rate
    (out / "axisymmetric.json").write_text(json.dumps(res, indent=1))
    print(f"seed drop at 150 m/s, {ppd} per diameter, impact stage:")
    for g in ("axisymmetric", "2d", "2d_equal_count"):
        r = res[g]
        print(f"  {g:14s} {r['particles_per_diameter']:3d}/D {r['particles']:6d} particles, {r['impact_steps']} steps, "
              f"{r['wall_impact_s']:.1f} s: "
              f"{r['particle_evaluations_per_s']:.3g} particle-evaluations/s ({r['particle_evaluations_per_s'] / rate:.2f} "
              f"of the 2D pair-loop ceiling {rate:.3g}/s)")
    print(f"  cost of a particle evaluation, (r, z) / 2D: at equal particle count "
          f"{res['cost_per_particle_evaluation_axisymmetric_over_2d_equal_count']:.2f} (2D at {ppd_eq}/D), at equal "
          f"spacing {res['cost_per_particle_evaluation_axisymmetric_over_2d']:.2f}")
    return res
