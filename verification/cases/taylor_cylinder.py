"""A5: the Taylor cylinder in (r, z) against the same cylinder in full 3D (issue 12).

Two identical 36NHTU cylinders (the seed's perfectly plastic J2 solid, Y0 = 1.2 GPa, Mie-Gruneisen;
D0 = 7.6 mm, L0 = 25.4 mm: PySPH's Taylor-bar dimensions, docs/references.md §5c) meet head-on at +-V along
their axis: the plane of contact is a rigid frictionless wall for each (a Taylor impact), as in M7.
The same particle spacing dx = L0 / N in both geometries: (r, z) rings at r = dx/2, 3 dx/2, ... < R0
(sphv.geometry.Axisymmetric, the axis a mirror), and in 3D the lattice points of the box with
x^2 + y^2 < R0^2.  Quintic h = dx, Heun, Monaghan alpha = 1, beta = 2, t = 80 us (the bar at rest).

Reference: the 3D run.  The (r, z) form must give the same final length L_f / L0 and mushroom (foot)
diameter within 2 % at equal resolution (the issue's bound; the two discretisations differ in how
the lattice fills the disc and in the axis's ring weights, not in the physics; the foot is measured
against each lattice's own initial diameter, outermost particle + dx/2, since a 3D lattice fills the
disc in steps).  Also reported:
Taylor's (1948) 1D estimate Y = rho V^2 (L0 - X) / (2 (L0 - L_f) ln(L0 / X)) against Y0 (in a
cylinder the stress state near the foot is closer to uniaxial than M7's plane strain).
"""
from __future__ import annotations

import numpy as np

from sphv.geometry import Axisymmetric
from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY, register
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer
from .common import seed_material
from .mechanics import taylor_yield, undeformed_length

D0, L0 = 7.6e-3, 25.4e-3
V = 200.0
T_END = 80e-6
#: resolutions, particles along L0 (3D: 40 -> 9 000 particles, 60 -> 30 000: the case takes 12 minutes on 2 cores)
SIZES = (20, 30, 40, 60)
QUICK_SIZES = (20, 30)


def _bars(geometry, N):
    """(positions of bar A (z > 0) then its mirror image B, the number of bar A's particles, dx)."""
    dx = L0 / N
    R0 = D0 / 2
    if geometry == "axisymmetric":
        xa = lattice([0.0, 0.0], [R0, L0], dx)
    else:
        xa = lattice([-R0, -R0, 0.0], [R0, R0, L0], dx)
        xa = xa[xa[:, 0] ** 2 + xa[:, 1] ** 2 < R0 ** 2]
    xb = xa.copy()
    xb[:, -1] *= -1.0
    return np.concatenate([xa, xb]), len(xa), dx


def _moment_diameter(r, z, w, dx):
    """The foot's diameter from the second radial moment of the layer one spacing thick at the wall
    (z within dx of the lowest particle), weighted by mass (ring masses in (r, z), so both geometries
    weigh the same 3D body): 2 sqrt(2 <r^2>), the diameter of the uniform disc with that moment.  It
    is a sum over the layer, so it does not move in the outermost particle's steps of dx / 2; it is
    reported beside the outermost-particle foot (which the check reads, as M7 does)."""
    layer = z < z.min() + dx
    return 2.0 * float(np.sqrt(2.0 * np.sum(w[layer] * r[layer] ** 2) / np.sum(w[layer])))


def taylor_cylinder(geometry, N):
    """(measures, solver, wall s) of one run: ``geometry`` "axisymmetric" or "3d"."""
    mat, _ = seed_material()
    x, na, dx = _bars(geometry, N)
    dim = x.shape[1]
    axi = geometry == "axisymmetric"
    geom = Axisymmetric() if axi else None
    vol = geom.ring_volume(x, dx * dx) if axi else dx ** 3
    p = make_particles(x, vol, [mat], 0, 300.0, dim)
    p["v"] = np.zeros((p.n, 3))
    bar_a = np.arange(p.n) < na
    p["v"][:, dim - 1] = np.where(bar_a, -V, V)
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    mech = REGISTRY.get("mechanics", "seed")(kern, h, dim, Domain.open(), [mat], eos="mie-gruneisen",
                                              alpha=1.0, beta=2.0)
    kw = {"geometry": geom} if axi else {}
    ra = np.abs(x[:na, 0]) if axi else np.hypot(x[:na, 0], x[:na, 1])
    foot0 = 2.0 * (float(ra.max()) + dx / 2)         # the initial diameter as each lattice fills the disc
    w0 = vol[:na] if axi else np.ones(na)
    foot0_m = _moment_diameter(ra, x[:na, -1], w0, dx)
    with Timer() as tm:
        s = Solver(p, [mech], kernel=kern, h=h, integrator="heun", **kw)
        s.run(T_END)
    A = s.p.real("x")[bar_a]
    z = A[:, dim - 1]
    r = np.abs(A[:, 0]) if axi else np.hypot(A[:, 0], A[:, 1])
    Lf = float(z.max() - z.min()) + dx                  # particle extent: centres +- dx/2
    r0 = float(r[z > z.max() - dx / 2].max()) + dx / 2   # the undeformed radius as the lattice fills it
    X = undeformed_length(z, lambda sl: r[sl].max() + dx / 2, r0, dx)      # Taylor's, as M7 reads it
    foot = 2.0 * (float(r.max()) + dx / 2)
    foot_m = _moment_diameter(r, z, s.p.real("m")[bar_a], dx)
    Y = taylor_yield(mat.density, V, L0, Lf, X)
    return {"Lf_over_L0": Lf / L0, "foot_over_D0": foot / foot0, "foot_moment_over_D0": foot_m / foot0_m,
            "X_over_L0": X / L0,
            "Y_rel": Y / mat.yield_stress, "energy_err": float(s.energy_error()),
            "ke_left": mech.kinetic_energy(s.p) / s.KE0}, s, tm.s


@register("case", "A5", doc="Taylor cylinder (36NHTU, 200 m/s): (r, z) against full 3D at equal resolution "
          "(final length, foot diameter), Taylor's yield estimate")
def case_a5(quick=False):
    sizes = QUICK_SIZES if quick else SIZES
    runs = {g: [taylor_cylinder(g, N) for N in sizes] for g in ("axisymmetric", "3d")}
    out = []
    for g in ("axisymmetric", "3d"):
        r = Result("A5", g, "Taylor cylinder, 36NHTU (Y0 = 1.2 GPa), D0 = 7.6 mm, L0 = 25.4 mm, +-200 m/s, "
                   "t = 80 us", "the same cylinder in full 3D at equal dx; Taylor (1948)")
        for N, (m, s, w) in zip(sizes, runs[g]):
            errors = dict(m)
            if g == "axisymmetric":
                ref = runs["3d"][sizes.index(N)][0]
                errors["Lf_vs_3d"] = m["Lf_over_L0"] / ref["Lf_over_L0"] - 1.0
                errors["foot_vs_3d"] = m["foot_over_D0"] / ref["foot_over_D0"] - 1.0
                errors["foot_moment_vs_3d"] = m["foot_moment_over_D0"] / ref["foot_moment_over_D0"] - 1.0
            r.levels.append(Level(N, L0 / N, errors, w, s.p.n_real, s.stats.steps))
        fin = r.levels[-1].errors
        r.metrics.update({"Lf_over_L0": fin["Lf_over_L0"], "foot_over_D0": fin["foot_over_D0"],
                          "foot_moment_over_D0": fin["foot_moment_over_D0"],
                          "Y_Taylor_over_Y0": fin["Y_rel"]})
        r.checks = [Check("|energy error| / KE0 (every level)", max(abs(lv.errors["energy_err"]) for lv in r.levels),
                          "<=", 1e-2, "Heun at CFL 0.3 with artificial viscosity, as M7: well under 1 % of the "
                          "impact energy")]
        if g == "axisymmetric":
            r.checks += [
                Check("|L_f (r, z) / L_f (3D) - 1| (finest)", abs(fin["Lf_vs_3d"]), "<=", 0.02,
                      "the issue's bound: the same bar at the same dx; the geometries differ in how the lattice "
                      "fills the disc, not in the physics"),
                Check("|foot diameter (r, z) / (3D) - 1| (finest)", abs(fin["foot_vs_3d"]), "<=", 0.02,
                      "the issue's bound, as for L_f; the foot read as M7 reads the mushroom, off the outermost "
                      "particle + dx/2, against each lattice's own initial diameter (foot_moment_vs_3d: the wall "
                      "layer's second-moment diameter, reported beside it)"),
                Check("|Y_Taylor / Y0 - 1| (finest)", abs(fin["Y_rel"] - 1.0), "<=", 0.15,
                      "M7's tolerance for Taylor's 1D estimate (it neglects the radial inertia and the elastic "
                      "precursor; 10-15 % off Y in the literature)"),
            ]
        out.append(r)
    return out
