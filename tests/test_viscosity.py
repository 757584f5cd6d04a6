"""The melt's viscous operator, both forms (sphv.mechanics.kinds: ``newtonian``, the seed's 2 mu dev D
in the stress, two sweeps; ``pairwise``, its Laplacian as a pair term): on a periodic lattice each
Fourier mode is an eigenfunction of the discrete operator, so the acceleration it gives a mode is the
exact one times the operator's lattice symbol, which is computed here independently (numpy sums over
the lattice offsets).  Checked: the measured decay equals the symbol to round-off, the symbol converges
to 1 at order >= 2, and the pair term conserves momentum and only heats (hypothesis, random clouds)."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.kernels import KERNELS
from sphv.materials import material_from_dict
from sphv.mechanics.momentum import PairViscosity, momentum_sweep
from sphv.neighbours import Domain, build
from sphv.pairs import box_of
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY
from sphv.solver import Solver

FLUID = {"name": "viscous test fluid", "density": "1 kg/m^3", "heat_capacity": "1000 J/(kg*K)",
         "conductivity": "1 W/(m*K)", "viscosity": "0.01 Pa*s", "bulk_modulus": "100 Pa"}
NU = 0.01
K = 2.0 * np.pi


def _offsets(kernel, dx):
    """Lattice offsets y = x_b - x_a within the support, their V, G = -W'(r)/r and grad_a W."""
    k = KERNELS[kernel]
    h = k.h_factor * dx
    R = int(np.ceil(k.support * h / dx)) + 1
    i, j = np.meshgrid(np.arange(-R, R + 1), np.arange(-R, R + 1), indexing="ij")
    y = np.c_[i.ravel(), j.ravel()].astype(float) * dx
    y = y[np.any(y != 0, axis=1)]
    gw = k.grad(np.c_[-y, np.zeros(len(y))], h, 2)[:, :2]       # grad_a W_ab at x_a - x_b = -y
    G = np.sum(gw * y, axis=1) / np.sum(y * y, axis=1)           # -W'(r)/r, as grad_a W = G y
    return y, dx * dx, G, gw


def symbols(kernel, dx, kvec):
    """(laplacian, g): the pair Laplacian's symbol -2 sum V G (cos k.y - 1) / |k|^2 (1 for the exact
    operator) and the SPH gradient's symbol g = sum V sin(k.y) grad_a W (k for the exact one)."""
    y, V, G, gw = _offsets(kernel, dx)
    ky = y @ kvec
    lap = -2.0 * np.sum(V * G * (np.cos(ky) - 1.0)) / (kvec @ kvec)
    g = np.sum(V * np.sin(ky)[:, None] * gw, axis=0)
    return lap, g


def _decay(n, viscosity, mode, kernel="quintic"):
    """sum a . v / sum a_exact . v of the mechanics' viscous acceleration on an n x n periodic lattice."""
    mat = material_from_dict(FLUID, "<tests/test_viscosity.py>")
    dx = 1.0 / n
    x = lattice([0.0, 0.0], [1.0, 1.0], dx)
    p = make_particles(x, dx * dx, [mat], 0, 300.0, 2)
    p["v"] = np.zeros((p.n, 3))
    X, Y = K * x[:, 0], K * x[:, 1]
    if mode == "vortex":              # the Taylor-Green mode: divergence-free, k = 2 pi (1, 1)
        p["v"][:, 0], p["v"][:, 1] = -np.cos(X) * np.sin(Y), np.sin(X) * np.cos(Y)
        exact = -2.0 * K ** 2 * NU * p["v"][:, :2]
    else:                             # a compression wave v = (sin 2 pi x, 0): (4/3) nu d2v/dx2
        p["v"][:, 0] = np.sin(X)
        exact = -(4.0 / 3.0) * K ** 2 * NU * p["v"][:, :2]
    k = KERNELS[kernel]
    h = k.h_factor * dx
    dom = Domain.box([0.0, 0.0], [1.0, 1.0], [True, True])
    mech = REGISTRY.get("mechanics", "seed")(k, h, 2, dom, [mat], eos="linear", strength=False,
                                              viscosity=REGISTRY.from_spec("viscosity", viscosity),
                                              dissipation=REGISTRY.from_spec("dissipation", "none"))
    s = Solver(p, [mech], kernel=k, h=h, domain=dom, integrator="heun")
    s.evaluate(s.p)           # the stress form takes D from the previous evaluation: evaluate twice
    s.evaluate(s.p)
    a, v = s.p.real("dvdt")[:, :2], s.p.real("v")[:, :2]
    return float(np.sum(a * v) / np.sum(exact * v))


def expected(n, viscosity, mode, kernel="quintic"):
    """The decay ratio the lattice symbols predict."""
    dx = 1.0 / n
    if mode == "vortex":
        kv = np.array([K, K])
        lap, g = symbols(kernel, dx, kv)
        return lap if viscosity == "pairwise" else float(g @ g) / float(kv @ kv)
    kv = np.array([K, 0.0])
    lap, g = symbols(kernel, dx, kv)
    if viscosity == "pairwise":       # the pair Laplacian plus the stress's (mu/3) div v
        return (lap + g[0] ** 2 / K ** 2 / 3.0) / (4.0 / 3.0)
    return g[0] ** 2 / K ** 2


@pytest.mark.parametrize("viscosity", ["newtonian", "pairwise"])
@pytest.mark.parametrize("mode", ["vortex", "compression"])
def test_lattice_decay_is_the_symbol_and_converges(viscosity, mode):
    """Measured = symbol to 1e-9 (round-off of sums of ~100 terms of order 1), and the error 1 - ratio
    falls at order >= 1.8 over 16 / 32 / 64 particles a wavelength: a second-order operator (the
    symbols' leading error is (kh)^2), 16 a wavelength being short of the asymptotic range (1.97 there
    for the two-sweep form)."""
    sizes = (16, 32, 64)
    got = [_decay(n, viscosity, mode) for n in sizes]
    want = [expected(n, viscosity, mode) for n in sizes]
    assert np.allclose(got, want, rtol=1e-9, atol=0.0), (got, want)
    err = np.abs(1.0 - np.array(got))
    orders = np.log2(err[:-1] / err[1:])
    assert np.all(orders >= 1.8), orders


def test_pairwise_laplacian_is_the_more_accurate():
    """The reason for the pair form: at 50 particles a wavelength (R2's 50 x 50) the Taylor-Green mode
    decays 1.4 % too slowly with the two-sweep stress and 0.3 % with the pair Laplacian (symbols)."""
    two_sweep, pair = expected(50, "newtonian", "vortex"), expected(50, "pairwise", "vortex")
    assert abs(1 - pair) < 0.25 * abs(1 - two_sweep)
    assert abs(1 - two_sweep) > 0.01


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 150), dim=st.sampled_from([1, 2, 3]))
def test_pair_viscosity_conserves_momentum_and_only_heats(seed, n, dim):
    rng = np.random.default_rng(seed)
    dx = 1e-6
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(0, dx * n ** (1 / dim), (n, dim))
    v = rng.normal(0, 100.0, (n, 3))
    m = rng.uniform(0.8, 1.2, n) * 7000 * dx ** dim
    rho = 7000.0 * rng.uniform(0.97, 1.03, n)
    mu = np.where(rng.random(n) < 0.7, 6e-3, 0.0) * rng.uniform(0.5, 2.0, n)     # melt beside solid (mu 0)
    k = KERNELS["quintic"]
    h = 1.0 * dx
    nl = build(x, k.support * h)
    dvdt, L, eav, ev = np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n), np.zeros(n)
    momentum_sweep(box_of(Domain.open().length, dim), x, v, m, rho, np.zeros((n, 6)), None, n, nl.off, nl.nbr,
                   k.kid, h, k.norm(dim, h) / h ** 2, None, None, None, None, dvdt, L, eav, None, None,
                   None, None, None, None, PairViscosity(mu), ev)
    f = m[:, None] * dvdt
    assert np.abs(f.sum(0)).max() <= 1e-12 * (np.abs(f).sum() + 1e-300)
    assert np.all(ev >= 0.0)
    scale = np.abs(m[:, None] * v * dvdt).sum() + np.abs(m * ev).sum() + 1e-300
    assert abs(np.sum(m[:, None] * v * dvdt) + np.sum(m * ev)) <= 1e-12 * scale


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(1, 60), pairwise=st.booleans())
def test_viscous_power_is_two_mu_deviatoric_strain_rate_squared(seed, n, pairwise):
    """The melt's viscous dissipation rate booked each step (sphv.mechanics.solid.viscous_power) against
    the 3 x 3 matrix form: sum V 2 mu D':D' over the melt, D' = sym(L) - tr(L) I / 3, or the pairwise
    viscosity's (mu / 3) (tr L)^2 (its pair term books the rest)."""
    from sphv.mechanics.solid import viscous_power
    rng = np.random.default_rng(seed)
    L = rng.normal(0, 1e6, (n + 3, 9))              # rows beyond n (ghosts) must not count
    V = rng.uniform(0.5, 2.0, n + 3) * 1e-18
    mu = rng.uniform(1e-3, 1e-2, n + 3)
    liquid = rng.random(n + 3) < 0.7
    M = L[:n].reshape(-1, 3, 3)
    D = 0.5 * (M + M.transpose(0, 2, 1))
    tr = np.trace(M, axis1=1, axis2=2)
    Dd = D - tr[:, None, None] / 3 * np.eye(3)
    per = (mu[:n] / 3 * tr ** 2) if pairwise else (2 * mu[:n] * np.sum(Dd * Dd, axis=(1, 2)))
    want = float(np.sum((V[:n] * per)[liquid[:n]]))
    got = viscous_power(L, V, mu, liquid, n, pairwise)
    assert got >= 0.0
    assert abs(got - want) <= 1e-12 * abs(want) + 1e-300
