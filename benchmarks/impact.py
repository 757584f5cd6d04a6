"""Drop-impact benchmark (``sphv bench impact``): the preview run of ``sphv run`` (the built-in
seed scene at 150 m/s; ``--quick``: 8 particles per diameter instead of 12), its wall time per
stage, the impact stage's particle-steps per second and evaluations per second, and the pair-loop
ceiling (benchmarks/ceiling.py) on a lattice of the same particle count, timed in
the same process, as the yardstick: before and after the run, and interleaved with it (one ceiling
sweep every EVERY steps; the median of the blocks' ratios, which the machine's drift over the run
does not move); and against the ceiling's loop compiled without fastmath, as sphv's loops are
(benchmarks.conduction.strict_sweep); and its half-pair momentum sweep alone, on one call's copied state,
against both (what the step would reach if it did nothing else).  Results: ``OUT/impact.json``."""
from __future__ import annotations

import json
import math
import tempfile
import time
from pathlib import Path


import numpy as np

from .conduction import _ceiling, ceiling_rate, ceiling_sweep, interleaved

#: impact steps between two interleaved ceiling sweeps
EVERY = 100
#: the half-pair momentum sweep's call whose arguments are kept and timed alone after the run (the preview
#: at 12/D calls it ~2 900 times, at 8/D ~1 900)
SWEEP_CALL = 1000


def own_list_ceiling(ceil, solver):
    """(the ceiling's sweep on the run's own particles and lists now as a zero-argument callable, its
    candidates per real particle): the same arithmetic as on its lattice, but over the pairs the run's
    evaluations sweep (the lists cut to 1.04 x the support, mirror ghosts as neighbours), the ceiling's
    cubic stretched to the run kernel's support.  A run's evaluations per second over this sweep's rate
    is the cost of its physics per listed pair; over the lattice's, that times the cost of its lists."""
    nl = solver._nl_cut if solver._nl_cut is not None else solver.nl
    p = solver.p
    mech = next(m for m in solver.modules if getattr(m, "kernel", None) is not None and hasattr(m, "h"))
    nr, n = p.n_real, p.n
    off = np.concatenate([nl.off, np.full(n - nr, nl.off[-1], dtype=nl.off.dtype)])   # ghosts: no row
    x = np.ascontiguousarray(p.x[:n], dtype=np.float64)
    rng = np.random.default_rng(0)
    m = np.ones(n)
    sig, q = rng.random((n, 6)), rng.random((n, 3))
    acc, de = np.zeros((n, 3)), np.zeros(n)
    hc = mech.h * mech.kernel.support / 2.0          # the ceiling's cubic reaches 2 hc

    def run():            # compiled already: the lattice's sweep (ceiling_sweep) has the same types
        ceil.sweep(x, m, m, sig, q, off, nl.nbr, hc, acc, de)
    return run, nl.off[nr] / max(nr, 1)


def sweep_alone(args, sweep, cfn, sfn, n_lattice, repeats=20):
    """(particle-evaluations/s of the half-pair momentum sweep alone on ``args`` over the ceiling's sweeps/s,
    the same over the strict ceiling's): each call timed right after a sweep of that ceiling on the lattice
    (benchmarks.conduction.interleaved), the medians of the ratios; NaN without ``args`` (the run made fewer
    calls)."""
    if args is None:
        return float("nan"), float("nan")
    n_real = args[7]                                 # the sweep's n_real argument
    fn = lambda: sweep(*args)                        # noqa: E731
    fn()
    per = n_real / n_lattice                         # rate ratio = (n_real / t_sweep) / (n_lattice / t_ceiling)
    return interleaved(cfn, fn, repeats)[0] * per, interleaved(sfn, fn, repeats)[0] * per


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
    # interleaved as the mechanics benchmark is: every EVERY steps of the impact stage one ceiling sweep is
    # timed, and that block's particle-evaluations per second is divided by the rate of the sweep just
    # before it; the median of the blocks' ratios is quoted (the sweeps' own time is taken out of the wall)
    from sphv.solver import Solver
    cfn = ceiling_sweep(ceil, xc)
    sfn = ceiling_sweep(ceil, xc, strict=True)      # the same loop compiled without fastmath, as sphv's are
    blocks, own, cands, strict = [], [], [], []
    state = {"t": None, "evals": 0, "ceiling_s": 0.0, "rate": None, "own_rate": None, "strict_rate": None}
    orig_step = Solver.step

    def step(self, dt):
        orig_step(self, dt)
        if not self.moves:
            return
        state["evals"] += self.integrator.evaluations
        if state["evals"] >= self.integrator.evaluations * EVERY or state["t"] is None:
            now = time.perf_counter()
            if state["t"] is not None:
                rate = self.p.n_real * state["evals"] / (now - state["t"])
                blocks.append(rate / state["rate"])
                own.append(rate / state["own_rate"])
                strict.append(rate / state["strict_rate"])
            s0 = time.perf_counter()
            sfn()
            c0 = time.perf_counter()
            cfn()
            c1 = time.perf_counter()
            ofn, nc = own_list_ceiling(ceil, self)
            c2 = time.perf_counter()
            ofn()
            c3 = time.perf_counter()
            cands.append(nc)
            state.update(t=c3, evals=0, rate=len(xc) / (c1 - c0), own_rate=self.p.n_real / (c3 - c2),
                         strict_rate=len(xc) / (c0 - s0), ceiling_s=state["ceiling_s"] + c3 - s0)
    Solver.step = step
    # the momentum sweep alone: one call's arguments copied, to be timed after the run between the two ceilings
    import copy

    import sphv.mechanics.halfpair as halfpair
    orig_half = halfpair._momentum_sweep_half
    kept = {"calls": 0}

    def half(*args):
        kept["calls"] += 1
        if kept["calls"] == SWEEP_CALL:
            kept["args"] = copy.deepcopy(args)
        return orig_half(*args)
    halfpair._momentum_sweep_half = half
    try:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            summ = run_scene(sc, Path(tmp) / "run", quiet=True)
            total = time.perf_counter() - t0
    finally:
        Solver.step = orig_step
        halfpair._momentum_sweep_half = orig_half
    alone, alone_strict = sweep_alone(kept.get("args"), orig_half, cfn, sfn, len(xc))
    summ["wall_s"]["impact"] -= state["ceiling_s"]
    total -= state["ceiling_s"]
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
           "ratio_interleaved_median": float(np.median(blocks)) if blocks else float("nan"),
           "ratio_interleaved_range": [float(np.min(blocks)), float(np.max(blocks))] if blocks else None,
           "interleaved_blocks": len(blocks),
           "ratio_own_lists_median": float(np.median(own)) if own else float("nan"),
           "ratio_strict_median": float(np.median(strict)) if strict else float("nan"),
           "ratio_sweep_alone": alone, "ratio_sweep_alone_strict": alone_strict,
           "candidates_per_particle": float(np.median(cands)) if cands else float("nan"),
           "ceiling_neighbours_per_particle": cfn.neighbours,
           "estimate_s": ex["cost_estimate_s"], "energy_error_max": summ["energy_error_max"]}
    (out / "impact.json").write_text(json.dumps(res, indent=1))
    print(f"preview run, {n} particles ({ppd} per diameter), quarter 3D:")
    print(f"  impact stage: {summ['impact_steps']} steps to {res['impact_simulated_ns']:.1f} ns in "
          f"{res['wall_impact_s']:.1f} s = {res['impact_particle_steps_per_s']:.3g} particle-steps/s "
          f"({res['impact_particle_evaluations_per_s']:.3g} particle-evaluations/s, "
          f"{res['ratio_evaluations_to_ceiling']:.2f} of the pair-loop ceiling {rate_ceiling:.3g}/s)")
    if blocks:
        print(f"  interleaved: median {res['ratio_interleaved_median']:.3f} of the ceiling over {len(blocks)} blocks "
              f"of {EVERY} steps (range {res['ratio_interleaved_range'][0]:.3f}-{res['ratio_interleaved_range'][1]:.3f})")
    if strict:
        print(f"  against the ceiling's loop compiled without fastmath (as sphv's loops are), interleaved: median "
              f"{res['ratio_strict_median']:.3f}")
    if math.isfinite(alone):
        print(f"  its half-pair momentum sweep alone (call {SWEEP_CALL}'s state): {alone:.3f} of the ceiling, "
              f"{alone_strict:.3f} of the strict one")
    if own:
        print(f"  against the ceiling's sweep on the run's own lists ({res['candidates_per_particle']:.0f} candidates a "
              f"particle, the lattice's {res['ceiling_neighbours_per_particle']:.0f}): median "
              f"{res['ratio_own_lists_median']:.3f}")
    print(f"  thermal stage: {res['thermal_simulated_ns']:.0f} ns in {res['wall_thermal_s']:.2f} s "
          f"({100 * res['wall_thermal_s'] / max(res['wall_impact_s'], 1e-9):.1f} % of the impact stage's cost)")
    print(f"  total wall {total:.1f} s (estimate from sphv explain: {ex['cost_estimate_s']:.0f} s)")
    return res
