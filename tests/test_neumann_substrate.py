"""The three-region Neumann solution (melt freezing on a conducting substrate) that S5 compares with:
checked here against its own defining equations by finite differences, not against SPH.  A wrong sign
or factor in lambda's equation or the contact temperature fails one of them."""
import numpy as np
import pytest

from verification.neumann import Neumann, NeumannOnSubstrate, Phase

STEEL = Phase(28.0, 7870.0, 560.0)
IRON = Phase(80.2, 7870.0, 447.0)
LIQ = Phase(12.0, 7000.0, 672.0)          # unequal liquid properties, to exercise nu != 1
L, TM = 84e3, 1280.0


@pytest.mark.parametrize("liquid", [STEEL, LIQ])
def test_fields_satisfy_the_heat_equation_and_the_interface_conditions(liquid):
    p = NeumannOnSubstrate(STEEL, liquid, IRON, L, TM, 1380.0, 300.0)
    t, s = 1e-7, p.front(1e-7)
    assert 300.0 < p.T_i < TM
    # heat equation in each region: dT/dt = alpha d2T/dx2 (central differences)
    for x, ph in ((-0.7 * s, IRON), (0.5 * s, STEEL), (2.0 * s, liquid)):
        dx, dt = 1e-4 * s, 1e-6 * t
        Tt = (p.temperature(x, t + dt) - p.temperature(x, t - dt)) / (2 * dt)
        Txx = (p.temperature(x + dx, t) - 2 * p.temperature(x, t) + p.temperature(x - dx, t)) / dx ** 2
        assert Tt == pytest.approx(ph.alpha * Txx, rel=1e-4)
    eps = 1e-7 * s
    # continuity at the contact and the front, and the melting temperature at the front
    assert p.temperature(-eps, t) == pytest.approx(p.T_i, abs=1e-3)
    assert p.temperature(eps, t) == pytest.approx(p.T_i, abs=1e-3)
    assert p.temperature(s - eps, t) == pytest.approx(TM, abs=1e-3)
    assert p.temperature(s + eps, t) == pytest.approx(TM, abs=1e-3)

    def grad(x):
        d = 1e-7 * s
        return (p.temperature(x + d, t) - p.temperature(x - d, t)) / (2 * d)
    off = 1e-5 * s
    # flux continuity at the contact: k_b T_x(0-) = k_s T_x(0+)
    assert IRON.k * grad(-off) == pytest.approx(STEEL.k * grad(off), rel=1e-4)
    # Stefan condition at the front: rho L ds/dt = k_s T_x(s-) - k_l T_x(s+)
    dsdt = (p.front(t * (1 + 1e-6)) - p.front(t * (1 - 1e-6))) / (2e-6 * t)
    assert STEEL.rho * L * dsdt == pytest.approx(STEEL.k * grad(s - off) - liquid.k * grad(s + off), rel=1e-4)


def test_a_perfectly_conducting_substrate_is_the_wall_problem():
    """As the substrate's effusivity grows, the contact holds it at its own temperature: the solution
    tends to the two-phase wall problem (Neumann.two_phase with T_w = T_b)."""
    big = Phase(80.2e10, 7870.0, 447.0)         # effusivity x 1e5: T_i - T_b ~ 3e-3 K
    p = NeumannOnSubstrate(STEEL, STEEL, big, L, TM, 1380.0, 1000.0)
    wall = Neumann.two_phase(STEEL, STEEL, L, 1000.0, TM, 1380.0)
    assert p.T_i == pytest.approx(1000.0, abs=1e-2)
    assert p.lam == pytest.approx(wall.lam, rel=1e-5)
