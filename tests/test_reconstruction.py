"""The limited linear reconstruction of the pair dissipation's velocity jump
(sphv.dissipation.reconstruction), for both dissipation models: momentum and the pair energy identity
stay exact (hypothesis, random clouds and random gradients, 1D/2D/3D); a linear velocity field with
its exact gradient is not dissipated at all; and no particle is ever heated more than by the plain
term, nor cooled."""
import numpy as np
from hypothesis import given, settings, strategies as st

from sphv.dissipation.monaghan import MonaghanAV
from sphv.dissipation.riemann import RiemannAcoustic
from test_riemann import _cloud, _sweep


def _models(P, cs, h, n, Lr):
    """Both pair terms, with the reconstruction's gradient ``Lr`` (None: plain)."""
    return (RiemannAcoustic(3.0, True, P, cs, None, Lr),
            MonaghanAV(1.0, 2.0, h, 0.01 * h * h, cs, np.ones(n), Lr))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 150), dim=st.sampled_from([1, 2, 3]), two=st.booleans())
def test_momentum_and_pair_energy_exact(seed, n, dim, two):
    x, v, m, rho, cs, P, h = _cloud(seed, n, dim, two)
    Lr = np.random.default_rng(seed + 1).normal(0.0, 1e8, (n, 9))     # ~ 100 m/s over 1 um, random
    for model in _models(P, cs, h, n, Lr):
        a, e = _sweep(x, v, m, rho, model, h, dim)
        f = m[:, None] * a
        assert np.abs(f.sum(0)).max() <= 1e-12 * (np.abs(f).sum() + 1e-300)
        scale = np.abs(m[:, None] * v * a).sum() + np.abs(m * e).sum() + 1e-300
        assert abs(np.sum(m[:, None] * v * a) + np.sum(m * e)) <= 1e-12 * scale


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 150), dim=st.sampled_from([1, 2, 3]))
def test_never_heats_more_than_the_plain_term_nor_cools(seed, n, dim):
    """Equal states (only the dissipative part is left): each pair's heating with the reconstruction
    lies between 0 and the plain term's, so every particle's does too (1e-12: the sums' round-off)."""
    x, v, m, rho, cs, P, h = _cloud(seed, n, dim, False, uniform_state=True)
    rng = np.random.default_rng(seed + 2)
    Lr = rng.normal(0.0, 1e8, (n, 9))
    for plain, rec in zip(_models(P, cs, h, n, None), _models(P, cs, h, n, Lr)):
        _, e0 = _sweep(x, v, m, rho, plain, h, dim)
        _, e1 = _sweep(x, v, m, rho, rec, h, dim)
        tol = 1e-12 * (np.abs(e0).max() + 1e-300)
        assert np.all(e1 >= -tol) and np.all(e1 <= e0 + tol)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 150), dim=st.sampled_from([1, 2, 3]))
def test_linear_field_with_its_gradient_is_not_dissipated(seed, n, dim):
    """v = v0 + G x (a compression with shear: every pair's jump is the linear field's) and L = G:
    the reconstruction leaves nothing to dissipate, while the plain term does dissipate it.  Bound:
    the jump and the slopes differ by the rounding of v (1e-12 of the plain term)."""
    x, _, m, rho, cs, P, h = _cloud(seed, n, dim, False, uniform_state=True)
    rng = np.random.default_rng(seed + 3)
    G = np.zeros((3, 3))
    A = rng.normal(0.0, 1e8, (dim, dim))
    # compressive on the whole: the symmetric part negative definite, so every pair approaches (a plain
    # shift by -2e8 left seed 0, n 20, 1D expanding: no pair to dissipate; found by hypothesis 2026-12-16)
    G[:dim, :dim] = A - (max(0.0, np.linalg.eigvalsh(0.5 * (A + A.T)).max()) + 2e8) * np.eye(dim)
    v = rng.normal(0.0, 50.0, 3) + x @ G.T
    Lr = np.tile(G.reshape(9), (n, 1))
    for plain, rec in zip(_models(P, cs, h, n, None), _models(P, cs, h, n, Lr)):
        a0, e0 = _sweep(x, v, m, rho, plain, h, dim)
        a1, e1 = _sweep(x, v, m, rho, rec, h, dim)
        if n >= 20:          # a cloud this dense has pairs in reach: the plain term does dissipate the field
            assert np.abs(e0).max() > 0.0
        assert np.abs(a1).max() <= 1e-10 * (np.abs(a0).max() + 1e-300)
        assert np.abs(e1).max() <= 1e-10 * (np.abs(e0).max() + 1e-300)
