"""Particle shifting (sphv.regularisation.shifting): the energy its correction adds is what it books
(to round-off, hypothesis on random disordered blocks); without the correction it keeps momentum
and energy exactly; a free surface is neither pushed out nor pulled in; it orders a disordered
arrangement; and it leaves solids and clamped particles alone."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.kernels import KERNELS
from sphv.materials import material_from_dict
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY
from sphv.solver import Solver

FLUID = {"name": "test fluid", "density": "1000 kg/m^3", "heat_capacity": "1000 J/(kg*K)",
         "conductivity": "1 W/(m*K)", "viscosity": "0.001 Pa*s", "bulk_modulus": "1e5 Pa"}


def _block(seed=0, n=12, dim=2, jitter=0.1, periodic=False, correct=True, speed=1.0, rho_noise=0.01):
    """A fluid block of n^dim particles (spacing 1/n) jittered by ``jitter`` dx, random velocities of
    scale ``speed``, temperatures varying linearly; the solver with shifting, evaluated once."""
    rng = np.random.default_rng(seed)
    mat = material_from_dict(FLUID, "<test>")
    dx = 1.0 / n
    x = lattice([0.0] * dim, [1.0] * dim, dx)
    x[:, :dim] += rng.uniform(-jitter, jitter, (len(x), dim)) * dx
    p = make_particles(x, dx ** dim, [mat], 0, 300.0 + 50.0 * x[:, 0], dim)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, :dim] = speed * rng.normal(size=(p.n, dim))
    p["rho"] = mat.density * (1.0 + rho_noise * rng.uniform(-1, 1, p.n))
    k = KERNELS["quintic"]
    h = k.h_factor * dx
    dom = Domain.box([0.0] * dim, [1.0] * dim, [True] * dim) if periodic else Domain.open()
    reg = REGISTRY.from_spec("regularisation", {"model": "shifting", "correct": correct})
    mech = REGISTRY.get("mechanics", "seed")(k, h, dim, dom, [mat], eos="linear", strength=False,
                                              regularisation=reg)
    s = Solver(p, [mech], kernel=k, h=h, domain=dom, integrator="heun")
    return s, mech, reg, dx


def _energy(s):
    p = s.p
    nr = p.n_real
    return 0.5 * np.sum(p.m[:nr] * np.sum(p["v"][:nr] ** 2, axis=1)) + np.sum(p.m[:nr] * p.e[:nr])


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(8, 14), dim=st.sampled_from([1, 2, 3]),
       periodic=st.booleans(), jitter=st.floats(0.0, 0.3))
def test_correction_energy_is_booked(seed, n, dim, periodic, jitter):
    if dim == 3:
        n = min(n, 8)
    s, mech, reg, dx = _block(seed, n, dim, jitter, periodic)
    E0, e0 = _energy(s), s.p.real("e").copy()
    ke0 = 0.5 * np.sum(s.p.real("m") * np.sum(s.p.real("v") ** 2, axis=1))
    booked = reg.apply(s.p, s.nl, mech, 1e-3)
    assert np.array_equal(s.p.real("e"), e0)              # e is carried, not corrected
    ke1 = 0.5 * np.sum(s.p.real("m") * np.sum(s.p.real("v") ** 2, axis=1))
    assert abs((ke1 - ke0) - booked) <= 1e-12 * ke0          # the booked energy is the kinetic energy's change
    assert abs((_energy(s) - E0) - booked) <= 1e-12 * abs(E0)  # and the only change of the total


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2 ** 31), dim=st.sampled_from([1, 2, 3]), jitter=st.floats(0.01, 0.3))
def test_uncorrected_shift_keeps_momentum_and_energy(seed, dim, jitter):
    s, mech, reg, dx = _block(seed, 8 if dim == 3 else 12, dim, jitter, correct=False)
    nr = s.p.n_real
    v0, e0, rho0, x0 = (s.p.real(f).copy() for f in ("v", "e", "rho", "x"))
    booked = reg.apply(s.p, s.nl, mech, 1e-3)
    assert booked == 0.0
    assert np.array_equal(s.p.real("v"), v0) and np.array_equal(s.p.real("e"), e0)
    assert np.array_equal(s.p.real("rho"), rho0)
    assert np.abs(s.p.real("x") - x0).max() > 0.0          # it did move them


@pytest.mark.parametrize("dim", [2, 3])
def test_free_surface_not_pushed_out(dim):
    """A perfect lattice block in uniform translation (time step at Courant 0.3): the interior's shift
    is zero by symmetry and a flat face's points outwards, which the tangential projection removes.
    So the faces away from edges and corners do not move normally, nor does the interior.  Next to a
    corner C falls off along the face too and the normal -grad C / |grad C| tilts, so a little of the
    outward shift survives the projection there: measured 1.4e-4 dx in this step (2D), held below
    1e-3 dx, the block's growth by its corners."""
    s, mech, reg, dx = _block(0, 20 if dim == 2 else 12, dim, jitter=0.0, rho_noise=0.0)
    s.p["v"][:] = 0.0
    s.p["v"][:, 0] = 1.0
    x0 = s.p.real("x").copy()
    dt = 0.3 * mech.h / (10.0 + 1.0)
    reg.apply(s.p, s.nl, mech, dt)
    x1 = s.p.real("x")
    assert np.all(x1.min(0)[:dim] >= x0.min(0)[:dim] - 1e-3 * dx)
    assert np.all(x1.max(0)[:dim] <= x0.max(0)[:dim] + 1e-3 * dx)
    lo, hi = x0[:, :dim].min(0), x0[:, :dim].max(0)
    reach = mech.kernel.support * mech.h
    for a in range(dim):
        others = [b for b in range(dim) if b != a]
        margin = (2.0 if dim == 2 else 1.0) * reach          # the 3D block is smaller (12 across)
        away = np.all((x0[:, others] > lo[others] + margin) & (x0[:, others] < hi[others] - margin), axis=1)
        for face in (lo[a], hi[a]):
            on = away & (np.abs(x0[:, a] - face) < 1e-9)
            assert on.any()
            assert np.abs(x1[on, a] - x0[on, a]).max() <= 1e-9 * dx
    assert s.p["surface"][:s.p.n_real].any()                      # the faces were found
    interior = np.all((x0[:, :dim] > lo + reach) & (x0[:, :dim] < hi - reach), axis=1)
    assert not s.p["surface"][:s.p.n_real][interior].any()        # and only the faces
    assert np.abs(x1[interior] - x0[interior]).max() <= 1e-9 * dx


def _disorder(x, dx, dim, periodic):
    """Spread of the nearest-neighbour distance, in dx."""
    from scipy.spatial import cKDTree
    t = cKDTree(x[:, :dim] % 1.0 if periodic else x[:, :dim], boxsize=1.0 if periodic else None)
    d, _ = t.query(x[:, :dim] % 1.0 if periodic else x[:, :dim], k=2)
    return np.std(d[:, 1]) / dx, np.min(d[:, 1]) / dx


def test_orders_a_disordered_arrangement():
    """A periodic block jittered by 0.3 dx, shifted repeatedly (no flow): the spread of the
    nearest-neighbour distance falls and the closest pair opens up (what shifting is for)."""
    s, mech, reg, dx = _block(3, 20, 2, jitter=0.3, periodic=True, correct=False)
    sd0, mn0 = _disorder(s.p.real("x"), dx, 2, True)
    dt = 0.3 * mech.h / (10.0 + 1.0)
    for _ in range(40):
        reg.apply(s.p, s.nl, mech, dt)
        s.rebuild()
    sd1, mn1 = _disorder(s.p.real("x"), dx, 2, True)
    assert sd1 < 0.5 * sd0 and mn1 > mn0


def test_solid_and_clamped_particles_stay():
    """With strength and no phase model the body is solid: shifting leaves it; clamped particles
    never move even where the model acts."""
    s, mech, reg, dx = _block(1, 10, 2, jitter=0.2)
    mech.strength = True
    x0 = s.p.real("x").copy()
    reg.apply(s.p, s.nl, mech, 1e-3)
    assert np.array_equal(s.p.real("x"), x0)
    mech.strength = False
    s.p.add("fixed", dtype=np.bool_)[:] = s.p.x[:, 1] < 0.3
    mech.present["fixed"] = True
    reg.apply(s.p, s.nl, mech, 1e-3)
    fx = s.p["fixed"][:s.p.n_real]
    assert np.array_equal(s.p.real("x")[fx], x0[fx]) and not np.array_equal(s.p.real("x")[~fx], x0[~fx])
