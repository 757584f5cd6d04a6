"""`sphv stress`: where sphv stays stable and accurate (issue 16).  Each sweep states its failure
criterion, runs, and returns rows (parameter, outcome, figure) for the report.

    time_step     the largest stable time-step factor (a fixed dt = f x the module's own stable dt at the
                  start) found by bisection, per integrator and module: conduction (the 2 dx
                  checkerboard mode of a periodic box, the stiffest mode; fails when it grows: the maximum
                  principle), an elastic block (fails on an energy error above 1 % of its kinetic energy
                  or a guard), the drop impact in (r, z) with each dissipation kind (fails on the seed's
                  4 % energy criterion or a guard)
    impact_speed  the (r, z) drop (16/D; Riemann with Heun and with SSP-RK3) and the quarter-3D drop (8/D,
                  full run) at 25 to 2000 m/s: the
                  largest energy error over the impact stage, the
                  smallest time step against the first, the detached fraction; where the 4 % criterion
                  stops holding
    disorder      conduction of a smooth mode on a lattice displaced at random by 0-30 % of the spacing:
                  its error against the analytic decay, and the disorder at which it leaves the verified 1 %;
                  S1's Stefan front (one-phase solidification, Ste 6.53) in a disordered 2D strip with
                  the default and the drop study's numerics, against S1's 1 % and one spacing;
                  the elastic wave speed of a standing wave in a 2D strip (standard and corrected
                  gradient) and the disorder at which it leaves M3's verified 2 %
    contrast      two half-spaces in contact with conductivity ratios 1e-3 to 1e3 and density ratios 1 and 10:
                  the contact temperature against its analytic value, the profile against the erf solution
    resolution    the (r, z) drop at 150 m/s from 4 to 32 per diameter: the fewest particles that still
                  give a physical answer (criteria in sweep_resolution), and what `sphv explain` says
    long_run      an isolated, insulated elastic disc spinning and ringing for 1e5 steps (quick: 3e3), with
                  the standard and the corrected gradient: the drift of its energy, linear and angular
                  momentum; a periodic block ringing with random noise, 2e4 steps (quick: 2e3), for each
                  dissipation kind with Heun and with SSP-RK3: the energy gained (an integrator that is
                  unstable for undamped oscillations feeds the modes a weak dissipation leaves alone)

``run(quick, out)`` writes ``OUT/stress.json``, ``stress.md`` and ``stress_*.png``.
"""
from __future__ import annotations

import json
import math
import time
from pathlib import Path

import numpy as np

from sphv.errors import InputError, SphvError
from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY
from sphv.solver import Solver, thermal_solver

from .cases.common import seed_material


# --------------------------------------------------------------------------------------------------
def bisect_stable(ok, lo=0.05, hi=4.0, iters=7):
    """The largest factor f in [lo, hi] with ok(f) true, by bisection on a log scale (ok assumed
    monotone: stable below a limit).  Returns (f_stable, f_unstable, trials)."""
    trials = []
    if not ok(lo):
        trials.append((lo, False))
        return 0.0, lo, trials
    trials.append((lo, True))
    if ok(hi):
        trials.append((hi, True))
        return hi, math.inf, trials
    trials.append((hi, False))
    a, b = lo, hi
    for _ in range(iters):
        m = math.sqrt(a * b)
        good = ok(m)
        trials.append((m, good))
        a, b = (m, b) if good else (a, m)
    return a, b, trials


def _conduction_ok(integrator, n_steps=200):
    mat, _ = seed_material()
    N, L = 16, 1e-5
    dx = L / N
    x = lattice([0.0, 0.0], [L, L], dx)
    idx = np.rint(x / dx - 0.5).astype(int).sum(axis=1)
    amp = 10.0
    T0 = 1000.0 + amp * np.where(idx % 2 == 0, 1.0, -1.0)
    kern = KERNELS["cubic"]
    dom = Domain.box([0.0, 0.0], [L, L], [True, True])

    def ok(f):
        p = make_particles(x, dx ** 2, [mat], 0, T0, 2)
        s = thermal_solver(p, scheme="pairwise", kernel=kern, h=kern.h_factor * dx, domain=dom, integrator=integrator)
        dt = f * s.stable_dt()
        try:
            s.run(n_steps * dt, dt=dt)
        except SphvError:
            return False
        dev = np.max(np.abs(s.p.real("T") - 1000.0))
        return bool(np.isfinite(dev) and dev <= amp * (1 + 1e-9))
    return ok


def _elastic_ok(integrator, n_steps=1500):
    """A free 2D steel block (linear EOS, J2 solid far from yield, Monaghan's viscosity) ringing from a
    sinusoidal velocity: the energy error over n_steps."""
    steel, _ = seed_material()
    N, L = 16, 16e-6
    dx = L / N
    x = lattice([0.0, 0.0], [L, L], dx)
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    mech = REGISTRY.plugin("mechanics", "seed")

    def ok(f):
        p = make_particles(x, dx ** 2, [steel], 0, 300.0, 2)
        p["v"] = np.zeros((p.n, 3))
        p["v"][:, 0] = 2.0 * np.sin(2 * np.pi * x[:, 1] / L)
        dom = Domain.open()
        m = mech.obj(kern, h, 2, dom, [steel], **mech.options({"eos": "linear"}))
        s = Solver(p, [m], kernel=kern, h=h, domain=dom, integrator=integrator)
        dt = f * s.stable_dt()
        try:
            s.run(n_steps * dt, dt=dt)
        except SphvError:
            return False
        return bool(abs(s.energy_error()) <= 0.01)
    return ok


def _impact_ok(integrator, dissipation, t_end=15e-9, ppd=8, velocity=150.0):
    from sphv.scene import build, load_scene
    sc = load_scene(None, overrides={"geometry": "axisymmetric", "drop.particles_per_diameter": ppd,
                                     "drop.velocity": f"{velocity} m/s", "physics.integrator": integrator,
                                     "physics.dissipation": dissipation, "physics.surface_tension": None})

    def ok(f):
        p, modules, kw, _ = build(sc)
        s = Solver(p, modules, **kw)
        dt = f * s.stable_dt()
        try:
            s.run(t_end, dt=dt)
        except SphvError:
            return False
        return bool(abs(s.energy_error()) <= 0.04)
    return ok


def sweep_time_step(quick):
    rows = []
    modules = [("conduction (pairwise, 2 dx mode)", _conduction_ok, "the module's step is half the Gershgorin "
                "bound on 2 / lambda_max, so 2 is guaranteed stable and the exact limit is >= 2; Heun's real-axis "
                "limit equals Euler's")]
    if not quick:
        modules.append(("elastic block (linear EOS, monaghan)", _elastic_ok,
                        "acoustic CFL: 1 in units of the module's Courant limit (cfl 0.3 of h / c)"))
    for label, make, theory in modules:
        for integ in ("euler", "heun", "rk3") if label.startswith("elastic") else ("euler", "heun"):
            t0 = time.perf_counter()
            f_ok, f_bad, trials = bisect_stable(make(integ), iters=4 if quick else 6)
            rows.append({"sweep": "time_step", "module": label, "integrator": integ, "largest_stable_factor": f_ok,
                         "smallest_unstable_factor": f_bad, "trials": trials, "theory": theory,
                         "wall_s": time.perf_counter() - t0})
    for diss in (("monaghan",) if quick else ("monaghan", "riemann")):
        for integ in (("heun",) if quick else ("euler", "heun", "rk3")):
            t0 = time.perf_counter()
            f_ok, f_bad, trials = bisect_stable(_impact_ok(integ, diss), lo=0.1, hi=8.0, iters=3 if quick else 5)
            rows.append({"sweep": "time_step", "module": f"drop impact (r, z) 8/D, {diss}", "integrator": integ,
                         "largest_stable_factor": f_ok, "smallest_unstable_factor": f_bad, "trials": trials,
                         "theory": "the factor multiplies the solver's step (cfl 0.3 of h / (c + |v|), the "
                                   "viscous and axis limits): 1/0.3 = 3.3 would be the bare Courant limit",
                         "wall_s": time.perf_counter() - t0})
    return rows


def sweep_impact_speed(quick):
    speeds = (100, 500, 2000) if quick else (25, 50, 100, 200, 500, 1000, 2000)
    # (geometry, particles per diameter, dissipation, integrator): (r, z) at 16/D with both kinds and Heun,
    # the Riemann solver with SSP-RK3 as well (Heun feeds the modes it leaves undamped: long, slow runs gain
    # energy), and the quarter-3D drop at 8/D with the study's Monaghan term (full run only)
    runs = [("axisymmetric", 12 if quick else 16, d, "heun") for d in (("monaghan",) if quick else ("monaghan", "riemann"))]
    if not quick:
        runs += [("axisymmetric", 16, "riemann", "rk3"), ("quarter", 8, "monaghan", "heun")]
    return impact_rows(runs, speeds)


def impact_rows(runs, speeds):
    """One row per (geometry, particles per diameter, dissipation[, integrator]) of ``runs`` and speed
    (m/s): the impact stage of the default scene so changed."""
    from sphv.impact import run_scene
    from sphv.scene import load_scene
    import tempfile
    rows = []
    for geometry, ppd, diss, *integ in runs:
        for V in speeds:
            t0 = time.perf_counter()
            row = {"sweep": "impact_speed", "dissipation": diss, "velocity_m_s": V,
                   "geometry": f"{geometry}, {ppd}/D", "integrator": integ[0] if integ else "heun"}
            with tempfile.TemporaryDirectory() as tmp:
                try:
                    over = {"geometry": geometry, "drop.particles_per_diameter": ppd, "drop.velocity": f"{V} m/s",
                            "thermal_stage.enabled": False, "output.frame_every": "1 us",
                            "physics.surface_tension": None}     # the map was measured without it
                    if diss is not None:          # None: the scene's own (Monaghan 1, 2 with the Balsara switch)
                        over["physics.dissipation"] = diss
                    if integ:
                        over["physics.integrator"] = integ[0]
                    sc = load_scene(None, overrides=over)
                    s = run_scene(sc, tmp, quiet=True, echo=lambda t: None)
                    hist = json.loads((Path(tmp) / "history.json").read_text())
                    dts = [h["dt"] for h in hist if h.get("dt")]
                    row.update(outcome="ok" if s["energy_error_max"] <= 0.04 else "energy > 4 %",
                               energy_error_max=s["energy_error_max"], detached=s["detached_fraction"],
                               dt_min_over_first=min(dts) / dts[0] if dts else None, steps=s["impact_steps"],
                               spread=s["spread_factor_max"], crystallized=s["crystallized_fraction_end_of_impact"],
                               impact_stop=s["impact_stop"], impact_time_s=s["impact_time_s"])
                except InputError as exc:          # the scene refuses it (a resolution below the minimum)
                    row.update(outcome="refused", message=str(exc))
                except SphvError as exc:
                    row.update(outcome=f"stopped: {exc}")
            row["wall_s"] = time.perf_counter() - t0
            rows.append(row)
    return rows


def sweep_resolution(quick):
    """The (r, z) drop at 150 m/s (the scene's default dissipation, Monaghan 1, 2 with the Balsara switch)
    from 4 to 32 particles per diameter: the
    fewest that still give a physical answer, i.e. the impact stage completes within the seed's 4 %
    energy criterion, with less than 5 % of the drop detached, and a spread factor within 10 % and an
    end-of-impact crystallized fraction within 0.05 of the finest level's (which is itself not
    converged: the sweeps of docs/sweeps/ move it by 1-2 % from 32 to 48/D); and what `sphv explain`
    says of each (sphv.stability.scene_warnings)."""
    from sphv.scene import load_scene
    from sphv.stability import scene_warnings
    sizes = (6, 8, 16) if quick else (4, 6, 8, 10, 12, 16, 24, 32)
    rows = impact_rows([("axisymmetric", n, None) for n in sizes], (150,))
    ref = rows[-1]
    for r, n in zip(rows, sizes):
        r["sweep"] = "resolution"
        r["particles_per_diameter"] = n
        try:
            r["warnings"] = scene_warnings(load_scene(None, overrides={"geometry": "axisymmetric",
                                                                       "drop.particles_per_diameter": n}))
        except InputError:
            r["warnings"] = ["refused (see the row's message)"]
        if "spread" not in r or "spread" not in ref:
            r["physical"] = False
            continue
        r["spread_vs_finest"] = r["spread"] / ref["spread"] - 1.0
        r["crystallized_vs_finest"] = r["crystallized"] - ref["crystallized"]
        r["physical"] = bool(r["outcome"] == "ok" and r["detached"] < 0.05 and abs(r["spread_vs_finest"]) <= 0.10
                             and abs(r["crystallized_vs_finest"]) <= 0.05)
    return rows


def sweep_disorder(quick):
    mat, _ = seed_material()
    alpha = mat.diffusivity
    L, N = 1e-5, 20
    dx = L / N
    kern = KERNELS["cubic"]
    dom = Domain.box([0.0, 0.0], [L, L], [True, True])
    rows = []
    for jit in ((0.0, 0.1, 0.2, 0.3) if quick else (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3)):
        errs = []
        for seed in range(1 if quick else 3):
            rng = np.random.default_rng(seed)
            x = lattice([0.0, 0.0], [L, L], dx)
            x = np.mod(x + jit * dx * rng.uniform(-1, 1, x.shape), L)
            k = 2 * np.pi / L
            mode = np.sin(k * x[:, 0]) * np.sin(k * x[:, 1])
            tau = 1.0 / (2 * k * k * alpha)
            p = make_particles(x, dx ** 2, [mat], 0, 1000.0 + 10.0 * mode, 2)
            s = thermal_solver(p, scheme="pairwise", kernel=kern, h=kern.h_factor * dx, domain=dom)
            s.run(tau)
            ref = 1000.0 + 10.0 * mode * math.exp(-1.0)
            errs.append(float(np.sqrt(np.mean((s.p.real("T") - ref) ** 2)) / (10.0 * math.exp(-1.0))))
        rows.append({"sweep": "disorder", "operator": "conduction (pairwise, cubic, 20 across)", "jitter_dx": jit,
                     "L2_error": float(np.mean(errs)), "seeds": len(errs),
                     "outcome": "ok" if np.mean(errs) <= 0.01 else "error > 1 %"})
    e0 = rows[0]["L2_error"]
    for r in rows:
        r["error_over_ordered"] = r["L2_error"] / e0 if e0 > 0 else math.inf
    return rows + _stefan_disorder(quick) + _elastic_disorder(quick)


def stefan_front_error(jitter, seed, N=100, ny=6, kernel="cubic", integrator="euler", samples=16):
    """One-phase Neumann solidification (S1's Ste 6.53 case: melt at T_m, wall 300 K, t = 1 us) in a 2D
    strip 20 um long and ``ny`` spacings across (periodic across, Dirichlet walls at both ends), the
    particles displaced at random by up to ``jitter`` dx; enthalpy model, pairwise conduction.  The
    front is the solid volume over the strip's width (defined on any particle set, and equal to the
    front position for a planar front).  Returns (front error at t_end / s, largest front error over
    the last three quarters / dx, L2 of T - T_exact at t_end over T_m - T_w)."""
    from sphv.boundaries import Wall

    from .neumann import Neumann, Phase
    steel, _ = seed_material()
    Tm, Tw = steel.melting_temperature, 300.0
    prob = Neumann.one_phase(Phase(steel.conductivity, steel.density, steel.heat_capacity), steel.latent_heat,
                             Tw, Tm)
    L = 20e-6
    dx = L / N
    W = ny * dx
    rng = np.random.default_rng(seed)
    x = lattice([0.0, 0.0], [L, W], dx)
    x = x + jitter * dx * rng.uniform(-1, 1, x.shape)
    x[:, 1] = np.mod(x[:, 1], W)
    p = make_particles(x, dx * dx, [steel], 0, Tm, 2)
    p["f"] = np.ones(p.n)
    kern = KERNELS[kernel]
    s = thermal_solver(p, scheme="pairwise", kernel=kern, h=kern.h_factor * dx,
                       walls=[Wall(0, 0.0, "lo", "dirichlet", Tw), Wall(0, L, "hi", "dirichlet", Tm)],
                       domain=Domain.box([0.0, 0.0], [L, W], [False, True]), phase="enthalpy",
                       integrator=integrator)
    t_end = 1e-6
    dev = []
    for t in np.linspace(t_end / 4, t_end, samples):
        s.run(t)
        dev.append(float(np.sum(1.0 - s.p.real("f")) * dx * dx / W) - prob.front(t))
    T_err = s.p.real("T") - prob.temperature(s.p.real("x")[:, 0], t_end)
    return (abs(dev[-1]) / prob.front(t_end), float(np.max(np.abs(dev))) / dx,
            float(np.sqrt(np.mean(T_err ** 2)) / (Tm - Tw)))


def _stefan_disorder(quick):
    """S1's front on a disordered strip, the default numerics (cubic, Euler) and the drop study's
    (quintic at h = dx, Heun); failure: S1's verified tolerances, the front within 1 % and within one
    spacing."""
    rows = []
    for kernel, integ in (("cubic", "euler"),) if quick else (("cubic", "euler"), ("quintic", "heun")):
        mine = []
        for jit in ((0.0, 0.1, 0.3) if quick else (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3)):
            got = np.array([stefan_front_error(jit, seed, kernel=kernel, integrator=integ)
                            for seed in range(1 if quick or jit == 0 else 3)])
            rel, in_dx, l2 = (float(v) for v in got.mean(axis=0))
            ok = rel <= 0.01 and in_dx <= 1.0
            mine.append({"sweep": "disorder",
                         "operator": f"Stefan front (S1, Ste 6.53, enthalpy, {kernel}/{integ}, 100 along)",
                         "jitter_dx": jit, "L2_error": rel, "front_max_dx": in_dx, "T_L2": l2, "seeds": len(got),
                         "outcome": "ok" if ok else ("front error > 1 %" if rel > 0.01 else "front error > 1 dx")})
        base = mine[0]["L2_error"]
        for r in mine:
            r["error_over_ordered"] = r["L2_error"] / base if base > 0 else math.inf
        rows += mine
    return rows


def elastic_wave_speed(jitter, seed, N=32, ny=8, gradient="standard"):
    """|c / c_L - 1| of a standing longitudinal wave in a periodic 2D steel strip (N a wavelength, ny
    across; linear EOS, J2 solid below yield, no dissipation, quintic h = dx, Heun) whose particles are
    displaced at random by up to ``jitter`` dx: c from the first zero of the mode's projection, as
    M3 measures it (M3's verified tolerance: 2 %)."""
    from .cases.mechanics import first_zero, longitudinal_wave_speed
    mat, _ = seed_material()
    cL = longitudinal_wave_speed(mat)
    lam = 10e-6
    dx = lam / N
    k = 2 * np.pi / lam
    rng = np.random.default_rng(seed)
    box = [lam, ny * dx]
    x = lattice([0.0, 0.0], box, dx)
    x = np.mod(x + jitter * dx * rng.uniform(-1, 1, x.shape), box)
    p = make_particles(x, dx * dx, [mat], 0, 1380.0, 2)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 0] = 0.1 * np.sin(k * x[:, 0])
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    dom = Domain.box([0.0, 0.0], box, [True, True])
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 2, dom, [mat], eos="linear", alpha=0.0, beta=0.0,
                                              gradient=gradient)
    s = Solver(p, [mech], kernel=kern, h=h, domain=dom, integrator="heun")
    amp = []
    s.run(0.4 * 2 * np.pi / (cL * k),
          callback=lambda sv: amp.append((sv.stats.t, 2 * np.mean(sv.p.real("v")[:, 0] * np.sin(k * sv.p.real("x")[:, 0])))))
    return abs((np.pi / 2) / (k * first_zero(amp)) / cL - 1.0)


def _elastic_disorder(quick):
    rows = []
    for grad in ("standard", "corrected"):
        mine = []
        for jit in ((0.0, 0.1, 0.3) if quick else (0.0, 0.05, 0.1, 0.15, 0.2, 0.3)):
            errs = [elastic_wave_speed(jit, seed, gradient=grad) for seed in range(1 if quick or jit == 0 else 3)]
            err = float(np.mean(errs))
            mine.append({"sweep": "disorder", "operator": f"elastic wave speed (quintic, 32 a wavelength, {grad} gradient)",
                         "jitter_dx": jit, "L2_error": err, "seeds": len(errs),
                         "outcome": "ok" if err <= 0.02 else "error > 2 %"})
        base = mine[0]["L2_error"]
        for r in mine:
            r["error_over_ordered"] = r["L2_error"] / base if base > 0 else math.inf
        rows += mine
    return rows


def sweep_long_run(quick):
    """An isolated free steel disc (2D, 12 across; linear EOS, J2 solid, Monaghan), spinning at
    5 m/s at its rim plus a radial breathing mode of 1 m/s, Heun at the solver's own step, with the
    standard and the corrected (moment-matrix) velocity gradient.  A rigid rotation has no strain
    rate; the standard SPH gradient of v = W x at a free surface is W M with M the truncated moment
    matrix, whose symmetric part is a spurious strain rate there: the surface layer builds a stress
    that brakes the spin.  The corrected gradient is exact for a linear field."""
    steel, _ = seed_material()
    R, n = 6e-6, 12
    dx = 2 * R / n
    x = lattice([-R, -R], [R, R], dx)
    x = x[np.linalg.norm(x, axis=1) < R]
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    mech = REGISTRY.plugin("mechanics", "seed")
    rows = []
    steps = 3_000 if quick else 100_000
    for gradient in ("standard", "corrected"):
        p = make_particles(x, dx ** 2, [steel], 0, 300.0, 2)
        v = np.zeros((p.n, 3))
        omega = 5.0 / R
        v[:, 0], v[:, 1] = -omega * x[:, 1], omega * x[:, 0]
        v[:, :2] += 1.0 * x / R
        p["v"] = v
        dom = Domain.open()
        m = mech.obj(kern, h, 2, dom, [steel], **mech.options({"eos": "linear", "gradient": gradient}))
        s = Solver(p, [m], kernel=kern, h=h, domain=dom, integrator="heun")

        def invariants():
            mm, xx, vv = s.p.real("m"), s.p.real("x")[:, :2], s.p.real("v")[:, :2]
            return (mm[:, None] * vv).sum(axis=0), float(np.sum(mm * (xx[:, 0] * vv[:, 1] - xx[:, 1] * vv[:, 0])))
        P0, L0 = invariants()
        t0 = time.perf_counter()
        dt = s.stable_dt()
        row = {"sweep": "long_run", "body": f"free 2D steel disc, {s.p.n_real} particles, Heun, {gradient} gradient",
               "steps": steps, "rotation_rad": omega * steps * dt}
        try:
            s.run(steps * dt, dt=dt, check_every=500)
            P, Lz = invariants()
            pscale = float(np.sum(s.p.real("m")) * 5.0)
            drift = (Lz - L0) / L0
            row.update(outcome="ok" if abs(drift) < 1e-3 else "angular momentum not kept", energy_drift=s.energy_error(),
                       momentum_drift=float(np.linalg.norm(P - P0) / pscale), angular_momentum_drift=float(drift))
        except SphvError as exc:
            row.update(outcome=f"stopped: {exc}")
        row["wall_s"] = time.perf_counter() - t0
        rows.append(row)
    return rows + _ringing_rows(quick)


def ringing_energy_gain(integrator, dissipation, steps=2000, n=16, amplitude=1.0, seed=0):
    """A periodic 2D block of 36NHTU at 1380 K (n x n, quintic h = dx, Mie-Gruneisen, J2 solid below
    yield) at rest but for random velocities of ``amplitude`` m/s (zero mean): every acoustic mode
    rings, and nothing in the physics damps it but the pair dissipation.  ``steps`` steps at the
    solver's own step (cfl 0.3); returns the total-energy change over the initial kinetic energy.  A
    scheme that is stable for undamped oscillations keeps it at or below zero; Heun's |R(iy)| > 1 feeds
    the modes, and a dissipation that vanishes faster than quadratically for small jumps (the limited
    Riemann solver, or none) lets them grow (issue 16's long-run check)."""
    steel, _ = seed_material()
    dx = 0.25e-6
    L = n * dx
    x = lattice([0.0, 0.0], [L, L], dx)
    p = make_particles(x, dx * dx, [steel], 0, 1380.0, 2)
    rng = np.random.default_rng(seed)
    v = np.zeros((p.n, 3))
    v[:, :2] = amplitude * rng.standard_normal((p.n, 2))
    v[:, :2] -= v[:, :2].mean(axis=0)
    p["v"] = v
    kern = KERNELS["quintic"]
    dom = Domain.box([0.0, 0.0], [L, L], [True, True])
    mech = REGISTRY.get("mechanics", "seed")(kern, dx, 2, dom, [steel], eos="mie-gruneisen",
                                              dissipation=REGISTRY.from_spec("dissipation", dissipation))
    s = Solver(p, [mech], kernel=kern, h=dx, domain=dom, integrator=integrator)
    dt = s.stable_dt()
    s.run(steps * dt, dt=dt, check_every=max(steps, 1))
    return s.energy_error()


def _ringing_rows(quick):
    rows = []
    steps = 2000 if quick else 20_000
    for diss in ("monaghan", "riemann", "none"):
        for integ in ("heun", "rk3"):
            t0 = time.perf_counter()
            row = {"sweep": "long_run", "body": f"ringing periodic block, 256 particles, {diss}, {integ}",
                   "steps": steps, "rotation_rad": 0.0, "momentum_drift": None, "angular_momentum_drift": None}
            try:
                gain = ringing_energy_gain(integ, diss, steps=steps)
                row.update(energy_drift=gain, outcome="ok" if gain <= 0.01 else "energy grows (> 1 % of KE0)")
            except SphvError as exc:
                row.update(outcome=f"stopped: {exc}")
            row["wall_s"] = time.perf_counter() - t0
            rows.append(row)
    return rows


def sweep_contrast(quick):
    """Two half-spaces in contact (1D, 36NHTU steel at 1380 K against a copy at 300 K whose
    conductivity and density are scaled), pairwise conduction: the contact temperature against the
    analytic T_c = (e1 T1 + e2 T2) / (e1 + e2), e = sqrt(k rho c), and the profile's L2 error against
    the erf solution (docs/references.md §1b), each of T1 - T2."""
    from scipy.special import erf

    from .cases.common import box_walls, run_level
    steel, _ = seed_material()
    T1, T2 = 1380.0, 300.0
    rows = []
    ks = (1e-2, 1.0, 1e2) if quick else (1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3)
    rhos = (1.0,) if quick else (1.0, 10.0)
    for rr in rhos:
        for kr in ks:
            other = steel.with_values(conductivity=steel.conductivity * kr, density=steel.density * rr)
            e1 = math.sqrt(steel.conductivity * steel.density * steel.heat_capacity)
            e2 = math.sqrt(other.conductivity * other.density * other.heat_capacity)
            Tc = (e1 * T1 + e2 * T2) / (e1 + e2)
            a1, a2 = steel.diffusivity, other.diffusivity
            # each side 8 diffusion lengths of the faster one deep, the spacing a fifth of the slower
            # side's diffusion length (both profiles resolved; the fast side sets the step)
            t_end = 1e-7
            half = 8 * math.sqrt(max(a1, a2) * t_end)
            dx = math.sqrt(min(a1, a2) * t_end) / 5
            dx = half / math.ceil(half / dx)
            x = lattice([-half], [half], dx)
            mat = (x[:, 0] > 0).astype(np.int32)
            walls = box_walls(1, [-half], [half], ["dirichlet"], [(T1, T2)])
            t0 = time.perf_counter()
            s, _ = run_level(x, dx, [steel, other], mat, np.where(mat == 0, T1, T2), 1, "pairwise", {}, "cubic",
                             t_end, walls=walls)
            T = s.p.real("T")
            xx = x[:, 0]
            ref = np.where(xx < 0, Tc + (T1 - Tc) * erf(-xx / (2 * math.sqrt(a1 * t_end))),
                           Tc + (T2 - Tc) * erf(xx / (2 * math.sqrt(a2 * t_end))))
            i = int(np.argmin(np.abs(xx + dx / 2)))
            tl = T[i] + (T[i] - T[i - 1]) / 2
            tr = T[i + 1] - (T[i + 2] - T[i + 1]) / 2
            tc_err = abs(0.5 * (tl + tr) - Tc) / (T1 - T2)
            l2 = float(np.sqrt(np.mean((T - ref) ** 2)) / (T1 - T2))
            resolved = math.sqrt(min(a1, a2) * t_end) / dx
            rows.append({"sweep": "contrast", "conductivity_ratio": kr, "density_ratio": rr, "T_contact_exact_K": Tc,
                         "contact_error": tc_err, "L2_error": l2, "slow_side_diffusion_length_dx": resolved,
                         "outcome": "ok" if tc_err <= 0.01 else "contact T error > 1 %",
                         "wall_s": time.perf_counter() - t0})
    return rows


SWEEPS = {"time_step": sweep_time_step, "impact_speed": sweep_impact_speed, "disorder": sweep_disorder,
          "contrast": sweep_contrast, "long_run": sweep_long_run, "resolution": sweep_resolution}


def _nan(r, k):
    v = r.get(k)
    return float("nan") if v is None else v


#: the report's tables: sweep -> (heading, [(column, cell format of a row)])
TABLES = {
    "time_step": ("Largest stable time-step factor (fixed dt = f x the solver's stable dt at the start)",
                  [("module", lambda r: r["module"]), ("integrator", lambda r: r["integrator"]),
                   ("stable at", lambda r: f"{r['largest_stable_factor']:.3g}"),
                   ("unstable at", lambda r: f"{r['smallest_unstable_factor']:.3g}"), ("theory", lambda r: r["theory"])]),
    "impact_speed": ("Impact speed (energy criterion 4 %)",
                     [("geometry", lambda r: r.get("geometry", "axisymmetric")),
                      ("dissipation", lambda r: r["dissipation"]), ("integrator", lambda r: r.get("integrator", "heun")), ("V (m/s)", lambda r: f"{r['velocity_m_s']}"),
                      ("outcome", lambda r: r["outcome"]),
                      ("max \\|dE\\|/KE0", lambda r: f"{_nan(r, 'energy_error_max'):.2e}"),
                      ("min dt / first", lambda r: f"{_nan(r, 'dt_min_over_first'):.3f}"),
                      ("detached", lambda r: f"{_nan(r, 'detached'):.3f}")]),
    "disorder": ("Particle disorder (random displacement, fraction of dx)",
                 [("operator", lambda r: r["operator"]), ("jitter", lambda r: f"{r['jitter_dx']:.2f}"),
                  ("error (conduction: L2 of T; Stefan: front / s; wave: abs(c/c_L - 1))", lambda r: f"{r['L2_error']:.2e}"), ("/ ordered", lambda r: f"{r['error_over_ordered']:.1f}"),
                  ("outcome", lambda r: r["outcome"])]),
    "contrast": ("Property contrast (two half-spaces in contact, 1D, pairwise conduction)",
                 [("k ratio", lambda r: f"{r['conductivity_ratio']:g}"), ("rho ratio", lambda r: f"{r['density_ratio']:g}"),
                  ("T_c exact (K)", lambda r: f"{r['T_contact_exact_K']:.1f}"),
                  ("contact T error (of T1 - T2)", lambda r: f"{r['contact_error']:.2e}"),
                  ("profile L2", lambda r: f"{r['L2_error']:.2e}"),
                  ("slow side's diffusion length (dx)", lambda r: f"{r['slow_side_diffusion_length_dx']:.2f}"),
                  ("outcome", lambda r: r["outcome"])]),
    "resolution": ("Resolution extremes ((r, z), 150 m/s, the scene's Monaghan 1, 2 + Balsara; against the finest level)",
                   [("n/D", lambda r: f"{r['particles_per_diameter']}"), ("outcome", lambda r: r["outcome"]),
                    ("spread", lambda r: f"{_nan(r, 'spread'):.3f}"),
                    ("vs finest", lambda r: f"{_nan(r, 'spread_vs_finest'):+.1%}"),
                    ("crystallized", lambda r: f"{_nan(r, 'crystallized'):.3f}"),
                    ("detached", lambda r: f"{_nan(r, 'detached'):.3f}"),
                    ("max \\|dE\\|/KE0", lambda r: f"{_nan(r, 'energy_error_max'):.1e}"),
                    ("physical", lambda r: "yes" if r.get("physical") else "no"),
                    ("sphv explain", lambda r: "; ".join(w.split(":")[0] for w in r["warnings"]) or "no warning")]),
    "long_run": ("Long run",
                 [("body", lambda r: r["body"]), ("steps (rotation)", lambda r: f"{r['steps']} ({r['rotation_rad']:.2f} rad)"),
                  ("outcome", lambda r: r["outcome"]), ("energy drift", lambda r: f"{_nan(r, 'energy_drift'):.2e}"),
                  ("momentum drift", lambda r: f"{_nan(r, 'momentum_drift'):.2e}"),
                  ("angular momentum drift", lambda r: f"{_nan(r, 'angular_momentum_drift'):.2e}")]),
}


def _markdown(rows):
    out = ["# sphv stress"]
    for sweep, (heading, cols) in TABLES.items():
        mine = [r for r in rows if r["sweep"] == sweep]
        if not mine:
            continue
        out += ["", f"## {heading}", "", "| " + " | ".join(c for c, _ in cols) + " |", "|" + "---|" * len(cols)]
        out += ["| " + " | ".join(f(r) for _, f in cols) + " |" for r in mine]
    return "\n".join(out) + "\n"


def _figures(rows, out: Path):
    from sphv.plots import _plt
    plt = _plt()
    files = []
    ts = [r for r in rows if r["sweep"] == "time_step"]
    if ts:
        fig, ax = plt.subplots(figsize=(7, 0.45 * len(ts) + 1.2))
        for k, r in enumerate(ts):
            for f, good in r["trials"]:
                ax.plot(f, k, "o" if good else "x", c="C2" if good else "C3")
        ax.set_yticks(range(len(ts)), [f"{r['module']}, {r['integrator']}" for r in ts], fontsize=7)
        ax.set_xscale("log")
        ax.axvline(1.0, c="0.5", lw=0.8, ls=":")
        ax.set_xlabel("time-step factor (o stable, x unstable)")
        fig.tight_layout()
        fig.savefig(out / "stress_time_step.png", dpi=130)
        plt.close(fig)
        files.append(out / "stress_time_step.png")
    tol = {"conduction": 0.01, "Stefan": 0.01, "elastic": 0.02}
    dis = [r for r in rows if r["sweep"] == "disorder"]
    series = []
    for op in dict.fromkeys(r["operator"] for r in dis):
        mine = [r for r in dis if r["operator"] == op]
        t = next(v for key, v in tol.items() if op.startswith(key))
        series.append((op, [r["jitter_dx"] for r in mine], [r["L2_error"] / t for r in mine]))
    if series:
        files.append(_series_figure(plt, out / "stress_disorder.png", series, "random displacement (fraction of dx)",
                                    "error / verified tolerance", (1.0, None), xlog=False, fontsize=6))
    sp = [r for r in rows if r["sweep"] == "impact_speed" and r.get("energy_error_max") is not None]
    key_of = lambda r: (r.get("geometry", "axisymmetric"), r["dissipation"], r.get("integrator", "heun"))  # noqa: E731
    series = [(", ".join(key), [r["velocity_m_s"] for r in sp if key_of(r) == key],
               [r["energy_error_max"] for r in sp if key_of(r) == key]) for key in dict.fromkeys(map(key_of, sp))]
    if series:
        files.append(_series_figure(plt, out / "stress_impact_speed.png", series, "impact speed (m/s)",
                                    "max |dE| / KE0 over the impact stage", (0.04, "the seed's 4 %"), xlog=True,
                                    fontsize=7))
    return files


def _series_figure(plt, path: Path, series, xlabel, ylabel, ref, xlog, fontsize):
    """One log-y plot of (label, x, y) series with a dashed reference line ``ref`` = (value, label);
    written to ``path``, which it returns."""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for k, (label, xs, ys) in enumerate(series):
        ax.plot(xs, ys, "o-", c=f"C{k}", label=label)
    ax.axhline(ref[0], c="0.3", lw=0.8, ls="--", label=ref[1])
    if xlog:
        ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=fontsize)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def run(quick=False, out="reports/stress", only=None, echo=print) -> list[dict]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for name, fn in SWEEPS.items():
        if only and name not in only:
            continue
        t0 = time.perf_counter()
        echo(f"stress: {name} ({'quick' if quick else 'full'}) ...")
        got = fn(quick)
        rows += got
        echo(f"stress: {name}: {len(got)} row(s) in {time.perf_counter() - t0:.1f} s")
    (out / "stress.json").write_text(json.dumps(rows, indent=1, default=float))
    (out / "stress.md").write_text(_markdown(rows))
    _figures(rows, out)
    return rows
