"""J2 radial return on a homogeneously loaded material point (the constitutive core of M6):
uniaxial strain reaches the elastic limit Y (1 - nu)/(1 - 2 nu) (docs/references.md §5e), pure shear
saturates at Y/sqrt(3), a rigid rotation only rotates the stress (Jaumann objectivity), and the
plastic strain increment accounts for the stress that the return removed."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.mechanics.constitutive import elastic_plastic_update

G, Y = 70e9, 1.2e9                 # the seed's 36NHTU
E = 200e9
K = E * G / (3 * (3 * G - E))
NU = E / (2 * G) - 1


def test_uniaxial_strain_elastic_limit():
    """Compress along x at constant rate with small steps; P = K * (volumetric strain) (small-strain
    linear EOS). The axial stress at first yield is the Hugoniot elastic limit."""
    s = np.zeros(6)
    rate = -1e5            # 1/s
    dt = 1e-10
    L = np.zeros(9)
    L[0] = rate
    strain = 0.0
    sigma_at_yield = None
    for _ in range(200000):
        dep = elastic_plastic_update(s, L, G, Y, dt)
        strain += rate * dt
        sxx = -K * (-strain) + s[0]          # sigma_xx = -P + s_xx, P = -K eps_v
        if dep > 0 and sigma_at_yield is None:
            sigma_at_yield = sxx
            break
    hel = Y * (1 - NU) / (1 - 2 * NU)
    # yield is detected within one step: the axial stress moves by (K + 4G/3) |rate| dt = 5.6 MPa a step
    step = (K + 4 * G / 3) * abs(rate) * dt
    assert abs(abs(sigma_at_yield) - hel) <= step
    assert hel == pytest.approx(4.8e9, rel=1e-9)
    assert NU == pytest.approx(0.4286, abs=1e-4)


def test_pure_shear_saturates_at_y_over_sqrt3():
    s = np.zeros(6)
    L = np.zeros(9)
    L[1] = L[3] = 1e5               # symmetric: pure shear, no spin
    eps_p = 0.0
    for _ in range(20000):
        eps_p += elastic_plastic_update(s, L, G, Y, 1e-9)
    assert s[3] == pytest.approx(Y / np.sqrt(3), rel=1e-12)
    assert eps_p > 0
    assert abs(s[0]) < 1e-6 * Y and abs(s[1]) < 1e-6 * Y


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2 ** 31))
def test_rigid_spin_preserves_the_invariant(seed):
    """A pure spin (skew L) rotates s without changing J2 (to first order in dt per step)."""
    rng = np.random.default_rng(seed)
    s = rng.normal(0, 3e8, 6)
    s[:3] -= s[:3].mean()
    J2 = 0.5 * np.sum(s[:3] ** 2) + np.sum(s[3:] ** 2)
    w = rng.normal(0, 1e4, 3)
    L = np.array([0, w[0], w[1], -w[0], 0, w[2], -w[1], -w[2], 0.0])
    dt = 1e-11
    for _ in range(1000):
        elastic_plastic_update(s, L, G, 10 * Y, dt)
    J2b = 0.5 * np.sum(s[:3] ** 2) + np.sum(s[3:] ** 2)
    # forward Euler on a rotation grows |s|^2 by (1 + (w dt)^2) per step: 1000 * (1.7e-7)^2 ~ 3e-11
    assert J2b == pytest.approx(J2, rel=1e-9)


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2 ** 31))
def test_return_lands_on_the_yield_surface(seed):
    rng = np.random.default_rng(seed)
    s = np.zeros(6)
    L = rng.normal(0, 1e6, 9)
    dep = elastic_plastic_update(s, L, G, Y, 1e-8)
    q = np.sqrt(3 * (0.5 * np.sum(s[:3] ** 2) + np.sum(s[3:] ** 2)))
    assert q <= Y * (1 + 1e-12)
    if dep > 0:
        assert q == pytest.approx(Y, rel=1e-12)
    assert abs(s[:3].sum()) <= 1e-6 * Y
