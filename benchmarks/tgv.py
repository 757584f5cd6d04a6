"""The 2D Taylor-Green vortex, Re = 100 (``sphv bench tgv``): the weakly compressible benchmark of
the melt's flow (REFERENCES.md 10f), accuracy against cost for each pair-dissipation kind.

Periodic unit square, U = 1, rho0 = 1, mu = 0.01 (Re = 100), linear EOS with K = 100 (c0 = 10 U),
no strength (a fluid), quintic kernel at h = dx, Heun at the acoustic step.  Initial state: the
exact velocity u = -U cos 2 pi x sin 2 pi y, v = U sin 2 pi x cos 2 pi y and the exact pressure
p = -rho U^2 (cos 4 pi x + cos 4 pi y) / 4 (as the density rho0 (1 + p / K)).  Reported at t_end:
L1 = mean | |u| - |u_exact| | / mean |u_exact| with u_exact = u(0) exp(-8 pi^2 t / Re), the
kinetic-energy ratio to the exact one, steps and wall time per step.  Issue 11's goal (L1 <= 2 %
at 50 x 50, <= 1 % at 100 x 100, kinetic energy within 2 % at t = 2) needs a particle
regularisation that sphv does not have yet; this benchmark is its baseline.
Results: ``OUT/tgv.json``.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from .common import echo, save

FLUID = {"name": "Taylor-Green fluid (Re = 100)", "density": "1 kg/m^3", "heat_capacity": "1000 J/(kg*K)",
         "conductivity": "1 W/(m*K)", "viscosity": "0.01 Pa*s", "bulk_modulus": "100 Pa"}
KINDS = {"monaghan": {"model": "monaghan"}, "riemann": {"model": "riemann"},
         "riemann-acoustic": {"model": "riemann", "limiter": False}, "none": {"model": "none"}}
RE = 100.0


def exact(x, t):
    f = np.exp(-8.0 * np.pi ** 2 * t / RE)
    X, Y = 2.0 * np.pi * x[:, 0], 2.0 * np.pi * x[:, 1]
    return f * np.c_[-np.cos(X) * np.sin(Y), np.sin(X) * np.cos(Y)]


def run(n, diss, t_end=2.0, kernel="quintic"):
    from sphv.kernels import KERNELS
    from sphv.materials import material_from_dict
    from sphv.neighbours import Domain
    from sphv.particles import lattice, make_particles
    from sphv.registry import REGISTRY
    from sphv.solver import Solver
    mat = material_from_dict(FLUID, "<benchmarks/tgv.py>")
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
                                              dissipation=REGISTRY.from_spec("dissipation", diss))
    s = Solver(p, [mech], kernel=k, h=h, domain=dom, integrator="heun")
    t0 = time.perf_counter()
    s.run(t_end)
    wall = time.perf_counter() - t0
    xs, v = s.p.real("x"), s.p.real("v")[:, :2]
    ue = exact(xs, t_end)
    sp, spe = np.linalg.norm(v, axis=1), np.linalg.norm(ue, axis=1)
    m = s.p.real("m")
    return {"n": n, "t": t_end, "L1": float(np.mean(np.abs(sp - spe)) / np.mean(spe)),
            "kinetic_energy_ratio": float(np.sum(m * sp ** 2) / np.sum(m * spe ** 2)), "steps": s.stats.steps,
            "wall_s": wall, "step_s": wall / max(s.stats.steps, 1), "energy_error": s.energy_error()}


def main(quick=False, out=Path("reports/bench")):
    sizes, t_end = ((25,), 0.5) if quick else ((25, 50), 2.0)
    run(8, KINDS["none"], t_end=0.01)                  # compile once, outside the timings
    rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%S"), "runs": []}
    for name, diss in KINDS.items():
        for n in sizes:
            row = {"dissipation": name, **run(n, diss, t_end)}
            rec["runs"].append(row)
            echo(row)
    save(out, "tgv", rec)
    return rec


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
