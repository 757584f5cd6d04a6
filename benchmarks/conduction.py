"""Conduction benchmark (``sphv bench conduction``, or ``python -m benchmarks.conduction``).

1. Throughput of one 3D conduction step (47^3 = 103 823 particles, cubic spline, h = 1.3 dx,
   ~75 neighbours, neighbour list built once: the geometry does not move) in particle-steps per
   second, with 1 and 2 threads, for both schemes, as a ratio to the pair-loop ceiling's (benchmarks/ceiling.py)
   sweep timed in the same process on the same particles.
2. Cold start (empty numba cache: compile) and warm start (cache filled) of a small conduction run,
   each in a fresh interpreter.
3. Error against wall time on C1 (sine mode, 1D and 2D) and C5 (disc on block) for every scheme,
   kernel and resolution, beside scikit-fem's error against wall time on the same problems, and
   the time scikit-fem needs for the SPH's finest error.
Results go to ``OUT/conduction.json`` and ``OUT/conduction.png``.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _ceiling():
    """The pair-loop ceiling (:mod:`benchmarks.ceiling`) and its name for the records."""
    from benchmarks import ceiling
    return ceiling, "benchmarks/ceiling.py"


_STRICT = {}


def strict_sweep(ceil):
    """The ceiling's own loop (``sweep``) compiled as sphv compiles every loop of its own: without ``fastmath``
    (``tests/test_threads.py::test_no_sphv_loop_uses_fastmath``; fastmath's reassociation gave results one ulp
    apart between a process that compiled a loop and one that loaded it from numba's cache).  The
    ceiling is compiled with ``fastmath=True``, whose ``reassoc`` lets LLVM vectorise the sum over the
    neighbours; the same source without it took 1.85-2.36 x as long on this machine (2026-12-17, one process,
    1 thread; ``reassoc`` alone recovers all of it, ``contract``, ``arcp``, ``nnan``/``ninf`` nothing), and
    sphv's sweeps, whose pair terms branch, gain nothing from it (the half-pair sweep with ``reassoc``: 1.06 x
    its time).  A ratio to this sweep is the share of the attainable speed that sphv's loops reach under the
    reproducibility rule they keep; a ratio to ``ceil.sweep`` includes the rule's price."""
    key = id(ceil)
    if key not in _STRICT:
        from numba import njit
        _STRICT[key] = njit(parallel=True)(ceil.sweep.py_func)
    return _STRICT[key]


def ceiling_sweep(ceil, x_unit, seed=0, strict=False):
    """The ceiling's sweep on positions ``x_unit`` (lattice spacing 1, h = 1.3) as a zero-argument
    callable, its neighbour list built and the sweep run once (compiled, caches warm); ``strict``: the
    same loop compiled without fastmath (:func:`strict_sweep`)."""
    sweep = strict_sweep(ceil) if strict else ceil.sweep
    rng = np.random.default_rng(seed)
    x = np.ascontiguousarray(x_unit, dtype=np.float64)
    n = x.shape[0]
    off, nbr = ceil._neighbours(x, 1.3)
    m = np.ones(n)
    sig = rng.random((n, 6))
    q = rng.random((n, 3))
    acc = np.zeros((n, 3))
    de = np.zeros(n)

    def run():
        sweep(x, m, m, sig, q, off, nbr, 1.3, acc, de)
    run()
    run.neighbours = len(nbr) / max(n, 1)          # the ceiling's neighbours a particle on these positions
    return run


def ceiling_rate(ceil, x_unit, repeats, seed=0, strict=False):
    """particle-loops/s of the ceiling's sweep on positions ``x_unit`` (lattice spacing 1, h = 1.3),
    timed now, in this process and with the current thread count (``strict``: :func:`strict_sweep`)."""
    return len(x_unit) / _median_time(ceiling_sweep(ceil, x_unit, seed, strict), repeats)


def interleaved(ceiling_fn, fn, repeats):
    """(median of t_ceiling / t_fn, median t_fn, median t_ceiling) over ``repeats`` pairs of calls, the
    ceiling's sweep and ``fn`` timed back to back: on a shared machine whose speed drifts by tens of per
    cent within a minute (measured: the ceiling's single-thread rate 1.29e6-1.82e6 loops/s in three runs
    of one benchmark), each ratio compares two calls made within a second of each other."""
    ratios, tf, tc = [], [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        ceiling_fn()
        t1 = time.perf_counter()
        fn()
        t2 = time.perf_counter()
        tc.append(t1 - t0)
        tf.append(t2 - t1)
        ratios.append((t1 - t0) / (t2 - t1))
    return float(np.median(ratios)), float(np.median(tf)), float(np.median(tc))


def _median_time(fn, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def throughput(nside=47, repeats=7):
    import numba

    from sphv.materials import material_from_dict
    from sphv.particles import lattice, make_particles
    from sphv.solver import thermal_solver
    mat = material_from_dict({"name": "steel", "density": "7870 kg/m^3", "heat_capacity": "560 J/(kg*K)",
                              "conductivity": "28 W/(m*K)"})
    rng = np.random.default_rng(0)
    x = lattice([0.0] * 3, [float(nside)] * 3, 1.0)
    x += 0.01 * rng.standard_normal(x.shape)
    n = x.shape[0]
    p = make_particles(x, 1.0, [mat], 0, rng.uniform(300, 1000, n), 3)
    ceil, ceil_path = _ceiling()
    out = {"particles": n, "ceiling": ceil_path, "runs": []}
    solvers = {}
    for scheme, opts in (("pairwise", {}), ("seed", {"gradient": "differenced"})):
        t0 = time.perf_counter()
        s = thermal_solver(p, scheme=scheme, options=opts, h=1.3)
        solvers[scheme] = (s, time.perf_counter() - t0)
    out["neighbours_per_particle"] = solvers["pairwise"][0].nl.mean()
    old = numba.get_num_threads()
    try:
        for threads in sorted({1, min(2, old)}):
            numba.set_num_threads(threads)
            row = {"threads": threads}
            if ceil is not None:
                row["ceiling_loops_per_s"] = ceiling_rate(ceil, solvers["pairwise"][0].p.x, repeats)
            for scheme, (s, setup) in solvers.items():
                dt = 1e-30                       # the step's cost does not depend on dt
                s.run(s.stats.t + dt, dt=dt)     # warm
                tstep = _median_time(lambda: s.run(s.stats.t + dt, dt=dt), repeats)
                row[f"{scheme}_steps_per_s"] = n / tstep
                row[f"{scheme}_setup_s"] = setup
                if "ceiling_loops_per_s" in row:
                    row[f"{scheme}_ratio"] = row[f"{scheme}_steps_per_s"] / row["ceiling_loops_per_s"]
            out["runs"].append(row)
    finally:
        numba.set_num_threads(old)
    return out


_START = """
import time; t0 = time.perf_counter()
import numpy as np
from sphv.materials import material_from_dict
from sphv.particles import lattice, make_particles
from sphv.solver import thermal_solver
t1 = time.perf_counter()
mat = material_from_dict({"name": "s", "density": "7870 kg/m^3", "heat_capacity": "560 J/(kg*K)", "conductivity": "28 W/(m*K)"})
x = lattice([0, 0], [1e-5, 1e-5], 1e-6)
s = thermal_solver(make_particles(x, 1e-12, [mat], 0, 1000.0, 2), scheme="pairwise", h=1.3e-6)
s.run(10 * s.stable_dt())
print(time.perf_counter() - t0, t1 - t0)
"""


def start_times():
    """(cold, warm) seconds from interpreter start to a finished 10-step run, fresh numba cache."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        res = []
        for _ in range(2):
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-c", _START], env=env, capture_output=True, text=True, cwd=ROOT)
            total = time.perf_counter() - t0
            if r.returncode:
                raise RuntimeError(r.stderr)
            inside, imports = map(float, r.stdout.split())
            res.append({"process_s": total, "to_first_result_s": inside, "import_s": imports})
    return {"cold": res[0], "warm": res[1]}


def error_vs_time(quick):
    from verification.cases.conduction import _sine_case
    from verification.cases.fem_contact import DT_SCALE, case_c5, fem_solve, sph_positions
    from verification.cases.common import norms, seed_material
    from verification.fem import slab_sine
    from verification.cases.common import warm_up
    warm_up()
    steel, iron = seed_material()
    out = {}
    for dim in (1, 2):
        res = _sine_case(dim, quick)
        L = 10e-6
        tau = L ** 2 / (dim * np.pi ** 2 * steel.diffusivity)
        fem = []
        for n in ((10, 20, 40, 80, 160, 320, 640) if dim == 1 else (10, 20, 40, 80, 160)):
            t0 = time.perf_counter()
            e, nodes = slab_sine(dim, L, steel.density * steel.heat_capacity, steel.conductivity, 100.0, tau, n,
                                 max(n, 20))
            fem.append({"n": n, "nodes": nodes, "L2": e, "wall_s": time.perf_counter() - t0})
        out[f"C1.sine{dim}d"] = {"sph": _sph_rows(res), "fem": fem}
    res = case_c5(quick=quick)
    ref = fem_solve(steel, iron, 0.025e-6, 400)
    xf, _ = sph_positions(0.1e-6)
    Tf = ref.at(xf)
    fem = []
    for hm, steps in ((0.4e-6, 25), (0.2e-6, 50), (0.1e-6, 100), (0.05e-6, 200)):
        f = fem_solve(steel, iron, hm, steps)
        fem.append({"hm": hm, "nodes": f.nodes, "L2": norms(f.at(xf), Tf, 1.0, DT_SCALE)["L2"], "wall_s": f.wall_s})
    out["C5"] = {"sph": _sph_rows(res), "fem": fem}
    for case, d in out.items():
        for row in d["sph"]:
            row["fem_time_to_same_error_s"] = _interp_time(d["fem"], row["L2"])
    return out


def _sph_rows(results):
    rows = []
    for r in results:
        for lv in r.levels:
            rows.append({"variant": r.variant, "n": lv.n, "L2": lv.errors["L2"], "wall_s": lv.wall_s,
                         "particles": lv.particles, "steps": lv.steps})
    return rows


def _interp_time(fem, err):
    """scikit-fem wall time at error ``err``, log-log interpolated; its coarsest run's time when that
    is already more accurate (an upper bound), None when even its finest run is less accurate."""
    e = np.array([f["L2"] for f in fem])
    t = np.array([f["wall_s"] for f in fem])
    if err >= e.max():
        return float(t[np.argmax(e)])
    if err < e.min():
        return None
    order = np.argsort(e)
    return float(np.exp(np.interp(np.log(err), np.log(e[order]), np.log(t[order]))))


def plot(ev, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(ev), figsize=(5 * len(ev), 4.2))
    for ax, (case, d) in zip(np.atleast_1d(axes), ev.items()):
        variants = sorted({r["variant"] for r in d["sph"]})
        for v in variants:
            rows = [r for r in d["sph"] if r["variant"] == v]
            ax.loglog([r["wall_s"] for r in rows], [r["L2"] for r in rows], "o-", ms=3, lw=1, label=v)
        ax.loglog([f["wall_s"] for f in d["fem"]], [f["L2"] for f in d["fem"]], "ks-", lw=2, label="scikit-fem P1/BDF2")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("relative L2 error")
        ax.set_title(case)
        ax.legend(fontsize=5, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(quick=False, out=Path("reports/bench")):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    import numba
    rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%S"), "numba_threads": numba.get_num_threads()}
    print("start times (fresh interpreters, empty then filled numba cache) ...", flush=True)
    rec["start"] = start_times()
    print(json.dumps(rec["start"]), flush=True)
    print("3D step throughput ...", flush=True)
    rec["throughput"] = throughput(nside=30 if quick else 47)
    for row in rec["throughput"]["runs"]:
        print(json.dumps(row), flush=True)
    print("error against wall time (C1 sine 1D/2D, C5) ...", flush=True)
    rec["error_vs_time"] = error_vs_time(quick)
    (out / "conduction.json").write_text(json.dumps(rec, indent=1))
    plot(rec["error_vs_time"], out / "conduction.png")
    for case, d in rec["error_vs_time"].items():
        fin = [r for r in d["sph"] if r["variant"] == "pairwise/cubic"][-1]
        print(f"{case}: pairwise/cubic finest L2 {fin['L2']:.3g} in {fin['wall_s']:.3g} s; scikit-fem reaches it in "
              f"{fin['fem_time_to_same_error_s'] if fin['fem_time_to_same_error_s'] is None else round(fin['fem_time_to_same_error_s'], 4)} s")
    print(f"written {out / 'conduction.json'}, {out / 'conduction.png'}")
    return rec


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
