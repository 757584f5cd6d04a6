"""The Riemann-solver pair dissipation (sphv.dissipation.riemann): exact momentum, the pair energy
identity to round-off (hypothesis, random clouds of two materials in 1D/2D/3D), heating >= 0 where
it should be, and Zhang, Hu & Adams' interface pressure for a pair of equal states."""
import numpy as np
from hypothesis import given, settings, strategies as st

from sphv.dissipation.riemann import RiemannAcoustic
from sphv.kernels import KERNELS
from sphv.mechanics.momentum import momentum_sweep
from sphv.neighbours import Domain, build
from sphv.pairs import box_of


def _cloud(seed, n, dim, two_materials, uniform_state=False):
    rng = np.random.default_rng(seed)
    dx = 1e-6
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(0, dx * n ** (1 / dim), (n, dim))
    v = np.zeros((n, 3))
    v[:, :3] = rng.normal(0, 100.0, (n, 3))
    m = rng.uniform(0.8, 1.2, n) * 7800 * dx ** dim
    if uniform_state:
        rho, cs, P = np.full(n, 7800.0), np.full(n, 4000.0), np.full(n, 1e8)
    else:
        heavy = rng.random(n) < 0.5 if two_materials else np.ones(n, bool)
        rho = np.where(heavy, 7800.0, 2700.0) * rng.uniform(0.97, 1.03, n)
        cs = np.where(heavy, 4600.0, 6300.0) * rng.uniform(0.97, 1.03, n)
        P = rng.normal(0.0, 1e9, n)
    return x, v, m, rho, cs, P, 1.3 * dx


def _sweep(x, v, m, rho, model, h, dim, kernel="cubic"):
    n = len(m)
    k = KERNELS[kernel]
    nl = build(x, k.support * h)
    dvdt, L, eav = np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n)
    momentum_sweep(box_of(Domain.open().length, dim), x, v, m, rho, np.zeros((n, 6)), None, n, nl.off, nl.nbr,
                   k.kid, h, k.norm(dim, h) / h ** 2, model, None, None, None, dvdt, L, eav, None, None)
    return dvdt, eav


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 200), dim=st.sampled_from([1, 2, 3]),
       two=st.booleans(), limited=st.booleans(), eta=st.floats(0.0, 50.0))
def test_momentum_and_pair_energy_exact(seed, n, dim, two, limited, eta):
    x, v, m, rho, cs, P, h = _cloud(seed, n, dim, two)
    a, e = _sweep(x, v, m, rho, RiemannAcoustic(eta, limited, P, cs), h, dim)
    f = m[:, None] * a
    assert np.abs(f.sum(0)).max() <= 1e-12 * (np.abs(f).sum() + 1e-300)
    # the kinetic power of the term and the heating it books cancel: sum m v.a + sum m e = 0
    scale = np.abs(m[:, None] * v * a).sum() + np.abs(m * e).sum() + 1e-300
    assert abs(np.sum(m[:, None] * v * a) + np.sum(m * e)) <= 1e-12 * scale


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 200), dim=st.sampled_from([1, 2, 3]), limited=st.booleans())
def test_uniform_state_only_dissipates(seed, n, dim, limited):
    """Equal impedances and pressures: what is left is the dissipative part, so every particle's
    heating is >= 0 (each pair's work is >= 0), and it vanishes with the limiter in pure expansion."""
    x, v, m, rho, cs, P, h = _cloud(seed, n, dim, False, uniform_state=True)
    a, e = _sweep(x, v, m, rho, RiemannAcoustic(3.0, limited, P, cs), h, dim)
    assert np.all(e >= -1e-12 * (np.abs(e).max() + 1e-300))
    vexp = x * 1e7                                          # homogeneous expansion: every pair separates
    a, e = _sweep(x, vexp, m, rho, RiemannAcoustic(3.0, True, P, cs), h, dim)
    assert np.all(a == 0.0) and np.all(e == 0.0)


def test_two_equal_states_give_zhang_hu_adams_pressure():
    """Two particles of one state approaching at U_L - U_R = dU: P* = P + rho beta dU / 2 with
    beta = min(3 dU, c) (Zhang, Hu & Adams 2017), so the pair's extra acceleration is
    -m (2 P* - 2 P) / rho^2 grad W."""
    h = 1.3e-6
    x = np.array([[0.0, 0.0, 0.0], [1.0e-6, 0.0, 0.0]])
    m = np.array([7.8e-15, 7.8e-15])
    rho, cs, P = np.full(2, 7800.0), np.full(2, 4000.0), np.full(2, 2e8)
    k = KERNELS["cubic"]
    gw = k.grad(x[:1] - x[1:], h, 1)[0, 0]                  # d W / d x_a of the pair
    for dU in (50.0, 2000.0):                               # limited (3 dU < c) and capped (beta = c)
        v = np.array([[0.5 * dU, 0, 0], [-0.5 * dU, 0, 0]])
        a, e = _sweep(x, v, m, rho, RiemannAcoustic(3.0, True, P, cs), h, 1)
        beta = min(3.0 * dU, 4000.0)
        pstar = 2e8 + 0.5 * 7800.0 * beta * dU
        expect = -m[1] * (2 * pstar - 2 * 2e8) / 7800.0 ** 2 * gw
        assert abs(a[0, 0] - expect) <= 1e-12 * abs(expect)
        assert a[0, 0] < 0 < a[1, 0]                       # they repel


import pytest  # noqa: E402


@pytest.mark.parametrize("diss", [{"model": "monaghan"}, {"model": "riemann"}, {"model": "riemann", "limiter": False}])
def test_no_spurious_motion_at_rest_or_in_translation(diss):
    """R3: a 2D melt drop resting on an iron substrate (two materials, free surfaces, no pressure), at
    rest and in uniform translation at 100 m/s, over 1000 steps: no particle's velocity departs from
    the initial one by more than 1e-6 of the sound speed (the pair terms vanish for equal states)."""
    from pathlib import Path

    from sphv.materials import load_material
    from sphv.particles import lattice, make_particles
    from sphv.registry import REGISTRY
    from sphv.solver import Solver
    root = Path(__file__).resolve().parents[1]
    steel, iron = load_material(root / "materials" / "36NHTU.yaml"), load_material(root / "materials" / "iron.yaml")
    dx, R = 0.5e-6, 2e-6
    sub = lattice([-4e-6, -2e-6], [4e-6, 0.0], dx)
    drop = lattice([-R, 0.0], [R, 2 * R], dx)
    drop = drop[np.linalg.norm(drop - [0.0, R], axis=1) < R]
    x = np.concatenate([sub, drop])
    mat = np.r_[np.ones(len(sub), np.int32), np.zeros(len(drop), np.int32)]
    k = KERNELS["quintic"]
    for v0 in (0.0, 100.0):
        p = make_particles(x, dx * dx, [steel, iron], mat, np.where(mat == 0, 1380.0, 300.0), 2)
        p["v"] = np.zeros((p.n, 3))
        p["v"][:, 0] = v0
        mech = REGISTRY.get("mechanics", "seed")(k, dx, 2, Domain.open(), [steel, iron], eos="mie-gruneisen",
                                                  dissipation=REGISTRY.from_spec("dissipation", diss))
        s = Solver(p, [mech], kernel=k, h=dx, integrator="heun", phase="enthalpy")
        s.run(1000 * 2e-11, dt=2e-11)
        dv = np.abs(s.p.real("v") - [v0, 0.0, 0.0]).max()
        assert s.stats.steps >= 1000 and dv <= 1e-6 * 3570.0, dv
