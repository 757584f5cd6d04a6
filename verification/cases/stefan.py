"""Stefan cases S1, S2 (S3 and S4, against scikit-fem enthalpy solutions, are in fem_stefan.py).

S1: one-phase Neumann problems (docs/references.md §2a): solidification at the seed's Ste = 6.53
    (wall 300 K) and at Ste = 0.1 (latent heat dominates), and one-phase melting.
S2: two-phase Neumann problems (2b, 2c, 2e): melt at 1380 K against walls at 1180 K and 1000 K,
    with the exact profile checkpoints of 2e, and two-phase melting; the energy of an insulated
    two-phase bar; and two-phase problems with *unequal* solid and liquid properties
    (k_l/k_s = 0.3, 0.43, 3 and c_l != c_s: the general Neumann solution, nu = sqrt(alpha_s/alpha_l)
    != 1, solved by brentq), which exercise the conduction across the phase front.
The front is where the liquid fraction, interpolated linearly between particles, crosses 0.5.

Each problem runs the default scheme (cubic spline, h = 1.3 dx, forward Euler) and, with the
enthalpy model, the drop study's numerics (quintic spline at h = dx, Heun): the scheme the study
uses is verified here too.
"""
from __future__ import annotations

import numpy as np

from sphv.registry import register

from ..harness import Check, Result, Timer
from ..neumann import Neumann, Phase
from .common import box_walls, lattice, level, norms, seed_material
from sphv.kernels import KERNELS
from sphv.particles import make_particles
from sphv.solver import thermal_solver

L_DOM = 20e-6
SAMPLES = 40          # front samples over the run, for the staircase amplitude

#: the drop study's numerics (sphv run's default scene): quintic spline at h = dx, Heun
STUDY = {"kernel": "quintic", "integrator": "heun"}
STUDY_LABEL = "pairwise-quintic-heun/enthalpy"


def stefan_variants(quick, study=False):
    """(label, scheme, scheme options, phase model, phase options).  ``study``: add the drop study's
    numerics (label STUDY_LABEL; run it with ``numerics(label)``)."""
    v = [("pairwise/enthalpy", "pairwise", {}, "enthalpy", {}),
         ("pairwise/apparent", "pairwise", {}, "apparent", {"dT": 4.0})]
    if study:
        v.append((STUDY_LABEL, "pairwise", {}, "enthalpy", {}))
    # The seed's conduction operator is verified in C1-C5, where each of its mechanisms acts alone.  In a
    # Stefan problem two act at once and a result declares one check: its lattice moment runs the front
    # ahead (+2.1-2.2 % in S1/S2 solidification, sqrt(m1^2) - 1 = +2.2 % predicted) and the null 2 dx
    # mode excited by the wall's jump (C1 step) caps the L2(T) order at 1 (0.98-1.00 measured against
    # the operator's limit, where the pairwise scheme reaches 1.1-1.3); with the apparent model a third.
    # So the Stefan cases run the pairwise operator only (both phase models, the seed's enthalpy one
    # among them); the measured figures are in the docs/journal.
    return v


def numerics(label) -> dict:
    """Kernel and integrator of a variant: the drop study's for STUDY_LABEL, else cubic / Euler."""
    return dict(STUDY) if label == STUDY_LABEL else {"kernel": "cubic", "integrator": "euler"}


def front_position(x, f, wall_phase_liquid: bool):
    """First crossing of f = 0.5 going away from the wall at x = 0 (linear interpolation)."""
    order = np.argsort(x)
    x, f = x[order], f[order]
    g = f if not wall_phase_liquid else 1.0 - f          # g rises from 0 (wall phase) to 1
    above = np.flatnonzero(g >= 0.5)
    if above.size == 0:
        return x[-1]
    i = above[0]
    if i == 0:
        return 0.0
    return float(x[i - 1] + (0.5 - g[i - 1]) / (g[i] - g[i - 1]) * (x[i] - x[i - 1]))


def run_neumann(prob: Neumann, N, t_end, scheme, sopts, phase, popts, kernel="cubic", samples=SAMPLES,
                integrator="euler", material=None):
    """1D Neumann problem on [0, L_DOM] with N particles; returns (solver, samples, wall_s), the
    samples an array of rows (t, front position, mean square of T - T_exact over the particles).
    ``material``: the material (default the seed's 36NHTU, equal solid and liquid properties)."""
    steel = material if material is not None else seed_material()[0]
    dx = L_DOM / N
    x = lattice([0.0], [L_DOM], dx)
    melting = prob.T_w > prob.T_m
    p = make_particles(x, dx, [steel], 0, prob.T_0, 1)
    p["f"] = np.full(p.n, 0.0 if melting else 1.0)    # the other phase, also where T_0 = T_m
    walls = box_walls(1, [0.0], [L_DOM], ["dirichlet"], [(prob.T_w, prob.T_0)])
    return sampled_run(p, dx, walls, prob, np.linspace(t_end / samples, t_end, samples),
                       lambda x, f: front_position(x, f, melting), scheme, sopts, phase, popts, kernel, integrator)


def sampled_run(p, dx, walls, prob, times, front_of, scheme, sopts, phase, popts, kernel, integrator):
    """Run a 1D thermal solver on particles ``p`` through ``times``; at each, the row (t, front_of(x, f),
    mean square of T - prob.temperature over the particles).  Returns (solver, rows, wall_s)."""
    kern = KERNELS[kernel]
    rows = []
    with Timer() as tm:
        s = thermal_solver(p, scheme=scheme, options=sopts, kernel=kern, h=kern.h_factor * dx, walls=walls,
                           phase=phase, phase_options=popts, integrator=integrator)
        x = s.p.real("x")[:, 0]
        for t in times:
            s.run(t)
            ms = float(np.mean((s.p.real("T") - prob.temperature(x, t)) ** 2))
            rows.append((t, front_of(x, s.p.real("f")), ms))
    return s, np.array(rows), tm.s


#: front tolerances (relative at the finest level, in dx at every level): the equal-property cases
#: (issue 2) and the unequal-property ones (issue 9: 0.5 dx and 0.5 %)
FRONT_TOL = (1e-2, 1.0)
FRONT_TOL_UNEQUAL = (5e-3, 0.5)


def neumann_result(case, label, title, prob, Ns, t_end, scheme, sopts, phase, popts, checkpoints=None,
                   material=None, front_tol=FRONT_TOL):
    r = Result(case, label, title, f"Neumann solution, lambda = {prob.lam:.8f} (brentq; docs/references.md §2)")
    dT = abs(prob.T_0 - prob.T_w) if prob.T_0 != prob.T_m else abs(prob.T_m - prob.T_w)
    stair = []
    for N in Ns:
        s, fr, w = run_neumann(prob, N, t_end, scheme, sopts, phase, popts, material=material, **numerics(label))
        dx = L_DOM / N
        x = s.p.real("x")[:, 0]
        exact_s = prob.front(fr[:, 0])
        dev = fr[:, 1] - exact_s
        errs = norms(s.p.real("T"), prob.temperature(x, t_end), 1.0, dT)
        # L2 over space and the second half of the run: the front's one-particle staircase makes the
        # error at a single instant depend on where the front happens to sit between particles
        errs["L2_t"] = errs["L2"]
        errs["L2"] = float(np.sqrt(np.mean(fr[SAMPLES // 2:, 2])) / dT)
        errs["front_rel"] = float(abs(dev[-1]) / exact_s[-1])
        errs["front_dx"] = float(abs(dev[-1]) / dx)
        errs["front_max_dx"] = float(np.max(np.abs(dev[SAMPLES // 4:])) / dx)   # after the first quarter
        # RMS front error over the second half of the run, relative to the front: staircase-averaged
        errs["front_rms_rel"] = float(np.sqrt(np.mean((dev[SAMPLES // 2:] / exact_s[SAMPLES // 2:]) ** 2)))
        # staircase: the front's wobble about the smooth analytic path, in particle spacings
        errs["staircase_dx"] = float(np.std(dev[SAMPLES // 4:] - np.mean(dev[SAMPLES // 4:])) / dx)
        if checkpoints is not None:
            xc, Tc = checkpoints
            # the wall (x = 0, T = T_w, imposed) is a known point of the profile
            xs = np.concatenate([[0.0], x])
            Ts = np.concatenate([[prob.T_w], s.p.real("T")])
            errs["checkpoint_max_K"] = float(np.max(np.abs(np.interp(xc, xs, Ts) - Tc)))
        r.levels.append(level(N, dx, errs, s, w))
        stair.append(errs["staircase_dx"])
    r.metrics["s_exact_end_m"] = float(prob.front(t_end))
    r.metrics["front_history"] = {"t": fr[:, 0].tolist(), "sph": fr[:, 1].tolist(),
                                  "exact": prob.front(fr[:, 0]).tolist(), "dx": L_DOM / Ns[-1]}
    r.metrics["staircase_dx"] = stair
    r.profile = {"x": x, "sph": s.p.real("T"), "ref": prob.temperature(x, t_end), "xlabel": "x (m)"}
    r.metrics["front_order"] = r.order("front_rms_rel")
    rel_tol, dx_tol = front_tol
    r.checks = [
        Check("front error / s (finest)", r.levels[-1].errors["front_rel"], "<=", rel_tol,
              "issue tolerance: a front resolved by tens of particles is placed within 1 % at the finest level"
              if front_tol == FRONT_TOL else "issue 9 tolerance for unequal properties: 0.5 % at the finest level, "
              "where the front is resolved by 100+ particles"),
        Check("front error / dx (every level)", max(lv.errors["front_dx"] for lv in r.levels), "<=", dx_tol,
              "the enthalpy method moves the front one particle at a time: within one spacing"
              if front_tol == FRONT_TOL else "issue 9 tolerance: within half a spacing at every level, which the "
              "equal-property fronts (0.02-0.2 dx) meet; a front lag of O(dx) from the pair conductivity fails it"),
        Check("order L2(T) (space-time, second half of the run)", r.order(), ">=", 1.0,
              "zero mushy range: the one-particle staircase at the front caps the order below the conduction "
              "operator's 2 (Voller 1985); at least first order"),
    ]
    if checkpoints is not None:
        r.checks.append(Check("profile checkpoints max |T - T_exact| (K, finest)",
                              r.levels[-1].errors["checkpoint_max_K"], "<=", 3.8,
                              "1 % of the 380 K span between wall and melt, at the exact checkpoints of "
                              "docs/references.md §2e"))
    if "apparent" in label:
        r.expect_fail("order L2(T) (space-time, second half of the run)", "apparent heat capacity smears L over "
                      "dT = 4 K: it solves a mushy-range problem whose dT -> 0 limit is the Neumann solution; its "
                      "O(dT) deviation from the sharp profile is a floor that the resolution does not reduce")
    return r


@register("case", "S1", doc="One-phase Neumann solidification (Ste 6.53 and 0.1) and melting, vs the analytic front")
def case_s1(quick=False):
    steel, _ = seed_material()
    ph = Phase(steel.conductivity, steel.density, steel.heat_capacity)
    L, Tm = steel.latent_heat, steel.melting_temperature
    Ns = (50, 100, 200) if quick else (50, 100, 200, 400)
    problems = [
        ("S1.solid-ste6.5", "one-phase solidification, melt at T_m, wall 300 K (Ste = 6.53), t = 1 us",
         Neumann.one_phase(ph, L, 300.0, Tm), 1e-6),
        ("S1.solid-ste0.1", "one-phase solidification, wall 1265 K (Ste = 0.10), t = 4 us",
         Neumann.one_phase(ph, L, Tm - 0.1 * L / ph.c, Tm), 4e-6),
        ("S1.melt-ste1", "one-phase melting, solid at T_m, wall 1430 K (Ste = 1.0), t = 2 us",
         Neumann.one_phase(ph, L, Tm + L / ph.c, Tm), 2e-6),
    ]
    if quick:
        problems = problems[:2]
    out = []
    for case, title, prob, t_end in problems:
        for label, scheme, sopts, phase, popts in stefan_variants(quick, study=True):
            if phase == "apparent" and popts["dT"] > APPARENT_MAX_FRACTION * abs(prob.T_m - prob.T_w):
                continue
            out.append(neumann_result(case, label, title, prob, Ns, t_end, scheme, sopts, phase, popts))
    return out


#: the apparent model is compared with a sharp front only where its mushy range is a small part of the
#: driving temperature difference (dT = 4 K against 980 K and 150 K; at Ste 0.1 the 15 K difference
#: would make it 27 %, a different problem whose dT -> 0 limit the model is not run to)
APPARENT_MAX_FRACTION = 0.03


# docs/references.md §2e, t = 1 us (the wall point x = 0 and the front point, which is T_m by definition,
# are left out: they are the boundary and front conditions)
CHECKPOINTS_1000 = (np.array([0.74370, 1.48740, 2.00000, 4.46220, 5.00000]) * 1e-6,
                    np.array([1077.6390, 1151.9828, 1199.7749, 1327.8584, 1340.2173]))


@register("case", "S2", doc="Two-phase Neumann solidification (walls 1180 K, 1000 K) and melting; insulated energy")
def case_s2(quick=False):
    steel, _ = seed_material()
    ph = Phase(steel.conductivity, steel.density, steel.heat_capacity)
    L, Tm = steel.latent_heat, steel.melting_temperature
    Ns = (50, 100, 200) if quick else (50, 100, 200, 400)
    problems = [
        ("S2.solid-1000", "two-phase solidification, melt 1380 K, wall 1000 K, t = 1 us",
         Neumann.two_phase(ph, ph, L, 1000.0, Tm, 1380.0), CHECKPOINTS_1000),
        ("S2.solid-1180", "two-phase solidification, melt 1380 K, wall 1180 K, t = 1 us",
         Neumann.two_phase(ph, ph, L, 1180.0, Tm, 1380.0), None),
        ("S2.melt-1480", "two-phase melting, solid 1080 K, wall 1480 K, t = 1 us",
         Neumann.two_phase(ph, ph, L, 1480.0, Tm, 1080.0), None),
    ]
    if quick:
        problems = problems[:2]
    out = []
    for case, title, prob, cp in problems:
        for label, scheme, sopts, phase, popts in stefan_variants(quick, study=True):
            out.append(neumann_result(case, label, title, prob, Ns, 1e-6, scheme, sopts, phase, popts, cp))
    out += energy_results(quick)
    out += unequal_results(quick)
    return out


#: unequal solid and liquid properties (k_s, k_l W/(m K), c_s, c_l J/(kg K)), wall and initial T (K);
#: rho, T_m and L are the seed's.  k_l/k_s spans 0.3-3, c_l != c_s throughout.
UNEQUAL = [
    ("S2.unequal-k0.43", "two-phase solidification, k_l/k_s = 0.43, c_l/c_s = 1.2, melt 1380 K, wall 1070 K "
     "(Ste 1.4)", (28.0, 12.0, 560.0, 672.0), 1070.0, 1380.0),
    ("S2.unequal-k3", "two-phase solidification, k_l/k_s = 3, c_l/c_s = 0.86, melt 1380 K, wall 1070 K",
     (12.0, 36.0, 560.0, 480.0), 1070.0, 1380.0),
    ("S2.unequal-k0.3", "two-phase solidification, k_l/k_s = 0.3, c_l/c_s = 1.34, melt 1380 K, wall 1000 K",
     (28.0, 8.4, 560.0, 750.0), 1000.0, 1380.0),
    ("S2.unequal-melt", "two-phase melting, k_l/k_s = 0.43, c_l/c_s = 1.2, solid 1080 K, wall 1480 K",
     (28.0, 12.0, 560.0, 672.0), 1480.0, 1080.0),
]


def unequal_material(ks, kl, cs, cl):
    """The seed's 36NHTU with the given solid and liquid conductivity and heat capacity."""
    from sphv.materials import material_from_dict
    steel, _ = seed_material()
    return material_from_dict({
        "name": f"36NHTU, k {ks:g}/{kl:g} W/(m K), c {cs:g}/{cl:g} J/(kg K)",
        "density": f"{steel.density} kg/m^3", "melting_temperature": f"{steel.melting_temperature} K",
        "latent_heat": f"{steel.latent_heat} J/kg", "conductivity": f"{ks} W/(m*K)",
        "conductivity_liquid": f"{kl} W/(m*K)", "heat_capacity": f"{cs} J/(kg*K)",
        "heat_capacity_liquid": f"{cl} J/(kg*K)"})


def unequal_problem(props, T_w, T_0):
    ks, kl, cs, cl = props
    steel, _ = seed_material()
    solid, liquid = Phase(ks, steel.density, cs), Phase(kl, steel.density, cl)
    melting = T_w > steel.melting_temperature
    grow, other = (liquid, solid) if melting else (solid, liquid)
    return Neumann.two_phase(grow, other, steel.latent_heat, T_w, steel.melting_temperature, T_0)


def unequal_results(quick):
    """Two-phase Neumann problems with unequal solid and liquid properties, enthalpy model, default and
    drop-study numerics (the apparent model is shown on the equal-property problems above)."""
    Ns = (100, 200, 400, 800)       # the 0.5 % at the finest level needs the front resolved by 100+ spacings
    out = []
    for case, title, props, T_w, T_0 in ((UNEQUAL[0], UNEQUAL[3]) if quick else UNEQUAL):
        prob = unequal_problem(props, T_w, T_0)
        mat = unequal_material(*props)
        for label, scheme, sopts, phase, popts in stefan_variants(True, study=True):
            if phase != "enthalpy":
                continue
            r = neumann_result(case, label, title, prob, Ns, 1e-6, scheme, sopts, phase, popts, material=mat,
                               front_tol=FRONT_TOL_UNEQUAL)
            r.metrics["nu"] = float(np.sqrt(prob.grow.alpha / prob.other.alpha))
            r.checks.append(Check("observed order of the RMS front error", r.metrics["front_order"], ">=", 0.8,
                                  "the enthalpy front error is O(dx) (its one-particle staircase): first order; "
                                  "0.8 for the staircase's scatter between levels"))
            out.append(r)
    return out


def energy_results(quick):
    """An insulated 1D bar, half melt at 1380 K, half solid at 1250 K (contact at 1315 K > T_m, so the
    solid next to the melt melts): sum m e, sensible plus latent, must stay constant to round-off."""
    steel, _ = seed_material()
    out = []
    for label, scheme, sopts, phase, popts in stefan_variants(quick):
        r = Result("S2.energy", label, "insulated two-phase bar (melt 1380 K | solid 1250 K), t = 2 us",
                   "exact: total energy (sensible + latent) is invariant")
        for N in (50, 100, 200):
            dx = L_DOM / N
            x = lattice([0.0], [L_DOM], dx)
            T0 = np.where(x[:, 0] < L_DOM / 2, 1380.0, 1250.0)
            p = make_particles(x, dx, [steel], 0, T0, 1)
            walls = box_walls(1, [0.0], [L_DOM], ["insulated"], [(0, 0)])
            with Timer() as tm:
                s = thermal_solver(p, scheme=scheme, options=sopts, h=1.3 * dx, walls=walls, phase=phase,
                                   phase_options=popts)
                e0 = s.energy()
                s.run(2e-6)
            mushy_or_changed = int(np.sum((s.p.real("f") > 0) & (x[:, 0] >= L_DOM / 2)))
            r.levels.append(level(N, dx, {"energy_drift": abs(s.energy() - e0) / e0,
                                          "melted_particles": mushy_or_changed}, s, tm.s))
        r.checks = [Check("relative energy drift", max(lv.errors["energy_drift"] for lv in r.levels), "<=", 1e-10,
                          "pairwise exchange and mirror walls: round-off only (issue tolerance 1e-10)"),
                    Check("particles of the solid half that melted (finest)", r.levels[-1].errors["melted_particles"],
                          ">=", 1, "the test must exercise phase change: the solid half next to the melt melts")]
        out.append(r)
    return out


# ------------------------------------------------------------------------------------------------------
# S5: the melt freezing on the substrate (the drop study's contact, in 1D, with its exact solution)

S5_HALF = 20e-6        # each half-space, m: 5.9 sqrt(alpha t) of the iron at t_end (its far end is not felt)
S5_T_END = 0.5e-6
S5_T_MELT, S5_T_SUB = 1380.0, 300.0


def substrate_problem():
    from ..neumann import NeumannOnSubstrate
    steel, iron = seed_material()
    ph = Phase(steel.conductivity, steel.density, steel.heat_capacity)
    sub = Phase(iron.conductivity, iron.density, iron.heat_capacity)
    return NeumannOnSubstrate(ph, ph, sub, steel.latent_heat, steel.melting_temperature, S5_T_MELT, S5_T_SUB)


def run_on_substrate(prob, N, scheme, sopts, phase, popts, kernel="cubic", integrator="euler", samples=60):
    """The study's two materials in 1D: iron on [-S5_HALF, 0] at 300 K, the 36NHTU melt on
    [0, S5_HALF] at 1380 K, far ends held at their initial temperatures.  Returns (solver, rows of
    (t, front, mean square of T - T_exact)); samples geometric in time, so the layer's first few
    particles are seen."""
    steel, iron = seed_material()
    dx = S5_HALF / N
    x = lattice([-S5_HALF], [S5_HALF], dx)
    mat = (x[:, 0] < 0).astype(np.int32)                  # 0: the drop's steel, 1: iron
    p = make_particles(x, dx, [steel, iron], mat, np.where(mat == 0, S5_T_MELT, S5_T_SUB), 1)
    p["f"] = np.where(mat == 0, 1.0, 0.0)
    walls = box_walls(1, [-S5_HALF], [S5_HALF], ["dirichlet"], [(S5_T_SUB, S5_T_MELT)])
    return sampled_run(p, dx, walls, prob, np.geomspace(S5_T_END / 400, S5_T_END, samples),
                       lambda x, f: front_position(x[x > 0], f[x > 0], False),     # in the drop's steel
                       scheme, sopts, phase, popts, kernel, integrator)


#: layer thicknesses (in particle spacings, k to 2k) over which S5 reports the front's largest relative
#: error: the drop study's frozen layer D0/(2V) after contact (150 m/s) is 0.63 um, 1.3 / 2.5 / 5 / 10 dx at
#: 16-128 per diameter
S5_LAYERS_DX = (1.0, 2.0, 4.0, 8.0, 16.0)


@register("case", "S5", doc="Melt freezing on a conducting substrate (three-region Neumann solution), the study's contact")
def case_s5(quick=False):
    prob = substrate_problem()
    dT = S5_T_MELT - S5_T_SUB
    Ns = (50, 100, 200) if quick else (50, 100, 200, 400)
    out = []
    for label, scheme, sopts, phase, popts in stefan_variants(quick, study=True):
        if quick and phase != "enthalpy":
            continue
        r = Result("S5", label, "36NHTU melt at 1380 K meets iron at 300 K: a solid layer grows between them, "
                   f"t = {S5_T_END * 1e6:g} us",
                   f"three-region Neumann solution, lambda = {prob.lam:.8f}, contact T_i = {prob.T_i:.2f} K "
                   "(brentq; verification/neumann.py)")
        pooled = []
        for N in Ns:
            s, fr, w = run_on_substrate(prob, N, scheme, sopts, phase, popts, **numerics(label))
            dx = S5_HALF / N
            xs = s.p.real("x")[:, 0]
            T = s.p.real("T")
            exact_s = prob.front(fr[:, 0])
            dev = fr[:, 1] - exact_s
            late = fr[:, 0] >= S5_T_END / 2
            errs = norms(T, prob.temperature(xs, S5_T_END), 1.0, dT)
            errs["L2"] = float(np.sqrt(np.mean(fr[late, 2])) / dT)     # space-time, second half (S1, S2)
            errs["front_rel"] = float(abs(dev[-1]) / exact_s[-1])
            established = exact_s >= 2.0 * dx                         # a layer of two particles or more
            errs["front_max_dx"] = float(np.max(np.abs(dev[established])) / dx)
            errs["front_rms_rel"] = float(np.sqrt(np.mean((dev[late] / exact_s[late]) ** 2)))
            # contact temperature: each side's profile extrapolated linearly to x = 0, averaged (C2's)
            i = int(np.argmin(np.abs(xs + dx / 2)))
            tl = T[i] + (T[i] - T[i - 1]) / 2
            tr = T[i + 1] - (T[i + 2] - T[i + 1]) / 2
            errs["T_i_err"] = float(abs(0.5 * (tl + tr) - prob.T_i) / dT)
            r.levels.append(level(N, dx, errs, s, w))
            pooled += [(si / dx, d / si) for si, d in zip(exact_s, dev)]
        pooled = np.array(pooled)
        # the largest relative error of the layer's thickness while it is k to 2k particles thick (all levels)
        r.metrics["front_rel_max_at_layer_dx"] = {
            f"{k:g}-{2 * k:g}": float(np.max(np.abs(pooled[(pooled[:, 0] >= k) & (pooled[:, 0] < 2 * k), 1])))
            for k in S5_LAYERS_DX if np.any((pooled[:, 0] >= k) & (pooled[:, 0] < 2 * k))}
        r.metrics["lambda"], r.metrics["T_i_K"] = prob.lam, prob.T_i
        r.metrics["front_order"] = r.order("front_rms_rel")
        r.profile = {"x": xs, "sph": T, "ref": prob.temperature(xs, S5_T_END), "xlabel": "x (m)"}
        r.checks = [
            Check("front error / s (finest)", r.levels[-1].errors["front_rel"], "<=", 1e-2,
                  "as S1/S2: a layer of tens of particles (54 dx at the end of the finest level) within 1 %"),
            Check("front error / dx, layer of 2 dx or more (every level)",
                  max(lv.errors["front_max_dx"] for lv in r.levels), "<=", 1.0,
                  "the enthalpy method moves the front one particle at a time: within one spacing once the "
                  "layer holds two"),
            Check("contact temperature error (of T_melt - T_sub, finest)", r.levels[-1].errors["T_i_err"], "<=", 1e-2,
                  "C2's bound: the harmonic-mean flux keeps the contact temperature; 1 % (11 K)"),
            Check("order L2(T) (space-time, second half of the run)", r.order(), ">=", 0.8,
                  "a discontinuous start (C2: first order, 0.8 pre-asymptotic) with the front's staircase "
                  "(S1/S2: at least first order)"),
        ]
        out.append(r)          # (the apparent model's O(dT) floor, S1/S2's expected failure, is below
    return out                 # this case's errors: it passes every check here, order 1.36)
