"""Kernel properties: normalisation by quadrature, compact support, radial symmetry, gradient
antisymmetry, and lattice moments."""
import functools
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from sphv.kernels import KERNELS

NAMES = sorted(KERNELS)
DIMS = (1, 2, 3)
SURFACE = {1: lambda r: 2.0, 2: lambda r: 2 * math.pi * r, 3: lambda r: 4 * math.pi * r * r}


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("dim", DIMS)
def test_normalisation_by_quadrature(name, dim):
    k = KERNELS[name]
    h = 0.7
    val, _ = quad(lambda r: k.w(r, h, dim).item() * SURFACE[dim](r), 0, k.support * h,
                  points=[h, 2 * h], epsabs=1e-14, epsrel=1e-13, limit=200)
    assert abs(val - 1.0) < 1e-6


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("dim", DIMS)
def test_gradient_is_derivative_of_w(name, dim):
    k = KERNELS[name]
    r = np.linspace(0.05, k.support - 0.05, 37)
    eps = 1e-6
    dwdr = (k.w(r + eps, 1.0, dim) - k.w(r - eps, 1.0, dim)) / (2 * eps)
    g = k.grad(np.c_[r, np.zeros((r.size, dim - 1))], 1.0, dim)[:, 0]
    assert np.allclose(g, dwdr, rtol=1e-6, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(NAMES), dim=st.sampled_from(DIMS), h=st.floats(1e-7, 10.0),
       # q = 0 exactly, or >= 1e-6: subnormal separations (~1e-315 m) lose relative precision in the
       # test's own rotation, not in the kernel
       q=st.one_of(st.just(0.0), st.floats(1e-6, 4.0)), seed=st.integers(0, 2 ** 31))
def test_support_symmetry_antisymmetry(name, dim, h, q, seed):
    k = KERNELS[name]
    rng = np.random.default_rng(seed)
    u = rng.standard_normal(dim)
    u /= np.linalg.norm(u)
    x = q * h * u
    w = k.w(np.linalg.norm(x), h, dim)
    if np.linalg.norm(x) / h >= k.support:     # the rounded separation decides (q = 2 may land just inside)
        assert w == 0.0 and np.all(k.grad(x, h, dim) == 0.0)
    else:
        assert w >= 0.0
    # radial symmetry: W and |grad W| depend on |x| only
    R = np.linalg.qr(rng.standard_normal((dim, dim)))[0]
    y = R @ x
    # absolute slack relative to the kernel's own scale: at the support edge a rotation can move the
    # rounded |x| across q = support, between 0 and a value ~1e-80 of the peak
    w_scale = float(k.w(0.0, h, dim))
    assert np.isclose(k.w(np.linalg.norm(y), h, dim), w, rtol=1e-12, atol=1e-12 * w_scale)
    g = k.grad(x, h, dim)
    g_scale = w_scale / h
    assert np.allclose(k.grad(y, h, dim), R @ g, rtol=1e-10, atol=1e-12 * g_scale)
    # antisymmetry of the gradient
    assert np.array_equal(k.grad(-x, h, dim), -g)
    # it points inwards (W decreases with r)
    assert np.dot(g, x) <= 0.0


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("dim", DIMS)
def test_lattice_moments(name, dim):
    """On a unit lattice, sum_j W_ij ~ 1 (zeroth moment), sum_j x_ji W_ij = 0 exactly, and
    sum_j x_ji (x) grad_i W_ij ~ I (first moment of the gradient), for h/dx = 3 where all the kernels'
    lattice sums are within 1e-3 of the continuum (Wendland C2 in 1D, whose lattice sums converge
    slowest, needs h/dx = 3 for that: 7.7e-4 there, 3.9e-3 at h/dx = 2)."""
    k = KERNELS[name]
    h = 3.0
    m = int(np.ceil(k.support * h)) + 1
    ax = np.arange(-m, m + 1, dtype=float)
    g = np.stack(np.meshgrid(*([ax] * dim), indexing="ij"), -1).reshape(-1, dim)
    r = np.linalg.norm(g, axis=1)
    W = k.w(r, h, dim)
    xij = -g                          # x_i - x_j with x_i at the origin
    assert abs(W.sum() - 1.0) < 1e-3
    assert np.allclose((g * W[:, None]).sum(0), 0.0, atol=1e-14)
    grad = k.grad(xij, h, dim)
    M = np.einsum("ja,jb->ab", g, grad)
    assert np.allclose(M, np.eye(dim), atol=1e-3)


# --- the quintic's branch-free form (sphv.kernels._quintic_w / _quintic_fac) ---------------------------------
def _quintic_piecewise(q):
    """(w, (dw/dq)/q) of the quintic as Morris et al. write it, piece by piece (the form sphv evaluated before
    the pieces were selected without a branch): the reference for every bit."""
    if q < 1.0:
        q2 = q * q
        return 66.0 - 60.0 * q2 + 30.0 * q2 * q2 - 10.0 * q2 * q2 * q, -120.0 + 120.0 * q2 - 50.0 * q2 * q
    if q < 2.0:
        a, b = 3.0 - q, 2.0 - q
        a2, b2 = a * a, b * b
        return a * (a2 * a2) - 6.0 * (b * (b2 * b2)), -5.0 * (a2 * a2 - 6.0 * (b2 * b2)) / q
    if q < 3.0:
        a = 3.0 - q
        a2 = a * a
        return a * (a2 * a2), -5.0 * (a2 * a2) / q
    return 0.0, 0.0


@functools.lru_cache(maxsize=None)
def _compiled_quintic():
    from numba import njit
    from sphv.kernels import QUINTIC, kernel_fac, kernel_w

    @njit
    def both(q):
        w = np.empty(q.shape[0])
        f = np.empty(q.shape[0])
        for k in range(q.shape[0]):
            w[k] = kernel_w(QUINTIC, 3, q[k])
            f[k] = kernel_fac(QUINTIC, 3, q[k])
        return w, f
    return both


_EDGES = [0.0, 1.0, 2.0, 3.0, 5e-324, 1e-300, 0.5]
_EDGES += [float(np.nextafter(e, s)) for e in (1.0, 2.0, 3.0) for s in (0.0, 4.0)]


@settings(max_examples=40, deadline=None)
@given(qs=st.lists(st.one_of(st.floats(0.0, 4.0), st.sampled_from(_EDGES)), min_size=1, max_size=200))
def test_quintic_branch_free_form_has_the_piecewise_bits(qs):
    """The quintic's compiled w and (dw/dq)/q equal the piecewise formulas bit for bit (the sign of a zero
    included), at random q and at the pieces' edges, so selecting the pieces without a branch changed no
    result of any sweep: a failure here means a result-changing edit to the kernel."""
    q = np.array(qs)
    w, f = _compiled_quintic()(q)
    ref = np.array([_quintic_piecewise(v) for v in qs])
    assert w.tobytes() == ref[:, 0].tobytes(), "w(q) differs from the piecewise form"
    assert f.tobytes() == ref[:, 1].tobytes(), "(dw/dq)/q differs from the piecewise form"
