"""Equations of state against independent relations: the seed's E and G give K = 466.7 GPa
(docs/references.md §0); the Mie-Gruneisen EOS reproduces the Rankine-Hugoniot shock pressure
rho0 U_s u_p with U_s = c0 + s u_p (docs/references.md §6: 1.83 GPa at u_p = 50 m/s for SS 304); the
sound speed is the isentropic derivative dP/drho at de = P drho / rho^2."""
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.errors import InputError
from sphv.materials import load_material, material_from_dict
from sphv.registry import REGISTRY

ROOT = Path(__file__).resolve().parents[1]
STEEL = load_material(ROOT / "materials" / "36NHTU.yaml")


def test_linear_bulk_modulus_from_seed_E_and_G():
    lin = REGISTRY.get("eos", "linear")()
    c = lin.constants(STEEL)
    assert c[2] == pytest.approx(466.67e9, rel=1e-4)
    assert lin.sound_speed(STEEL, STEEL.density) == pytest.approx(7700.4, rel=1e-4)   # docs/references.md §0: ~7700 m/s


@pytest.mark.parametrize("V,p_ref", [(100.0, 1.83e9), (150.0, 2.77e9), (200.0, 3.73e9), (2000.0, 47.8e9)])
def test_mie_gruneisen_on_the_hugoniot(V, p_ref):
    """Symmetric steel-on-steel impact: u_p = V/2; P_H = rho0 (c0 + s u_p) u_p (docs/references.md §6 table)."""
    mg = REGISTRY.get("eos", "mie-gruneisen")()
    rho0, c0, s = STEEL.density, STEEL.sound_speed, STEEL.hugoniot_slope
    up = V / 2
    Us = c0 + s * up
    eta = up / Us                          # 1 - rho0/rho from mass conservation across the shock
    rho = rho0 / (1 - eta)
    pH = rho0 * Us * up
    eH = pH * eta / (2 * rho0)             # Hugoniot energy jump (1/2) P (V0 - V)
    assert mg.pressure(STEEL, rho, eH) == pytest.approx(pH, rel=1e-12)
    assert pH == pytest.approx(p_ref, rel=6e-3)     # the table's three significant digits


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(["linear", "tait", "mie-gruneisen"]), comp=st.floats(-0.05, 0.3),
       de=st.floats(0.0, 2e5))
def test_sound_speed_is_the_isentropic_derivative(name, comp, de):
    eos = REGISTRY.get("eos", name)()
    rho = STEEL.density * (1 + comp)
    p = float(eos.pressure(STEEL, rho, de))
    h = 1e-6 * rho
    # along an isentrope de changes by P drho / rho^2
    pp = float(eos.pressure(STEEL, rho + h, de + p * h / rho ** 2))
    pm = float(eos.pressure(STEEL, rho - h, de - p * h / rho ** 2))
    c2 = (pp - pm) / (2 * h)
    c = float(eos.sound_speed(STEEL, rho, de))
    if c2 > 0.01 * STEEL.sound_speed ** 2:          # the sound speed has a floor for deep tension
        assert c * c == pytest.approx(c2, rel=1e-5)
    assert np.isfinite(p) and c > 0


def test_zero_pressure_at_the_reference_state():
    for name in ("linear", "tait", "mie-gruneisen"):
        eos = REGISTRY.get("eos", name)()
        assert abs(float(eos.pressure(STEEL, STEEL.density, 0.0))) < 1e-3


def test_missing_eos_parameter_is_named():
    m = material_from_dict({"name": "x", "density": "7870 kg/m^3", "heat_capacity": "1 J/(kg*K)",
                            "conductivity": "1 W/(m*K)"})
    with pytest.raises(InputError, match="sound_speed"):
        REGISTRY.get("eos", "mie-gruneisen")().constants(m)
    with pytest.raises(InputError, match="youngs_modulus"):
        REGISTRY.get("eos", "linear")().constants(m)
