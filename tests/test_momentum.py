"""M1/M2 on random particle clouds (hypothesis): the seed's symmetrised momentum equation conserves
linear momentum to round-off; angular momentum for central (pressure + artificial viscosity)
forces; and the stress power balances the kinetic-energy rate exactly (seed eq. 13), with the
artificial viscosity's heating balancing its work."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from numba import njit

from sphv.kernels import KERNELS, kernel_fac
from sphv.pairs import box_of
from sphv.mechanics.momentum import stress_power
from sphv.neighbours import Domain, build


def _cloud(seed, n, dim, isotropic):
    """The random clouds of verification case M1/M2 (one definition for both)."""
    from verification.cases.mechanics import _random_cloud
    return _random_cloud(seed, n, dim, isotropic)


def _sweep(x, v, m, rho, sig, cs, h, dim, kernel, alpha, beta, art=0.0, corrected=False):
    from verification.cases.mechanics import cloud_sweep
    return cloud_sweep(x, v, m, rho, sig, cs, h, dim, kernel, alpha, beta, art, corrected)


#: the term combinations of the default suite, (dim, artificial viscosity, artificial stress, corrected
#: gradient): every dimension, each term on and off.  Each combination is a compile of the momentum sweep
#: (20-30 s: numba specialises on which terms are None), so the default suite takes these, chosen to share
#: the compiles of M1 (verification/cases/mechanics.py) and of the corrected-gradient test below, and
#: ``-m slow`` runs all 24 (test_momentum_and_energy_balance_every_combination).
COMBOS = [(1, True, False, True), (2, True, False, False), (3, True, False, True), (1, False, False, True),
          (3, False, False, True), (3, True, True, False), (2, False, True, True)]
ALL_COMBOS = [(d, av, art, c) for d in (1, 2, 3) for av in (False, True) for art in (False, True) for c in (False, True)]


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 300), kernel=st.sampled_from(sorted(KERNELS)),
       isotropic=st.booleans(), combo=st.sampled_from(COMBOS))
def test_momentum_and_energy_balance(seed, n, kernel, isotropic, combo):
    """With artificial viscosity and Monaghan's artificial stress too (its work is booked in e), and
    with the corrected gradient, which keeps all three balances and adds angular momentum for any
    symmetric stress."""
    _balance(seed, n, kernel, isotropic, *combo)


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 300), kernel=st.sampled_from(sorted(KERNELS)),
       isotropic=st.booleans(), combo=st.sampled_from(ALL_COMBOS))
def test_momentum_and_energy_balance_every_combination(seed, n, kernel, isotropic, combo):
    _balance(seed, n, kernel, isotropic, *combo)


def _balance(seed, n, kernel, isotropic, dim, av, art, corrected):
    x, v, m, rho, sig, cs, h = _cloud(seed, n, dim, isotropic)
    alpha, beta = (1.0, 2.0) if av else (0.0, 0.0)
    dvdt, L, eav = _sweep(x, v, m, rho, sig, cs, h, dim, kernel, alpha, beta, 0.3 if art else 0.0, corrected)
    force = m[:, None] * dvdt
    fscale = np.abs(force).sum() + 1e-300
    # M1: linear momentum
    assert np.all(np.abs(force.sum(0)) <= 1e-12 * fscale)
    full = corrected and _fully_corrected(x, m, rho, h, dim, kernel)
    if (isotropic or full) and not art:     # central pair forces, or the corrected gradient: angular momentum
        torque = np.cross(x, force).sum(0)
        tscale = (np.linalg.norm(x, axis=1)[:, None] * np.abs(force)).sum() + 1e-300
        assert np.all(np.abs(torque) <= 1e-12 * tscale)
    # M2: kinetic-energy rate + stress power + artificial-viscosity heating = 0 (seed eq. 13)
    sp = np.zeros(n)
    stress_power(sig, L, rho, n, sp)
    kin = np.sum(m[:, None] * v * dvdt)
    internal = np.sum(m * (sp + eav))
    scale = np.sum(np.abs(m[:, None] * v * dvdt)) + np.sum(np.abs(m * sp)) + 1e-300
    assert abs(kin + internal) <= 1e-11 * scale


@njit(cache=True)
def _fac_matrix(r, h, kid, dim, support):
    out = np.zeros(r.shape)
    for a in range(r.shape[0]):
        for b in range(r.shape[1]):
            q = r[a, b] / h
            if 0.0 < q < support:
                out[a, b] = kernel_fac(kid, dim, q)
    return out


def _moment_matrices(x, m, rho, h, dim, kernel):
    """A_a = sum_b V_b (x_b - x_a) (x) grad_a W_ab by brute force (all pairs, no neighbour lists)."""
    k = KERNELS[kernel]
    d = x[:, None, :] - x[None, :, :]                           # x_a - x_b
    f = _fac_matrix(np.linalg.norm(d, axis=2), h, k.kid, dim, k.support)
    gw = (k.norm(dim, h) / h ** 2) * f[:, :, None] * d          # grad_a W_ab
    A = np.einsum("b,abi,abj->aij", m / rho, -d, gw)
    return A[:, :dim, :dim]


def _corrected_mask(x, m, rho, h, dim, kernel):
    """Per particle: whether its matrix B_a inverts its moment matrix (A_a B_a = I, no B = I fallback),
    A computed here independently of the sweep's loop."""
    from verification.cases.mechanics import cloud_corrected_matrices
    n = x.shape[0]
    B = cloud_corrected_matrices(x, m, rho, h, dim, kernel)
    A = _moment_matrices(x, m, rho, h, dim, kernel)
    Bm = B[:, [0, 3, 4, 3, 1, 5, 4, 5, 2]].reshape(n, 3, 3)[:, :dim, :dim]
    return np.all(np.isclose(A @ Bm, np.eye(dim), atol=1e-9), axis=(1, 2))


def _fully_corrected(x, m, rho, h, dim, kernel):
    """True when every particle's moment matrix is well enough conditioned to be inverted (no B = I
    fallback): only then is the torque of a deviatoric stress exactly zero."""
    return bool(_corrected_mask(x, m, rho, h, dim, kernel).all())


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(30, 250), dim=st.sampled_from([1, 2, 3]),
       kernel=st.sampled_from(sorted(KERNELS)), jitter=st.floats(0.0, 0.6))
def test_corrected_gradient_is_exact_for_linear_velocity(seed, n, dim, kernel, jitter):
    """L = (sum V (v_b - v_a) (x) grad W) B_a reproduces a linear velocity field's gradient at every
    particle that keeps its correction (A_a B_a = I), on a jittered ball with free surfaces and random
    masses and densities."""
    from verification.cases.mechanics import _random_cloud
    x, _, m, rho, sig, cs, h = _random_cloud(seed, n, dim, True, jitter)
    n = x.shape[0]
    rng = np.random.default_rng(seed)
    G = np.zeros((3, 3))
    G[:dim, :dim] = rng.normal(0, 1e6, (dim, dim))
    v = x @ G.T
    _, L, _ = _sweep(x, v, m, rho, sig, cs, h, dim, kernel, 0.0, 0.0, corrected=True)
    ok = _corrected_mask(x, m, rho, h, dim, kernel)
    assert ok.sum() >= 1
    Lm = L.reshape(n, 3, 3)[ok][:, :dim, :dim]
    np.testing.assert_allclose(Lm, np.broadcast_to(G[:dim, :dim], Lm.shape), rtol=0,
                               atol=1e-7 * np.abs(G).max())


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2 ** 31), kernel=st.sampled_from(sorted(KERNELS)),
       jitter=st.sampled_from([0.0, 1e-13, 1e-3, 0.05, 0.3]))
def test_the_sweep_is_the_sum_over_every_pair(seed, kernel, jitter):
    """The momentum sweep's stress term and velocity gradient are the sums over every pair of particles,
    written out here in NumPy with the kernel's own gradient, from lists built 30 % beyond the support
    (a listed pair beyond it must add nothing); on a lattice whose shell of neighbours sits at exactly
    the support (jitter 0, and 1e-13 of a spacing either side) and on jittered ones, where the pairs
    just inside the support carry a weight.  Tolerance: the sums' round-off, 1e-12 of the sum of their
    terms' sizes; a dropped pair with a weight shows above it (checked: skipping the pairs with
    |(dw/dq)/q| < 1e-3 fails at jitter 1e-3).  (A sweep that skipped the pairs beyond the support,
    tried 2026-12-17, gave the same bits and no measurable gain: benchmarks.ab, 0.98-1.08.)"""
    from sphv.mechanics.momentum import momentum_sweep
    k = KERNELS[kernel]
    rng = np.random.default_rng(seed)
    h = 3.0 / k.support                            # the support is 3 spacings: its shell holds lattice points
    g = np.arange(7, dtype=float)
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    x += jitter * rng.standard_normal(x.shape)
    n = x.shape[0]
    v = rng.standard_normal((n, 3))
    m = 1.0 + 0.1 * rng.random(n)
    rho = 1.0 + 0.1 * rng.random(n)
    sig = rng.standard_normal((n, 6))
    B = np.tile([1.0, 1.0, 1.0, 0.0, 0.0, 0.0], (n, 1))     # the corrected path with B = I: the plain sums
    nl = build(x, 1.3 * k.support * h)
    dvdt, L, eav = np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n)
    momentum_sweep(box_of(Domain.open().length, 3), x, v, m, rho, sig, B, n, nl.off, nl.nbr, k.kid, h,
                   k.norm(3, h) / h ** 2, None, None, None, None, dvdt, L, eav, None, None)
    gW = k.grad(x[:, None, :] - x[None, :, :], h, 3)                   # grad_a W_ab, every pair
    S = sig[:, [0, 3, 4, 3, 1, 5, 4, 5, 2]].reshape(n, 3, 3)
    c = m[None, :] / (rho[:, None] * rho[None, :])
    terms = c[:, :, None] * np.einsum("abkl,abl->abk", S[:, None] + S[None, :], gW)
    u = v[None, :, :] - v[:, None, :]
    gterms = (m / rho)[None, :, None, None] * u[:, :, :, None] * gW[:, :, None, :]
    np.testing.assert_allclose(dvdt, terms.sum(1), rtol=0, atol=1e-12 * np.abs(terms).sum(1).max())
    np.testing.assert_allclose(L, gterms.sum(1).reshape(n, 9), rtol=0,
                               atol=1e-12 * np.abs(gterms).sum(1).max())


def test_anisotropic_stress_breaks_angular_momentum():
    """Documented limitation of the seed's form: a non-central pair force with deviatoric stress."""
    x, v, m, rho, sig, cs, h = _cloud(5, 200, 2, isotropic=False)
    dvdt, _, _ = _sweep(x, v, m, rho, sig, cs, h, 2, "cubic", 0.0, 0.0)
    force = m[:, None] * dvdt
    torque = np.cross(x, force).sum(0)
    tscale = (np.linalg.norm(x, axis=1)[:, None] * np.abs(force)).sum()
    assert np.abs(torque).max() > 1e-6 * tscale


def test_uniform_stress_gives_no_interior_force_on_a_lattice():
    """A uniform stress field is in equilibrium: interior particles of a lattice feel no force."""
    from sphv.particles import lattice
    dim, dx = 2, 1e-6
    x2 = lattice([0, 0], [20e-6, 20e-6], dx)
    n = x2.shape[0]
    x = np.zeros((n, 3))
    x[:, :2] = x2
    sig = np.tile([-1e9, -2e9, 0.0, 3e8, 0.0, 0.0], (n, 1))
    dvdt, L, _ = _sweep(x, np.zeros((n, 3)), np.full(n, 7870 * dx * dx), np.full(n, 7870.0), sig,
                        np.full(n, 5000.0), 1.3 * dx, dim, "cubic", 1.0, 2.0)
    inner = np.all((x2 > 4e-6) & (x2 < 16e-6), axis=1)
    assert np.abs(dvdt[inner]).max() <= 1e-9 * np.abs(dvdt).max()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 300), dim=st.sampled_from([1, 2, 3]),
       kernel=st.sampled_from(sorted(KERNELS)), eps=st.floats(0.01, 1.0))
def test_xsph_keeps_the_mass_centre_velocity(seed, n, dim, kernel, eps):
    """XSPH's correction is antisymmetric in m_a m_b: sum m xdot = sum m v to round-off, and a
    uniform velocity is left unchanged."""
    from sphv.mechanics.momentum import XSPH, momentum_sweep
    x, v, m, rho, _, _, h = _cloud(seed, n, dim, True)
    k = KERNELS[kernel]
    nl = build(x, k.support * h)
    out = np.zeros((n, 3))

    def xdot(vel):          # the momentum sweep's XSPH term (zero stress, no other term)
        momentum_sweep(box_of(Domain.open().length, dim), x, vel, m, rho, np.zeros((n, 6)), None, n, nl.off, nl.nbr,
                       k.kid, h, k.norm(dim, h) / h ** 2, None, None, None, XSPH(eps, k.norm(dim, h)),
                       np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n), None, out)
        return out
    xdot(v)
    scale = np.sum(m[:, None] * np.abs(v), axis=0).max()
    assert np.abs(np.sum(m[:, None] * (out - v), axis=0)).max() <= 1e-12 * scale
    assert np.abs(out - v).max() > 0                    # the correction acts on a random field
    u = np.tile([3.0, -2.0, 1.0], (n, 1))
    assert np.array_equal(xdot(u), u)


def test_melt_pressure_floor():
    """The cavitation floor clips the melt's tension and leaves the solid's and compression alone."""
    from sphv.mechanics.solid import assemble_stress
    from sphv.eos import LINEAR
    rho = np.array([7000.0, 7000.0, 8000.0, 7000.0])
    n = rho.size
    e = np.zeros(n)
    mat = np.zeros(n, np.int32)
    phase = np.array([2, 2, 2, 0], np.int8)          # liquid, liquid, liquid, solid
    eosc = np.array([[LINEAR, 7800.0, 1e11, 0.0, 0.0]])
    P, cs = np.zeros(n), np.zeros(n)
    sig = np.zeros((n, 6))
    zero = np.zeros(1)
    assemble_stress(rho, e, e, mat, phase, 0, eosc, zero, zero, np.zeros((n, 6)), np.zeros((n, 9)), n, P, cs, sig,
                    True, True, -1e9)
    P_free = 1e11 * (rho / 7800.0 - 1.0)
    assert P_free[0] < -1e9
    np.testing.assert_allclose(P, [-1e9, -1e9, P_free[2], P_free[3]], rtol=1e-15)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 31), plane=st.booleans())
def test_artificial_stress_tensor_against_eigh(seed, plane):
    """The closed-form in-plane branch and the 3D branch agree with NumPy's eigen-decomposition."""
    from sphv.mechanics.momentum import artificial_stress_tensor
    rng = np.random.default_rng(seed)
    n = 50
    sig = rng.normal(0, 1e9, (n, 6))
    if plane:
        sig[:, 4:] = 0.0
    rho = rng.uniform(7000, 8000, n)
    R = np.zeros((n, 6))
    artificial_stress_tensor(sig, rho, 0.3, n, R)
    for i in range(n):
        A = sig[i, [0, 3, 4, 3, 1, 5, 4, 5, 2]].reshape(3, 3)
        w, Q = np.linalg.eigh(A)
        B = Q @ np.diag(np.where(w > 0, -0.3 * w / rho[i] ** 2, 0.0)) @ Q.T
        np.testing.assert_allclose(R[i], B[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]], rtol=0, atol=1e-13 * np.abs(A).max()
                                   / rho[i] ** 2)


def test_an_omitted_tail_and_a_passed_none_share_one_compiled_sweep():
    """numba types an omitted argument apart from a None passed, and each compile of the sweep takes
    20-30 s: the public momentum_sweep passes its whole tail on, so a caller that leaves it out and one
    that spells it out run the same compiled sweep (the checkout's cache held 72 of them before, 32 with an
    omitted tail)."""
    from sphv.mechanics.momentum import _momentum_sweep, momentum_sweep
    x, v, m, rho, sig, cs, h = _cloud(3, 40, 2, False)
    n = x.shape[0]
    k = KERNELS["cubic"]
    nl = build(x, k.support * h)
    args = (box_of(Domain.open().length, 2), x, v, m, rho, sig, None, n, nl.off, nl.nbr, k.kid, h,
            k.norm(2, h) / h ** 2, None, None, None, None, np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n), None, None)
    momentum_sweep(*args)
    before = len(_momentum_sweep.signatures)
    momentum_sweep(*args, None, None, None, None, None, None, None)
    momentum_sweep(*args, cont=None, rows=None, mech=None)
    assert before >= 1 and len(_momentum_sweep.signatures) == before


def test_the_swept_rows_are_a_runtime_switch_of_one_compiled_sweep():
    """``rows`` (the dormant zone) is an index array at run time: a scene with a dormant zone runs the
    compile of the scene without (a None-or-array argument doubled the compiled sweeps, 20-30 s a compile);
    every row gives the same bits as the sweep without rows, and the rows swept the same bits as in the
    full sweep, the others left as they were."""
    from sphv.mechanics.momentum import _momentum_sweep, momentum_sweep
    x, v, m, rho, sig, cs, h = _cloud(5, 40, 2, False)
    n = x.shape[0]
    k = KERNELS["cubic"]
    nl = build(x, k.support * h)
    box = box_of(Domain.open().length, 2)
    s = k.norm(2, h) / h ** 2

    def gather(rows):
        out = (np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n))
        momentum_sweep(box, x, v, m, rho, sig, None, n, nl.off, nl.nbr, k.kid, h, s, None, None, None, None, *out,
                       None, None, rows=rows)
        return out

    ref = gather(None)
    before = len(_momentum_sweep.signatures)
    every = gather(np.arange(n, dtype=np.int64))
    part = gather(np.arange(0, n, 3, dtype=np.int64))
    assert len(_momentum_sweep.signatures) == before
    for a, b, c in zip(ref, every, part):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(c[::3], a[::3])
        assert not c[1::3].any() and not c[2::3].any()
