"""Drop-impact benchmark (``sphv bench impact``): the preview run of ``sphv run`` (the built-in
seed scene at 150 m/s; ``--quick``: 8 particles per diameter instead of 12), its wall time per
stage, the impact stage's particle-steps per second and evaluations per second, and the pair-loop
ceiling (../shared/bench/pairloop_ceiling.py) on a lattice of the same particle count, timed in
the same process, as the yardstick.  Results: ``OUT/impact.json``."""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path


from .conduction import _ceiling, ceiling_rate


def main(quick=False, out=Path("reports/bench")):
    from sphv.impact import run_scene
    from sphv.particles import lattice
    from sphv.scene import explain, load_scene
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ppd = 8 if quick else 12
    sc = load_scene(None, material=Path(__file__).resolve().parents[1] / "materials" / "36NHTU.yaml",
                    overrides={"drop.particles_per_diameter": ppd})
    ex = explain(sc)
    # the ceiling on a lattice of about the run's particle count, timed just before and just after the run
    # (the shared machine's speed drifts over a minute; the ratio takes the mean of the two)
    side = int(round(ex["particles"] ** (1 / 3)))
    ceil, _ = _ceiling()
    xc = lattice([0, 0, 0], [side] * 3, 1.0)
    rate_before = ceiling_rate(ceil, xc, 5)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summ = run_scene(sc, Path(tmp) / "run", quiet=True)
        total = time.perf_counter() - t0
    n = summ["particles"]
    rate_after = ceiling_rate(ceil, xc, 5)
    rate_ceiling = 0.5 * (rate_before + rate_after)
    evals = 2 * summ["impact_steps"]                     # Heun: two evaluations a step
    res = {"particles_per_diameter": ppd, "particles": n, "impact_steps": summ["impact_steps"],
           "impact_simulated_ns": summ["impact_time_s"] * 1e9, "thermal_simulated_ns": (summ["thermal_time_s"] or 0) * 1e9,
           "wall_impact_s": summ["wall_s"]["impact"], "wall_thermal_s": summ["wall_s"]["thermal"],
           "wall_total_s": total, "impact_particle_steps_per_s": summ["impact_particle_steps_per_s"],
           "impact_particle_evaluations_per_s": n * evals / summ["wall_s"]["impact"],
           "ceiling_particle_sweeps_per_s": rate_ceiling, "ceiling_before_after": [rate_before, rate_after],
           "ratio_evaluations_to_ceiling": n * evals / summ["wall_s"]["impact"] / rate_ceiling,
           "estimate_s": ex["cost_estimate_s"], "energy_error_max": summ["energy_error_max"]}
    (out / "impact.json").write_text(json.dumps(res, indent=1))
    print(f"preview run, {n} particles ({ppd} per diameter), quarter 3D:")
    print(f"  impact stage: {summ['impact_steps']} steps to {res['impact_simulated_ns']:.1f} ns in "
          f"{res['wall_impact_s']:.1f} s = {res['impact_particle_steps_per_s']:.3g} particle-steps/s "
          f"({res['impact_particle_evaluations_per_s']:.3g} particle-evaluations/s, "
          f"{res['ratio_evaluations_to_ceiling']:.2f} of the pair-loop ceiling {rate_ceiling:.3g}/s)")
    print(f"  thermal stage: {res['thermal_simulated_ns']:.0f} ns in {res['wall_thermal_s']:.2f} s "
          f"({100 * res['wall_thermal_s'] / max(res['wall_impact_s'], 1e-9):.1f} % of the impact stage's cost)")
    print(f"  total wall {total:.1f} s (estimate from sphv explain: {ex['cost_estimate_s']:.0f} s)")
    return res
