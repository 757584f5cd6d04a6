"""Shared pieces of the conduction and Stefan cases: variants, geometry builders, error norms."""
from __future__ import annotations

import numpy as np

from sphv.boundaries import Wall
from sphv.kernels import KERNELS
from sphv.materials import load_material
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.solver import thermal_solver

from ..harness import Level, Timer

#: Scheme variants the harness compares: label -> (registered scheme, options).
VARIANTS = {
    "pairwise": ("pairwise", {"renormalize": True}),
    "pairwise-plain": ("pairwise", {"renormalize": False}),
    "seed": ("seed", {"gradient": "plain"}),
    "seed-diff": ("seed", {"gradient": "differenced"}),
}
QUICK_VARIANTS = ("pairwise", "seed")
#: the drop study's numerics (sphv run's default scene): the default scheme, quintic spline at h = dx, Heun
STUDY_VARIANT = ("pairwise/quintic/heun", *VARIANTS["pairwise"], "quintic", "heun")


def variants(quick: bool):
    """(label, scheme, options, kernel, integrator) for every variant the run covers: forward Euler
    (the conduction schemes' own setting) for each scheme and kernel, plus the drop study's numerics."""
    if quick:
        return [(f"{v}/cubic", *VARIANTS[v], "cubic", "euler") for v in QUICK_VARIANTS] + [STUDY_VARIANT]
    return [(f"{v}/{k}", *VARIANTS[v], k, "euler") for v in VARIANTS for k in KERNELS] + [STUDY_VARIANT]


def seed_material():
    """The shipped 36NHTU drop and iron substrate materials (materials/ of the checkout); a missing or
    broken file is an InputError, never silently replaced."""
    from pathlib import Path
    here = Path(__file__).resolve().parents[2] / "materials"
    return load_material(here / "36NHTU.yaml"), load_material(here / "iron.yaml")


def norms(T, Tref, vol, scale) -> dict:
    e = (np.asarray(T) - np.asarray(Tref)) / scale
    vol = np.broadcast_to(vol, e.shape)
    return {"L2": float(np.sqrt(np.sum(vol * e * e) / np.sum(vol))), "Linf": float(np.max(np.abs(e)))}


def box_walls(dim, lo, hi, kinds, values):
    """Walls on both faces of each axis: kinds[a] in {'dirichlet','insulated', None}."""
    walls = []
    for a in range(dim):
        if kinds[a] is None:
            continue
        walls.append(Wall(a, lo[a], "lo", kinds[a], values[a][0]))
        walls.append(Wall(a, hi[a], "hi", kinds[a], values[a][1]))
    return walls


def run_level(x, dx, mats, mat, T0, dim, scheme, options, kernel, t_end, *, walls=(), domain=None,
              integrator="euler", hfac=None):
    """Build particles on ``x`` (volume dx^dim each), run conduction to t_end; (solver, wall_s)."""
    kern = KERNELS[kernel]
    h = (hfac or kern.h_factor) * dx
    p = make_particles(x, dx ** dim, mats, mat, T0, dim)
    with Timer() as tm:
        s = thermal_solver(p, scheme=scheme, options=options, kernel=kern, h=h, domain=domain or Domain.open(),
                           walls=walls, integrator=integrator)
        s.run(t_end)
    return s, tm.s


def level(n, dx, errors, solver, wall_s):
    return Level(n=n, dx=dx, errors=errors, wall_s=wall_s, particles=solver.p.n_real, steps=solver.stats.steps)


__all__ = ["VARIANTS", "variants", "seed_material", "norms", "box_walls", "run_level", "level", "lattice",
           "Domain"]


_WARM = False


def warm_up():
    """Compile every jitted loop once (tiny problems), so level wall times exclude compilation."""
    global _WARM
    if _WARM:
        return
    mat, _ = seed_material()
    x = lattice([0.0, 0.0], [1e-5, 1e-5], 1e-6)
    walls = box_walls(2, [0, 0], [1e-5, 1e-5], ["dirichlet", "insulated"], [(1000, 1000), (0, 0)])
    dom = Domain.box([0, 0], [1e-5, 1e-5], [True, True])
    for scheme, opts in VARIANTS.values():
        run_level(x, 1e-6, [mat], 0, 1000.0, 2, scheme, opts, "cubic", 1e-9, walls=walls)
        run_level(x, 1e-6, [mat], 0, 1000.0, 2, scheme, opts, "cubic", 1e-9, domain=dom)
    _WARM = True


def lattice_moments(kernel, dim, hfac=None, eta=0.1):
    """The first and second moments of the SPH operators on a full unit lattice at h = hfac dx:

        m1 = sum_j V_j x_j dW/dx                 (the gradient's; 1 in the continuum)
        m2 = -(1/d) sum_j V_j r_j^2 F_j,  F = x . grad W / (r^2 + eta^2 h^2)   (the plain Brookshaw
                                                  Laplacian's; 1 in the continuum without eta)

    A smooth, long mode then sees the gradient scaled by m1 (a two-pass Laplacian by m1^2) and the
    plain pairwise Laplacian by m2: the predicted bias of the expected failures that are a floor."""
    h = hfac or kernel.h_factor
    n = int(np.ceil(kernel.support * h)) + 1
    ax = np.arange(-n, n + 1, dtype=float)
    grid = np.stack(np.meshgrid(*([ax] * dim), indexing="ij"), -1).reshape(-1, dim)
    grid = grid[np.any(grid != 0, axis=1)]
    g = kernel.grad(-grid, h, dim)                       # grad_0 W_0j, x_0j = -x_j
    m1 = float(np.sum(grid[:, 0] * g[:, 0]))
    r2 = np.sum(grid ** 2, axis=1)
    F = np.sum(-grid * g, axis=1) / (r2 + (eta * h) ** 2)
    m2 = float(-np.sum(r2 * F) / dim)
    return m1, m2


def operator_factor(label, kern, dim):
    """The factor by which a variant's operator scales a smooth mode's decay rate on a lattice: m1^2 for
    the seed's two gradient passes, m2 for the plain Brookshaw operator (lattice_moments), exactly 1 for
    the renormalised pairwise operator.  The reference with alpha scaled by it is the operator's limit."""
    if not (label.startswith("seed") or label.startswith("pairwise-plain")):
        return 1.0
    m1, m2 = lattice_moments(KERNELS[kern], dim)
    return m1 * m1 if label.startswith("seed") else m2
