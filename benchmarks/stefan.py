"""Stefan benchmark (``sphv bench stefan``).

1. Front-position error against wall time on the two-phase Neumann solidification S2 (melt 1380 K,
   wall 1000 K, t = 1 us) for both phase models (enthalpy, apparent) and both conduction schemes
   (pairwise, seed with the differenced gradient) at several resolutions, beside the scikit-fem
   enthalpy solver on the same problem, and the time scikit-fem needs for the same front error.
2. The cost of the phase update against one conduction step, measured in the same run on a 3D
   block of 103 823 particles around T_m (target: the phase update adds < 10 %).
Results: ``OUT/stefan.json``, ``OUT/stefan.png``.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np


def _median(fn, repeats=7):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def phase_cost(nside=47):
    import numba

    from sphv.particles import lattice, make_particles
    from sphv.solver import thermal_solver
    from verification.cases.common import seed_material
    steel, _ = seed_material()
    rng = np.random.default_rng(1)
    x = lattice([0.0] * 3, [nside * 1e-7] * 3, 1e-7)
    p = make_particles(x, 1e-21, [steel], 0, rng.uniform(1250.0, 1310.0, x.shape[0]), 3)
    p["f"] = rng.random(x.shape[0])
    out = {"particles": x.shape[0], "runs": []}
    old = numba.get_num_threads()
    try:
        for threads in sorted({1, min(2, old)}):
            numba.set_num_threads(threads)
            row = {"threads": threads}
            for phase in ("none", "enthalpy", "apparent"):
                s = thermal_solver(p, h=1.3e-7, phase=phase)
                s.phase.update(s.p)
                row[f"{phase}_update_s"] = _median(lambda: s.phase.update(s.p))
                row[f"{phase}_step_s"] = _median(lambda: s.run(s.stats.t + 1e-30, dt=1e-30))
            cond = _median(lambda: s.modules[0].compute(s.p, s.nl))
            row["conduction_sweep_s"] = cond
            for phase in ("enthalpy", "apparent"):
                row[f"{phase}_update_over_sweep"] = row[f"{phase}_update_s"] / cond
                row[f"{phase}_step_over_none_step"] = row[f"{phase}_step_s"] / row["none_step_s"]
            out["runs"].append(row)
    finally:
        numba.set_num_threads(old)
    return out


def front_error_vs_time(quick):
    from skfem import ElementLineP1, MeshLine

    from verification.cases.common import seed_material, warm_up
    from verification.cases.stefan import L_DOM, run_neumann
    from verification.fem import enthalpy_fem
    from verification.neumann import Neumann, Phase
    from verification.cases.fem_stefan import _fem_front
    warm_up()
    steel, _ = seed_material()
    ph = Phase(steel.conductivity, steel.density, steel.heat_capacity)
    prob = Neumann.two_phase(ph, ph, steel.latent_heat, 1000.0, steel.melting_temperature, 1380.0)
    s_ex = float(prob.front(1e-6))
    variants = [("pairwise/enthalpy", "pairwise", {}, "enthalpy", {}),
                ("pairwise/apparent", "pairwise", {}, "apparent", {"dT": 4.0}),
                ("seed-diff/enthalpy", "seed", {"gradient": "differenced"}, "enthalpy", {}),
                ("seed-diff/apparent", "seed", {"gradient": "differenced"}, "apparent", {"dT": 4.0})]
    Ns = (50, 100, 200) if quick else (50, 100, 200, 400, 800)
    times = np.linspace(0.5e-6, 1e-6, 11)

    def rms(fronts):
        """RMS relative front error over t = 0.5 ... 1 us: one instant would mostly measure where
        the front's one-cell staircase happens to stand."""
        return float(np.sqrt(np.mean(((np.asarray(fronts) - prob.front(times)) / prob.front(times)) ** 2)))

    sph = []
    for label, scheme, so, phase, po in variants:
        run_neumann(prob, 20, 1e-8, scheme, so, phase, po, samples=1)      # compile outside the timing
        for N in Ns:
            s, fr, w = run_neumann(prob, N, 1e-6, scheme, so, phase, po, samples=20)
            sph.append({"variant": label, "n": N, "front_err": rms(np.interp(times, fr[:, 0], fr[:, 1])),
                        "wall_s": w, "steps": s.stats.steps})
    fem = []
    for n in (50, 100, 200, 400, 800, 1600, 3200):
        mesh = MeshLine(np.linspace(0.0, L_DOM, n + 1))
        got = []
        t0 = time.perf_counter()
        enthalpy_fem(mesh, ElementLineP1(), np.zeros(n, int), [steel], np.full(n, 1380.0), 1e-6, n,
                     dirichlet=(np.array([0, n]), np.array([1000.0, 1380.0])), samples=list(times),
                     callback=lambda t, T, f: got.append(_fem_front(mesh.p[0], f[:, 0])))
        fem.append({"n": n, "front_err": rms(got), "wall_s": time.perf_counter() - t0})
    for row in sph:
        better = [r["wall_s"] for r in fem if r["front_err"] <= row["front_err"]]
        row["fem_time_to_same_error_s"] = min(better) if better else None
    return {"s_exact_m": s_ex, "sph": sph, "fem": fem}


def plot(ev, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4.2))
    for v in sorted({r["variant"] for r in ev["sph"]}):
        rows = [r for r in ev["sph"] if r["variant"] == v]
        ax.loglog([r["wall_s"] for r in rows], [max(r["front_err"], 1e-6) for r in rows], "o-", ms=3, label=v)
    ax.loglog([r["wall_s"] for r in ev["fem"]], [max(r["front_err"], 1e-6) for r in ev["fem"]], "ks-",
              label="scikit-fem enthalpy P1")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("RMS relative front error, t = 0.5-1 us")
    ax.set_title("S2: two-phase solidification, wall 1000 K")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(quick=False, out=Path("reports/bench")):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%S")}
    print("phase update against one conduction step (3D, 103 823 particles) ...", flush=True)
    rec["phase_cost"] = phase_cost(30 if quick else 47)
    for row in rec["phase_cost"]["runs"]:
        print(json.dumps({k: (round(v, 5) if isinstance(v, float) else v) for k, v in row.items()}), flush=True)
    print("front error against wall time (S2, wall 1000 K) ...", flush=True)
    rec["front_error_vs_time"] = front_error_vs_time(quick)
    for r in rec["front_error_vs_time"]["sph"]:
        print(f"  {r['variant']:20s} N={r['n']:4d} front err {r['front_err']:.2e} in {r['wall_s']:.3f} s; "
              f"scikit-fem needs {r['fem_time_to_same_error_s']}")
    for r in rec["front_error_vs_time"]["fem"]:
        print(f"  scikit-fem n={r['n']:5d} front err {r['front_err']:.2e} in {r['wall_s']:.3f} s")
    (out / "stefan.json").write_text(json.dumps(rec, indent=1))
    plot(rec["front_error_vs_time"], out / "stefan.png")
    print(f"written {out / 'stefan.json'}, {out / 'stefan.png'}")
    return rec


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
