"""R2: the 2D Taylor-Green vortex, Re = 100 (docs/references.md §10f), for combinations of the pair
dissipation (sphv.dissipation) and the particle regularisation (sphv.regularisation).

Periodic unit square, U = 1, rho0 = 1, mu = 0.01 (Re = 100), linear EOS with K = 100 (c0 = 10 U),
no strength (a fluid), quintic kernel at h = dx, Heun at the acoustic step.  Initial state: the
exact velocity u = -U cos 2 pi x sin 2 pi y, v = U sin 2 pi x cos 2 pi y and the exact pressure
p = -rho U^2 (cos 4 pi x + cos 4 pi y) / 4 (as the density rho0 (1 + p / K)).  Reference: the exact
decay u(t) = u(0) exp(-8 pi^2 t / Re) (of a Navier-Stokes solution; the weak compressibility at
Mach 0.1 adds O(Ma^2)).  Measured at t = 2: L1 = mean | |u| - |u_exact| | / mean |u_exact|, the
kinetic-energy ratio to the exact one, its order, the energy balance and the wall time per step.
This is the standard peer benchmark of weakly compressible SPH: it shows how much the pair
dissipation and the particle disorder damp a flow that should be nearly inviscid.
"""
from __future__ import annotations

import numpy as np

from sphv.kernels import KERNELS
from sphv.materials import material_from_dict
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY, register
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer

FLUID = {"name": "Taylor-Green fluid (Re = 100)", "density": "1 kg/m^3", "heat_capacity": "1000 J/(kg*K)",
         "conductivity": "1 W/(m*K)", "viscosity": "0.01 Pa*s", "bulk_modulus": "100 Pa"}
RE = 100.0
T_END = 2.0
#: the combination the goal is held to, and the ones beside it that show what each piece does:
#: name -> (dissipation spec, regularisation spec, resolutions, the mechanics' gradient, the viscosity)
SHIFTING = {"model": "shifting"}
#: the shift without its first-order velocity correction v += L dr: that correction adds the energy of
#: the Taylor series' positive 1/2 |L dr|^2 term without the curvature term that would offset it, which
#: at 50 x 50 is +1.09e-3 of KE0 over the run, 2.6 % of the final kinetic energy and the whole of the
#: corrected combination's +2.2 % surplus; the uncorrected shift keeps mass, momentum and energy exactly
SHIFTING_UNCORRECTED = {"model": "shifting", "correct": False}
RECONSTRUCTED = {"model": "riemann", "reconstruction": "linear"}
GOAL = "riemann (reconstructed) + shifting (uncorrected), corrected gradient, pairwise viscosity"
VARIANTS = {
    GOAL: (RECONSTRUCTED, SHIFTING_UNCORRECTED, (25, 50, 100, 200), "corrected", "pairwise"),
    "riemann (reconstructed) + shifting, corrected gradient, pairwise viscosity": (RECONSTRUCTED, SHIFTING, (25, 50),
                                                                                   "corrected", "pairwise"),
    "riemann + shifting, corrected gradient": ({"model": "riemann"}, SHIFTING, (25, 50, 100), "corrected",
                                               "newtonian"),
    "riemann + shifting, corrected gradient, pairwise viscosity": ({"model": "riemann"}, SHIFTING, (25, 50),
                                                                   "corrected", "pairwise"),
    "riemann (reconstructed) + shifting, corrected gradient": (RECONSTRUCTED, SHIFTING, (25, 50), "corrected",
                                                               "newtonian"),
    "riemann + shifting": ({"model": "riemann"}, SHIFTING, (25, 50, 100), "standard", "newtonian"),
    "riemann": ({"model": "riemann"}, "none", (25, 50), "standard", "newtonian"),
    "riemann(U*) + shifting": ({"model": "riemann", "continuity": True}, SHIFTING, (25, 50), "standard", "newtonian"),
    "none + shifting": ({"model": "none"}, SHIFTING, (25, 50), "standard", "newtonian"),
    "monaghan + shifting": ({"model": "monaghan"}, SHIFTING, (25, 50), "standard", "newtonian"),
}
#: the quick run: the goal's combination at three resolutions (about 10 minutes on 2 cores)
QUICK_SIZES = (25, 50, 100)


def exact(x, t):
    """The exact velocity (u, v) at positions x ((n, >=2)), time t."""
    f = np.exp(-8.0 * np.pi ** 2 * t / RE)
    X, Y = 2.0 * np.pi * x[:, 0], 2.0 * np.pi * x[:, 1]
    return f * np.c_[-np.cos(X) * np.sin(Y), np.sin(X) * np.cos(Y)]


def taylor_green(n, diss, reg="none", t_end=T_END, kernel="quintic", gradient="standard", viscosity="newtonian",
                 integrator="heun"):
    """(errors, solver, wall s) of one run on n x n particles: ``diss``, ``reg`` are plug-in specs as a
    scene gives them (a mapping with ``model``, or a bare name); ``gradient``: the mechanics' kernel
    gradient (standard, or corrected: exact for linear fields, so the velocity gradient that the
    shifting's correction and the melt's viscous stress use is too); ``viscosity``: newtonian (the
    seed's 2 mu dev D in the stress) or pairwise (its Laplacian as a pair term); ``integrator``: heun
    or rk3 (sphv.integrators)."""
    mat = material_from_dict(FLUID, "<verification/cases/taylor_green.py>")
    dx = 1.0 / n
    x = lattice([0.0, 0.0], [1.0, 1.0], dx)
    p = make_particles(x, dx * dx, [mat], 0, 300.0, 2)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, :2] = exact(x, 0.0)
    pres = -0.25 * (np.cos(4 * np.pi * x[:, 0]) + np.cos(4 * np.pi * x[:, 1]))
    p["rho"] = mat.density * (1.0 + pres / mat.bulk_modulus)
    k = KERNELS[kernel]
    h = k.h_factor * dx
    dom = Domain.box([0.0, 0.0], [1.0, 1.0], [True, True])
    mech = REGISTRY.get("mechanics", "seed")(k, h, 2, dom, [mat], eos="linear", strength=False,
                                              gradient=gradient, viscosity=REGISTRY.from_spec("viscosity", viscosity),
                                              dissipation=REGISTRY.from_spec("dissipation", diss),
                                              regularisation=REGISTRY.from_spec("regularisation", reg))
    s = Solver(p, [mech], kernel=k, h=h, domain=dom, integrator=integrator)
    with Timer() as tm:
        s.run(t_end)
    xs, v = s.p.real("x"), s.p.real("v")[:, :2]
    ue = exact(xs, t_end)
    sp, spe = np.linalg.norm(v, axis=1), np.linalg.norm(ue, axis=1)
    m = s.p.real("m")
    reg_J = mech.budget.get("regularisation_J", 0.0)
    err = {"L1": float(np.mean(np.abs(sp - spe)) / np.mean(spe)),
           "kinetic_energy_ratio": float(np.sum(m * sp ** 2) / np.sum(m * spe ** 2)),
           "KE_error": abs(float(np.sum(m * sp ** 2) / np.sum(m * spe ** 2)) - 1.0),
           "energy": float(s.energy_error()), "regularisation_energy": float(reg_J / s.KE0),
           "energy_unbooked": abs(float(s.energy_error() - reg_J / s.KE0)),
           "step_s": tm.s / max(s.stats.steps, 1)}
    return err, s, tm.s


@register("case", "R2", doc="2D Taylor-Green vortex, Re = 100: L1 velocity error and kinetic energy at t = 2, "
          "per dissipation and regularisation")
def case_r2(quick=False):
    out = []
    for name, (diss, reg, sizes, gradient, viscosity) in VARIANTS.items():
        if quick and name != GOAL:
            continue
        r = Result("R2", name, f"Taylor-Green vortex, Re = 100, c0 = 10 U, t = {T_END:g} (dissipation "
                   f"{diss}, regularisation {reg}, {gradient} gradient, {viscosity} viscosity)",
                   "exact decay u(t) = u(0) exp(-8 pi^2 t / Re)")
        for n in (QUICK_SIZES if quick else sizes):
            err, s, wall = taylor_green(n, diss, reg, gradient=gradient, viscosity=viscosity)
            r.levels.append(Level(n, 1.0 / n, err, wall, s.p.n_real, s.stats.steps))
        by = {lv.n: lv.errors for lv in r.levels}
        xs = s.p.real("x")
        r.profile = {"x": xs[:, 0], "sph": np.linalg.norm(s.p.real("v")[:, :2], axis=1),
                     "ref": np.linalg.norm(exact(xs, T_END), axis=1), "xlabel": "x", "ylabel": "|u| (m/s)"}
        r.metrics.update({f"L1_{n}": e["L1"] for n, e in by.items()})
        r.metrics.update({f"kinetic_energy_ratio_{n}": e["kinetic_energy_ratio"] for n, e in by.items()})
        r.metrics.update({f"step_s_{n}": e["step_s"] for n, e in by.items()})
        r.checks = [
            Check("energy balance |dE - regularisation| / KE0 (finest)", r.levels[-1].errors["energy_unbooked"],
                  "<=", 2e-3, "viscous and pair-dissipation work is booked as heat and the shifting's correction "
                  "in its own budget, so what is left is the Heun time error (~1e-3 of KE0 at Courant 0.3 over "
                  "~3500 steps)"),
        ]
        if name == GOAL:      # the goal is held to this combination; the others are reported beside it
            r.checks += [
                Check("L1 at 50 x 50", by[50]["L1"], "<=", 0.02,
                      "the issue's goal: plain weakly compressible SPH at 50 x 50 is at 0.6 (the arrangement degrades)"),
                Check("kinetic energy |KE / KE_exact - 1| at 50 x 50", by[50]["KE_error"], "<=", 0.02,
                      "the issue's goal: the pair dissipation must not damp the nearly inviscid flow"),
            ]
            if 100 in by:
                r.checks += [
                    Check("L1 at 100 x 100", by[100]["L1"], "<=", 0.01, "the issue's goal at 100 x 100"),
                    Check("kinetic energy |KE / KE_exact - 1| at 100 x 100", by[100]["KE_error"], "<=", 0.02,
                          "the issue's goal at 100 x 100"),
                ]
            if len(r.levels) >= 3:
                r.checks.append(Check("order L1", r.order("L1"), ">=", 0.5,
                                      "a smooth flow whose error is the arrangement's: it must converge, at 0.5 "
                                      "or more"))
        out.append(r)
    return out
