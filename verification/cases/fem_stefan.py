"""Stefan cases against scikit-fem enthalpy-Kirchhoff solutions the harness computes (verification/fem.py).

S3: two-phase Neumann solidification (melt 1380 K, t = 1 us): S2's problem (wall 1000 K, equal solid
    and liquid properties) and three melts with k_l != k_s and c_l != c_s (wall 1070 K).  The FEM
    (``enthalpy_fem``: lumped nodal energies, P1 Kirchhoff potential, BDF2, Newton) is checked against
    the analytic solution (unequal properties, brentq) on three meshes, then the SPH is compared with
    the finest FEM solution: L2(T), its order, and the front (0.5 dx at every level, 0.5 % at the finest).
S4: 2D solidification of a 36NHTU melt disc (1380 K, R = 4 um) resting on an iron block (300 K),
    insulated, by symmetry the half x >= 0: solid fraction of the drop against time, the front along
    the axis and T at the end, against ``stefan_fem`` (latent heat integrated over each element) on
    four nested meshes, Richardson-extrapolated in h, with an error estimate (see the checks).
"""
from __future__ import annotations

import numpy as np
from skfem import ElementLineP1, MeshLine

from sphv.kernels import KERNELS
from sphv.particles import make_particles
from sphv.registry import register
from sphv.solver import thermal_solver

from ..fem import disc_on_block_mesh, enthalpy_fem, refined_disc_mesh, stefan_fem
from ..harness import Check, Result, Timer
from ..neumann import Neumann, Phase
from .common import box_walls, lattice, level, norms, seed_material
from .stefan import FRONT_TOL, FRONT_TOL_UNEQUAL, front_position, numerics, stefan_variants, unequal_material


def _fem_front(x, f):
    return front_position(x, f, wall_phase_liquid=False)


#: S3's problems: (case, k_s, k_l, c_s, c_l (SI), wall T, domain length).  None: the shipped material
#: (k 28, c 560 in both phases).  T_m 1280 K, melt 1380 K, t = 1 us.  The domain is long enough that the
#: far wall (held at 1380 K) is outside the liquid's thermal layer, erfc(L / (2 sqrt(alpha_l t))) <= 1e-8,
#: so the semi-infinite Neumann solution holds on it (40 um for the most diffusive melt).
S3_PROBLEMS = (
    ("S3", None, 1000.0, 20e-6),
    ("S3.kl0.43", (28.0, 12.0, 560.0, 672.0), 1070.0, 20e-6),     # the new-user case, Ste_s 1.4
    ("S3.kl2.3", (12.0, 28.0, 560.0, 672.0), 1070.0, 20e-6),
    ("S3.kl3", (28.0, 84.0, 560.0, 450.0), 1070.0, 40e-6),
)
S3_SPACING = 20e-6      # SPH levels: N particles per 20 um (dx = 20 um / N) whatever the domain length


def _run_neumann_mat(prob, mat, N, length, t_end, scheme, sopts, phase, popts, samples=4, kernel="cubic",
                     integrator="euler", times=(), on_sample=None):
    """:func:`~verification.cases.stefan.run_neumann` for a given material and domain length: 1D,
    particles on [0, length] at dx = S3_SPACING / N, wall at x = 0 held at T_w, far wall at T_0, the melt
    liquid (f = 1).  ``on_sample(t, solver)`` is called at each of ``times``.  Returns (solver, wall_s)."""
    dx = S3_SPACING / N
    x = lattice([0.0], [length], dx)
    p = make_particles(x, dx, [mat], 0, prob.T_0, 1)
    p["f"] = np.full(p.n, 1.0)
    walls = box_walls(1, [0.0], [length], ["dirichlet"], [(prob.T_w, prob.T_0)])
    kern = KERNELS[kernel]
    with Timer() as tm:
        s = thermal_solver(p, scheme=scheme, options=sopts, kernel=kern, h=kern.h_factor * dx, walls=walls,
                           phase=phase, phase_options=popts, integrator=integrator)
        stops = sorted(set(np.linspace(t_end / samples, t_end, samples).tolist()) | set(map(float, times)))
        for t in stops:
            s.run(t)
            if on_sample is not None and any(abs(t - u) <= 1e-12 * t_end for u in times):
                on_sample(t, s)
    return s, tm.s


def s3_sample_times(t_end):
    """The 11 instants over the second half of the run at which S3 compares SPH and FEM (as S2 does
    against the analytic solution: the one-particle staircase makes a single instant's error depend on
    where the front sits between particles)."""
    return np.linspace(0.5 * t_end, t_end, 11)


def s3_fem(mat, prob, length, n, t_end=1e-6):
    """The 1D enthalpy-Kirchhoff FEM of an S3 problem on ``n`` elements (n/2 BDF2 steps, graded towards
    t = 0), and its errors against the analytic solution at t_end (where it judges the SPH) and at 11
    times over the second half of the run: their RMS is the convergence measure (the nodal enthalpy
    method's one-node staircase makes the error at one instant depend on where the front sits between
    nodes; the maximum is reported beside it)."""
    mesh = MeshLine(np.linspace(0.0, length, n + 1))
    x = mesh.p[0]
    dT = abs(prob.T_0 - prob.T_w)
    rows = []

    fields = []

    def cb(t, T, f):
        fields.append(np.array(T, float))
        s_ex = float(prob.front(t))
        rows.append((norms(T, prob.temperature(x, t), 1.0, dT)["L2"], abs(_fem_front(x, f[:, 0]) - s_ex) / s_ex))
    st = {}
    with Timer() as tm:
        T, f, basis, its, _ = enthalpy_fem(mesh, ElementLineP1(), np.zeros(n, int), [mat], np.full(n, prob.T_0),
                                           t_end, n // 2, dirichlet=(np.array([0, n]), np.array([prob.T_w, prob.T_0])),
                                           samples=s3_sample_times(t_end), callback=cb,
                                           time="bdf2", grading=2.0, extrapolate=True, stats=st)
    rows = np.array(rows)
    return {"n": n, "x": x, "T": T, "T_samples": fields, "wall_s": tm.s, "newton": its, "newton_max_per_step": st["newton_max_per_step"],
            "steps": st["steps"], "front": _fem_front(x, f[:, 0]),
            "L2_exact": float(rows[-1, 0]), "L2_exact_rms": float(np.sqrt(np.mean(rows[:, 0] ** 2))),
            "L2_exact_max": float(rows[:, 0].max()), "front_rel_exact": float(rows[-1, 1]),
            "front_rel_exact_max": float(rows[:, 1].max())}


@register("case", "S3", doc="Two-phase Neumann solidification, equal and unequal solid/liquid k and c: SPH against "
          "a converged scikit-fem enthalpy-Kirchhoff solution")
def case_s3(quick=False):
    """The equal-property problem with every Stefan variant (levels 50-400 per 20 um, S2's front
    tolerances); the unequal-property ones (full set only: the quick set has their analytic twins in S2)
    with the enthalpy model, default and drop-study numerics, at 100-800 per 20 um against a finer FEM,
    held to issue 9's 0.5 dx / 0.5 %, which the front's +-0.2 dx staircase meets only where the front is
    resolved by 50+ particles."""
    t_end = 1e-6
    problems = S3_PROBLEMS[:1] if quick else S3_PROBLEMS
    out = []
    for case, props, T_w, length in problems:
        equal = props is None
        Ns = ((50, 100, 200) if quick else (50, 100, 200, 400)) if equal else (100, 200, 400, 800)
        rel_tol, dx_tol = FRONT_TOL if equal else FRONT_TOL_UNEQUAL
        mat = seed_material()[0] if props is None else unequal_material(*props)
        ks, kl = mat.conductivity, mat.conductivity_liquid or mat.conductivity
        cs, cl = mat.heat_capacity, mat.heat_capacity_liquid or mat.heat_capacity
        solid, liquid = Phase(ks, mat.density, cs), Phase(kl, mat.density, cl)
        prob = Neumann.two_phase(solid, liquid, mat.latent_heat, T_w, mat.melting_temperature, 1380.0)
        dT = 1380.0 - T_w
        per20 = ((800, 1600, 3200) if quick else (1200, 2400, 4800)) if equal else (2400, 4800, 9600)  # per 20 um
        fem = [s3_fem(mat, prob, length, int(round(m * length / 20e-6)), t_end) for m in per20]
        ref = fem[-1]
        fem_order = float(-np.polyfit(np.log([f["n"] for f in fem]), np.log([f["L2_exact_rms"] for f in fem]), 1)[0])
        nu = float(np.sqrt(solid.alpha / liquid.alpha))
        title = (f"two-phase solidification, k_s {ks:g} k_l {kl:g} W/(m K), c_s {cs:g} c_l {cl:g} J/(kg K), "
                 f"melt 1380 K, wall {T_w:g} K, t = 1 us (nu = {nu:.3f}, lambda = {prob.lam:.6f})")
        for label, scheme, sopts, phase, popts in stefan_variants(quick, study=True):
            if not equal and phase != "enthalpy":
                continue
            r = Result(case, label, title, f"scikit-fem P1 enthalpy-Kirchhoff (lumped energies, BDF2), "
                       f"{ref['n']} elements, {ref['steps']} steps; itself checked against the Neumann solution")
            times = s3_sample_times(t_end)
            for N in Ns:
                sq = []

                def sample(t, sol):
                    i = int(np.argmin(np.abs(times - t)))
                    xq = sol.p.real("x")[:, 0]
                    sq.append(norms(sol.p.real("T"), np.interp(xq, ref["x"], ref["T_samples"][i]), 1.0, dT)["L2"])
                s, w = _run_neumann_mat(prob, mat, N, length, t_end, scheme, sopts, phase, popts, times=times,
                                        on_sample=sample, **numerics(label))
                xs = s.p.real("x")[:, 0]
                Tf = np.interp(xs, ref["x"], ref["T"])
                errs = norms(s.p.real("T"), Tf, 1.0, dT)
                errs["L2_t"] = errs["L2"]                          # at t_end alone
                errs["L2"] = float(np.sqrt(np.mean(np.square(sq))))   # RMS over the second half of the run
                dx = S3_SPACING / N
                fr = front_position(xs, s.p.real("f"), wall_phase_liquid=False)
                errs["front_vs_fem_dx"] = float(abs(fr - ref["front"]) / dx)
                errs["front_vs_fem_rel"] = float(abs(fr - ref["front"]) / ref["front"])
                errs["front_vs_exact_rel"] = float(abs(fr - prob.front(t_end)) / prob.front(t_end))
                errs["L2_vs_exact"] = norms(s.p.real("T"), prob.temperature(xs, t_end), 1.0, dT)["L2"]
                r.levels.append(level(N, dx, errs, s, w))
            r.metrics["fem"] = [{k: v for k, v in f.items() if k not in ("x", "T", "T_samples")} for f in fem]
            r.metrics["fem_observed_order"] = fem_order
            r.metrics["lambda"] = prob.lam
            r.metrics["nu"] = nu
            r.metrics["s_exact_m"] = float(prob.front(t_end))
            r.profile = {"x": xs, "sph": s.p.real("T"), "ref": Tf, "xlabel": "x (m)"}
            fin = r.levels[-1]
            sph_err = fin.errors["L2"]
            r.checks = [
                Check("FEM L2 error vs analytic (finest)", ref["L2_exact_rms"], "<=", 0.1 * sph_err,
                      "the reference must be 10x more accurate than the SPH it judges (finest SPH level), in the "
                      "measure it judges it by (RMS over the second half of the run; its error is known exactly)"),
                Check("FEM front error vs analytic / tolerance", ref["front_rel_exact"] / rel_tol, "<=", 0.1,
                      f"the reference's own front error at t = 1 us must be 10x below the {100 * rel_tol:g} % the "
                      "SPH front is held to"),
                Check("FEM observed order vs analytic", fem_order, ">=", 0.8,
                      "sharp enthalpy FEM, RMS of L2(T) over the second half of the run: first order expected (the "
                      "front crosses the nodes one by one)"),
                Check("SPH L2 vs FEM (finest)", sph_err, "<=", 1e-2, "as S2: well under 1 % of the wall-melt span"),
                Check("order SPH L2 vs FEM", r.order(), ">=", 1.0, "as S2 (L2 over space and the second half of "
                      "the run): at least first order"),
                Check("front vs FEM front (every level, in dx)", max(lv.errors["front_vs_fem_dx"] for lv in r.levels),
                      "<=", dx_tol, "the enthalpy front moves one particle at a time: within one spacing of the "
                      "converged front" if equal else "issue 9 tolerance: a correct flux keeps the front within "
                      "half a spacing of the converged front"),
                Check("front vs FEM front / s (finest)", fin.errors["front_vs_fem_rel"], "<=", rel_tol,
                      f"{'S2' if equal else 'issue 9'} tolerance: {100 * rel_tol:g} % at the finest level "
                      f"({rel_tol * ref['front'] / fin.dx:.2f} dx there)"),
            ]
            if label.startswith("seed"):
                r.expect_fail("order SPH L2 vs FEM", "seed two-pass operator: lattice first-moment bias (C1): an "
                              "error floor (~0.6 % at N = 400) that caps the order")
            elif "apparent" in label:
                r.expect_fail("front vs FEM front / s (finest)", "apparent heat capacity (dT = 4 K) solves the "
                              "mushy-range problem; the FEM reference is the sharp one")
            out.append(r)
    return out


R = 4e-6
YC = 0.5 * R
W = 12e-6
H = 5e-6
T_END = 0.4e-6
SAMPLE_T = (0.05e-6, 0.1e-6, 0.2e-6, 0.3e-6, 0.4e-6)


def _half_positions(dx, W=W, H=H):
    blk = lattice([0.0, -H], [W / 2, 0.0], dx)
    top = lattice([0.0, 0.0], [W / 2, YC + R + dx], dx)
    top = top[top[:, 0] ** 2 + (top[:, 1] - YC) ** 2 < R ** 2]
    x = np.concatenate([blk, top])
    return x, (x[:, 1] > 0).astype(np.int32)


def _axis_front(y, f):
    """Front on the axis: first crossing of f = 0.5 going up from the contact (y = 0); nan when the
    column holds no drop (a level too coarse to have particles there)."""
    keep = y > 0
    if not keep.any():
        return float("nan")
    return front_position(y[keep], f[keep], wall_phase_liquid=False)


#: S4's FEM levels: the base mesh (spacing 0.4 um) refined k times (nested: h = 0.4, 0.2, 0.1, 0.05 um)
#: with S4_STEPS * 2^k BDF2 steps (graded towards t = 0): the step shrinks with the mesh, so the front
#: takes the same number of steps to cross an element at every level (the time error of the sharp
#: front depends on that number, not on the step alone: at a fixed 200 steps it grows from level to
#: level and spoils the extrapolation in h).  The time error is measured on level S4_TIME_LEVEL with
#: 2x and 4x its steps.
S4_BASE_HM = 0.4e-6
S4_LEVELS = (0, 1, 2, 3)
S4_STEPS = 50
S4_TIME_LEVEL = 1


def _axis_front_T(y, T, Tm):
    """FEM front on the axis: the first T_m crossing of the P1 temperature going up from the contact."""
    o = np.argsort(y)
    y, T = y[o], T[o]
    up = np.flatnonzero(T >= Tm)
    if up.size == 0:
        return float(y[-1])
    i = up[0]
    if i == 0:
        return 0.0
    return float(y[i - 1] + (Tm - T[i - 1]) / (T[i] - T[i - 1]) * (y[i] - y[i - 1]))


def _fem_s4(steel, iron, refine, nsteps, axisymmetric=False):
    """One FEM level of S4 (``axisymmetric``: A4's sphere on a cylindrical block, the same section
    read as (r, z) with the r-weighted weak form)."""
    mesh, drop = disc_on_block_mesh(R, YC, W, H, S4_BASE_HM, half=True)
    mesh, drop = refined_disc_mesh(mesh, R, YC, refine)
    axis = np.flatnonzero((np.abs(mesh.p[0]) < 1e-9 * W) & (mesh.p[1] >= 0))
    rec = []
    st = {}
    with Timer() as tm:
        T, phi, info = stefan_fem(mesh, drop.astype(int), [iron, steel], np.where(drop, 1380.0, 300.0), T_END,
                                  nsteps, samples=SAMPLE_T, callback=lambda t, T, f: rec.append((T, f)),
                                  grading=2.0, stats=st, axisymmetric=axisymmetric)
    m = info["measure"]
    solid = [1.0 - float(np.sum((m * f)[drop]) / np.sum(m[drop])) for _, f in rec]
    front = [_axis_front_T(mesh.p[1, axis], Tn[axis], steel.melting_temperature) for Tn, _ in rec]
    return {"hm": S4_BASE_HM / 2 ** refine, "steps": nsteps, "nodes": mesh.p.shape[1], "wall_s": tm.s,
            "newton": st["newton"], "newton_max_per_step": st["newton_max_per_step"],
            "factorisations": st["factorisations"], "gmres_iterations": st["gmres_iterations"],
            "energy_drift": abs(st["energy_end"] - st["energy_start"]) / st["energy_start"],
            "solid": solid, "front": front, "T": T, "mesh": mesh}


def richardson(q, ratio=2.0):
    """Richardson extrapolation of q on three levels refined by ``ratio`` (q: (3, samples), coarse to
    fine), with one order p common to the samples: p = log_r(sum |q0 - q1| / sum |q1 - q2|),
    q* = q2 + (q2 - q1) / (r^p - 1).  Returns (q*, p, the per-sample orders)."""
    q = np.asarray(q, float)
    d01, d12 = q[0] - q[1], q[1] - q[2]
    with np.errstate(divide="ignore", invalid="ignore"):
        per = np.log(d01 / d12) / np.log(ratio)
        p = float(np.log(np.sum(np.abs(d01)) / np.sum(np.abs(d12))) / np.log(ratio))
    same_sign = np.all(np.sign(d01) == np.sign(d12))
    if not (same_sign and np.isfinite(p) and p > 0):
        return np.full(q.shape[1], np.nan), p, per
    return q[2] + (q[2] - q[1]) / (ratio ** p - 1.0), p, per


def s4_reference(steel, iron, axisymmetric=False):
    """The S4 reference: FEM on the nested levels, Richardson-extrapolated in h, with its error estimate
    (see the checks' reasons) and the time error measured on one level (``axisymmetric``: A4's)."""
    fem = [_fem_s4(steel, iron, k, S4_STEPS * 2 ** k, axisymmetric) for k in S4_LEVELS]
    out = {"fem": fem}
    for key in ("solid", "front"):
        q = np.array([f[key] for f in fem])
        fine, p_fine, per_fine = richardson(q[1:])
        coarse, p_coarse, per_coarse = richardson(q[:-1])
        out[key] = fine
        out[key + "_order"] = p_fine
        out[key + "_order_coarse_levels"] = p_coarse
        out[key + "_orders_per_sample"] = per_fine
        out[key + "_space_err"] = np.abs(fine - coarse)
    n0 = S4_STEPS * 2 ** S4_TIME_LEVEL
    tl = [fem[S4_LEVELS.index(S4_TIME_LEVEL)], _fem_s4(steel, iron, S4_TIME_LEVEL, 2 * n0, axisymmetric),
          _fem_s4(steel, iron, S4_TIME_LEVEL, 4 * n0, axisymmetric)]
    out["time_levels"] = tl
    for key in ("solid", "front"):
        q = np.array([f[key] for f in tl])
        d01, d12 = np.abs(q[0] - q[1]), np.abs(q[1] - q[2])
        pt = float(np.log(d01.sum() / d12.sum()) / np.log(2.0)) if d12.sum() > 0 else np.inf
        out[key + "_time_order"] = pt
        # the error of the levels' own step (the coarsest of the three): |q_n - q_2n| 2^p / (2^p - 1)
        r = 2.0 ** min(pt, 2.0)
        out[key + "_time_err"] = d01 * r / (r - 1.0) if pt > 0 else np.full(d01.shape, np.nan)
        out[key + "_err"] = out[key + "_space_err"] + out[key + "_time_err"]
    out["finest"] = fem[-1]
    return out


def disc_level(p, x, dx, num, scheme, sopts, phase, popts, **solver_kw):
    """One SPH level of the melt disc (S4) or sphere (A4, ``geometry=``) on a block: the drop's solid
    fraction (by mass) and its front beside the axis at SAMPLE_T.  ``solver_kw``: walls or geometry.
    Returns (solver, solid fractions, fronts, wall s)."""
    kern = KERNELS[num["kernel"]]
    solid, front = [], []
    with Timer() as tm:
        s = thermal_solver(p, scheme=scheme, options=sopts, kernel=kern, h=kern.h_factor * dx, phase=phase,
                           phase_options=popts, integrator=num["integrator"], **solver_kw)
        drop = s.p.real("mat") == 1
        md = s.p.real("m")[drop]
        col = drop & (np.abs(x[:, 0] - dx / 2) < 1e-3 * dx)
        for t in SAMPLE_T:
            s.run(t)
            fd = s.p.real("f")
            solid.append(1.0 - float(np.sum(md * fd[drop]) / md.sum()))
            front.append(_axis_front(x[col, 1], fd[col]))
    return s, solid, front, tm.s


def _fem_T_at(fem, pts):
    from matplotlib.tri import LinearTriInterpolator, Triangulation
    m = fem["mesh"]
    it = LinearTriInterpolator(Triangulation(m.p[0], m.p[1], m.t.T), fem["T"])
    v = np.ma.masked_invalid(it(pts[:, 0], pts[:, 1]))
    bad = np.ma.getmaskarray(v)
    if bad.any():                  # sagitta points just outside the polygonal arc
        d = pts[bad, :2] - [0.0, YC]
        q = [0.0, YC] + d * ((R - fem["hm"] ** 2 / (2 * R)) / np.linalg.norm(d, axis=1))[:, None]
        v[bad] = it(q[:, 0], q[:, 1])
    return np.asarray(v)


@register("case", "S4", doc="2D melt disc solidifying on a cold block: solid fraction and axis front vs a "
          "Richardson-extrapolated scikit-fem reference")
def case_s4(quick=False):
    steel, iron = seed_material()
    ref = s4_reference(steel, iron)
    fin_fem = ref["finest"]
    solid_err_est = float(np.max(ref["solid_err"]))
    front_err_est = float(np.max(ref["front_err"]))
    Ns = (10, 20, 40)        # W/2 = 6 um holds a whole number of these spacings
    out = []
    for label, scheme, sopts, phase, popts in stefan_variants(True, study=True):
        if phase != "enthalpy":         # the apparent model's mushy range is shown against analytic fronts (S1, S2)
            continue
        num = numerics(label)
        hs = ", ".join(f"{f['hm'] * 1e6:g}" for f in ref["fem"])
        r = Result("S4", label, "2D 36NHTU melt disc (1380 K) solidifying on iron (300 K), half domain, t = 0.4 us",
                   f"scikit-fem P1 enthalpy-Kirchhoff FEM, latent heat integrated over each element, BDF2, on "
                   f"{len(S4_LEVELS)} nested meshes (h = {hs} um, up to {fin_fem['nodes']} nodes and "
                   f"{fin_fem['steps']} steps), Richardson-extrapolated in h")
        for N in Ns:
            dx = R / N
            x, mat = _half_positions(dx)
            walls = [w for w in box_walls(2, [0.0, -H], [W / 2, 0.0], ["insulated", "insulated"], [(0, 0), (0, 0)])
                     if not (w.axis == 1 and w.side == "hi")]
            p = make_particles(x, dx * dx, [iron, steel], mat, np.where(mat == 1, 1380.0, 300.0), 2)
            s, solid, front, wall = disc_level(p, x, dx, num, scheme, sopts, phase, popts, walls=walls)
            errs = norms(s.p.real("T"), _fem_T_at(fin_fem, x), 1.0, 1080.0)
            errs["solid_err"] = float(np.max(np.abs(np.subtract(solid, ref["solid"]))))
            errs["front_err_dx"] = float(np.max(np.abs(np.subtract(front, ref["front"]))) / dx)
            r.levels.append(level(N, dx, errs, s, wall))
        fem_T_est, fem_T_extrap_est = _fem_T_estimate(ref, x)
        r.metrics.update({
            "t": list(SAMPLE_T), "solid_fraction_sph": solid, "solid_fraction_fem": list(ref["solid"]),
            "front_sph": front, "front_fem": list(ref["front"]),
            "fem": [{k: v for k, v in f.items() if k not in ("T", "mesh")} for f in ref["fem"]],
            "fem_time_levels": [{k: v for k, v in f.items() if k not in ("T", "mesh")} for f in ref["time_levels"]],
            "fem_solid_order_space": ref["solid_order"], "fem_solid_order_space_coarse_levels":
                ref["solid_order_coarse_levels"], "fem_solid_orders_per_sample": list(ref["solid_orders_per_sample"]),
            "fem_front_order_space": ref["front_order"], "fem_solid_order_time": ref["solid_time_order"],
            "fem_front_order_time": ref["front_time_order"],
            "fem_solid_err_space": list(ref["solid_space_err"]), "fem_solid_err_time": list(ref["solid_time_err"]),
            "fem_solid_err_estimate": solid_err_est, "fem_front_err_estimate": front_err_est,
            "fem_T_L2_estimate": fem_T_est, "fem_T_extrapolated_L2_estimate": fem_T_extrap_est,
            "fem_wall_s": float(sum(f["wall_s"] for f in ref["fem"]) + sum(f["wall_s"] for f in ref["time_levels"][1:])),
        })
        axis = np.abs(x[:, 0] - dx / 2) < 1e-3 * dx
        r.profile = {"x": x[axis, 1], "sph": s.p.real("T")[axis], "ref": _fem_T_at(fin_fem, x[axis]),
                     "xlabel": "y near the axis (m)"}
        fin = r.levels[-1].errors
        rich = ("Richardson over the nested levels h_k = 0.4 um / 2^k (50 * 2^k steps) with one order p for all "
                "sample times, p = log2(sum_t |q_1 - q_2| / sum_t |q_2 - q_3|), q* = q_3 + (q_3 - q_2)/(2^p - 1); "
                "estimate = |q*(h_1..h_3) - q*(h_0..h_2)| (how far q* moves when the finest level is added) + the "
                "time error |q_n - q_2n| 2^p_t/(2^p_t - 1) of the levels' step, measured on the 0.2 um mesh "
                "(n = 100; p_t from 100/200/400 steps, at most 2); the largest over the sample times")
        r.checks = [
            Check("max |solid fraction - FEM| over time (finest)", fin["solid_err"], "<=", 0.02,
                  "the drop's lattice surface and the front staircase are first-order errors: ~dx/R = 5 % at "
                  "N = 20 on the surface layer, of which the solid fraction sees part; 2 % of the drop mass"),
            Check("front on the axis vs FEM (every level, in dx)", max(lv.errors["front_err_dx"] for lv in r.levels),
                  "<=", 1.0, "the enthalpy front moves one particle at a time: within one spacing"),
            Check("FEM solid-fraction error estimate / SPH error", solid_err_est / max(fin["solid_err"], 1e-300),
                  "<=", 0.1, "the reference must be 10x more accurate than the SPH it judges; " + rich),
            Check("FEM axis-front error estimate (finest dx)", front_err_est / dx, "<=", 0.1,
                  "the reference's front must be 10x inside the one-spacing tolerance; same estimate as the solid "
                  "fraction's"),
            Check("L2(T) vs FEM (finest)", fin["L2"], "<=", 2e-2,
                  "discontinuous start, staircase surface and a moving front: 2 % of the 1080 K jump"),
            Check("FEM L2(T) error estimate / SPH L2(T)", fem_T_est / max(fin["L2"], 1e-300), "<=", 0.1,
                  "the reference temperature must be 10x more accurate than the SPH's; estimate: the L2 difference "
                  "of the two finest FEM levels at the particles over (2^p - 1), p the solid fraction's order"),
            Check("order L2(T)", r.order(), ">=", 0.8, "first order expected; 0.8 for the pre-asymptotic range"),
        ]
        r.expect_fail("FEM L2(T) error estimate / SPH L2(T)",
                      "the reference's temperature field is not yet 10x sharper than the SPH at 40 particles per "
                      "radius: it converges at about first order, and half of its estimate sits at the drop's "
                      "curved surface and a quarter in the 0.3 um wedge of the contact line, where P1 on the "
                      "nested meshes resolves the corner singularity slowly; a fifth level (h = 25 nm, about an "
                      "hour here) would be needed. The solid fraction and the front, which S4 judges, have "
                      "estimates within 0.1 of the SPH error")
        out.append(r)
    return out


def _fem_T_estimate(ref, x):
    """L2 (relative to 1080 K) of the difference of the two finest FEM temperatures at the particles,
    over 2^p - 1: the finest level's error if it converges at the solid fraction's order p.  Also, for
    the record, the same for the pointwise Richardson-extrapolated field: L2(T*(h_1..h_3) - T*(h_0..h_2))."""
    Ts = [_fem_T_at(f, x) for f in ref["fem"]]
    p = ref["solid_order"]
    if not p > 0:
        return float("nan"), float("nan")
    c = 1.0 / (2.0 ** p - 1.0)
    fine = Ts[3] + (Ts[3] - Ts[2]) * c
    coarse = Ts[2] + (Ts[2] - Ts[1]) * c
    return float(norms(Ts[2], Ts[3], 1.0, 1080.0)["L2"] * c), float(norms(fine, coarse, 1.0, 1080.0)["L2"])
