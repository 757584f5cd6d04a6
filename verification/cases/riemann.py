"""R1: the 1D impact of two melt columns at +-V, for each pair-dissipation kind (sphv.dissipation).

Two columns of the seed's 36NHTU melt (linear EOS, K from E and G; inviscid, no strength: the
acoustic problem alone), each 20 um long, meet at x = 0 with velocities +V and -V.  The exact
solution (Rankine-Hugoniot with P = K (rho/rho0 - 1)): two shocks leave the contact at speed
D = (-V + sqrt(V^2 + 4 c^2)) / 2 (c^2 = K / rho0) into material at rest behind them, at pressure
P1 = rho0 (V + D) V (= rho0 c V to O(V/c)).  Stopped at t = 0.4 L / c, before the free ends'
rarefactions return.  Measured at 100, 200, 400 particles a column: the plateau pressure (behind
both shocks, 4 h clear of them), the overshoot max P / P1 - 1, the L1 error of P against the exact
profile and its order, the energy error and the dissipated share of the impact energy.
"""
from __future__ import annotations

import numpy as np

from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY, register
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer
from .common import seed_material

COLUMN = 20e-6            # m, each column
VARIANTS = {              # name: the dissipation spec a scene would give
    "monaghan": {"model": "monaghan"},
    "riemann": {"model": "riemann"},
    "riemann-acoustic": {"model": "riemann", "limiter": False},
}


def collision(n, V, diss, kernel="quintic"):
    """(errors, solver, wall s, P1) of one run with ``n`` particles a column."""
    steel, _ = seed_material()
    dx = COLUMN / n
    x = lattice([-COLUMN], [COLUMN], dx)
    p = make_particles(x, dx, [steel], 0, 1380.0, 1)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 0] = np.where(x[:, 0] < 0, V, -V)
    k = KERNELS[kernel]
    h = k.h_factor * dx
    dom = Domain.open()
    mech = REGISTRY.get("mechanics", "seed")(k, h, 1, dom, [steel], eos="linear", strength=False,
                                              dissipation=REGISTRY.from_spec("dissipation", diss),
                                              viscosity=REGISTRY.get("viscosity", "none")())
    s = Solver(p, [mech], kernel=k, h=h, domain=dom, integrator="heun")
    K, rho0 = mech.eosc[0][2], steel.density
    c = np.sqrt(K / rho0)
    t = 0.4 * COLUMN / c
    with Timer() as tm:
        s.run(t)
    D = 0.5 * (-V + np.sqrt(V * V + 4.0 * c * c))
    P1 = rho0 * (V + D) * V
    xs, P = s.p.real("x")[:, 0], s.p.real("P")
    front = D * t
    exact = np.where(np.abs(xs) < front, P1, 0.0)
    plateau = np.abs(xs) < front - 4.0 * h
    diss_J = sum(v for k_, v in mech.budget.items() if k_ not in ("plastic_J", "viscous_J"))
    err = {"L1": float(np.mean(np.abs(P - exact)) / np.mean(np.abs(exact))),
           "plateau": float(P[plateau].mean() / P1 - 1.0), "overshoot": float(P.max() / P1 - 1.0),
           "energy": abs(s.energy_error()), "dissipated": float(diss_J / s.KE0)}
    return err, s, tm.s, P1, exact


@register("case", "R1", doc="1D impact of two melt columns at +-V: shock plateau, overshoot, L1 order, per dissipation kind")
def case_r1(quick=False):
    out = []
    speeds = (150.0,) if quick else (100.0, 150.0, 200.0)
    for V in speeds:
        for name, diss in VARIANTS.items():
            r = Result("R1", f"{name}/{V:g}m/s", f"two 36NHTU melt columns at +-{V:g} m/s (linear EOS, inviscid)",
                       "Rankine-Hugoniot: shocks at D = (-V + sqrt(V^2 + 4c^2))/2, P1 = rho0 (V + D) V")
            for n in (100, 200, 400):
                err, s, wall, P1, exact = collision(n, V, diss)
                r.levels.append(Level(n, COLUMN / n, err, wall, s.p.n_real, s.stats.steps))
            fin = r.levels[-1].errors
            r.metrics.update({"P1_Pa": P1, "dissipated_share_finest": fin["dissipated"]})
            r.profile = {"x": s.p.real("x")[:, 0], "sph": s.p.real("P"), "ref": exact, "xlabel": "x (m)",
                         "ylabel": "P (Pa)"}
            r.checks = [
                Check("|plateau P / P1 - 1| (finest)", abs(fin["plateau"]), "<=", 0.02,
                      "behind the shock the state is uniform and the quintic's lattice first moment at h = dx is 1, "
                      "so what is left is the ringing and the smeared front's tail: 2 %"),
                Check("overshoot max P / P1 - 1 (finest)", fin["overshoot"], "<=", 0.05,
                      "the issue's goal for the seed's 100-200 m/s: a shock captured without ringing above 5 %"),
                Check("order L1(P)", r.order("L1"), ">=", 0.3,
                      "a discontinuity converges in L1 at first order at best (smeared over O(h)); dispersive ringing "
                      "behind it lowers the rate: it must converge, at 0.3 or more"),
                Check("energy error |dE| / KE0 (finest)", fin["energy"], "<=", 1e-3,
                      "each pair term's work is booked as heat, so total energy drifts only by the Heun time error"),
            ]
            if diss.get("model") == "riemann" and diss.get("limiter", True):
                r.expect_fail("overshoot max P / P1 - 1 (finest)",
                              "Zhang et al.'s limiter beta = min(3 max(dU, 0), c) was designed for Mach ~0.1 weakly "
                              "compressible flow; at V / c ~ 0.02 it gives beta ~ 0.06 c, a few per cent of the "
                              "acoustic dissipation, and the shock rings (~30 %) as with no dissipation at all")
            out.append(r)
    return out
