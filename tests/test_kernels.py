"""Kernel properties: normalisation by quadrature, compact support, radial symmetry, gradient
antisymmetry, and lattice moments."""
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
