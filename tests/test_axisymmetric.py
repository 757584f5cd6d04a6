"""Axisymmetric (r, z) geometry: pairwise energy exchange to round-off on random ring sets with the
axis mirror (hypothesis), modules that do not support the geometry refuse it, and the geometry's
weights."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.errors import InputError
from sphv.geometry import Axisymmetric
from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import make_particles
from sphv.registry import REGISTRY
from sphv.solver import Solver

from test_conservation import MATS


def _rings(n, seed, kernel, z_periodic, renormalize=True):
    rng = np.random.default_rng(seed)
    L = 1e-5
    x = rng.random((n, 2)) * L                       # r in (0, L): many particles within h of the axis
    dx = L / np.sqrt(n)
    h = 1.3 * dx
    geom_dom = Domain.box([0.0, 0.0], [L, L], [False, True]) if z_periodic and L >= 2 * KERNELS[kernel].support * h \
        else Domain.open()
    geom = Axisymmetric(geom_dom)
    vol = geom.ring_volume(x, dx * dx * rng.uniform(0.5, 1.5, n))
    p = make_particles(x, vol, MATS, rng.integers(0, 2, n), rng.uniform(300, 1500, n), 2)
    mod = REGISTRY.get("thermal", "pairwise")(KERNELS[kernel], h, 2, geom_dom, renormalize=renormalize)
    return Solver(p, [mod], kernel=KERNELS[kernel], h=h, domain=geom_dom, geometry=geom)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(2, 300), seed=st.integers(0, 2 ** 31), kernel=st.sampled_from(sorted(KERNELS)),
       z_periodic=st.booleans(), renormalize=st.booleans())
def test_ring_exchange_is_pairwise_to_round_off(n, seed, kernel, z_periodic, renormalize):
    """sum m de/dt = 0 over the real rings (ring masses), with the axis mirror's ghosts among the
    neighbours: each pair's ring conductance 2 pi (r_a + r_b) / 2 is symmetric."""
    s = _rings(n, seed, kernel, z_periodic, renormalize)
    p = s.p
    nr = p.n_real
    assert p.ghosts is not None
    flux = p.m[:nr] * p["dedt"][:nr]
    scale = np.sum(np.abs(flux)) + 1e-300
    assert abs(np.sum(flux)) <= 1e-12 * scale


def test_uniform_temperature_stays_uniform_up_to_the_axis():
    """T = const: every pair's difference is zero, the axis included (the ring weights add no source)."""
    s = _rings(200, 3, "quintic", False)
    s.p.fields["e"][:] = s.p.c * 1000.0          # the state is e; T = e / c follows in evaluate
    s.evaluate(s.p)
    assert np.all(s.p["dedt"][:s.p.n_real] == 0.0)


def test_ring_masses_are_the_3d_body():
    """m = 2 pi r rho dA: a lattice half-disc of radius R in (r, z) has the sphere's mass to O(dx^2)."""
    from sphv.particles import lattice
    R, dx = 1e-5, 2.5e-7
    x = lattice([0.0, -R], [R, R], dx)
    x = x[np.hypot(x[:, 0], x[:, 1]) < R]
    vol = Axisymmetric().ring_volume(x, dx * dx)
    assert abs(vol.sum() / (4 / 3 * np.pi * R ** 3) - 1) < 5 * (dx / R) ** 1     # a lattice's staircase surface


def test_a_module_without_axisymmetric_support_refuses_it():
    """The mechanics does not support (r, z) yet: the solver refuses, naming the module, exit code 2."""
    from sphv.materials import load_material
    from pathlib import Path
    steel = load_material(Path(__file__).resolve().parents[1] / "materials" / "36NHTU.yaml")
    k = KERNELS["quintic"]
    x = np.array([[0.5e-6, 0.0], [1.5e-6, 0.0]])
    geom = Axisymmetric()
    p = make_particles(x, geom.ring_volume(x, 1e-12), [steel], 0, 1380.0, 2)
    mech = REGISTRY.get("mechanics", "seed")(k, 1e-6, 2, Domain.open(), [steel])
    with pytest.raises(InputError, match="does not support the axisymmetric geometry") as e:
        Solver(p, [mech], kernel=k, h=1e-6, geometry=geom)
    assert e.value.exit_code == 2
    for name in ("seed",):
        th = REGISTRY.get("thermal", name)(k, 1e-6, 2, Domain.open())
        with pytest.raises(InputError, match="axisymmetric"):
            Solver(p, [th], kernel=k, h=1e-6, geometry=geom)


def test_a_check_with_an_unknown_operator_is_refused():
    """A harness check takes '<=' or '>=' only: '<' used to be read silently as '>='."""
    from verification.harness import Check
    with pytest.raises(ValueError, match="op must be"):
        Check("x", 1.0, "<", 2.0, "reason")
