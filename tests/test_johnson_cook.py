"""The Johnson-Cook constitutive kind (`physics.constitutive: johnson-cook`): its flow stress against
the formula of Johnson & Cook (1983) evaluated independently here (docs/references.md §5e: Armco iron
A = 175 MPa, B = 380 MPa, n = 0.32, C = 0.060, m = 0.55), the radial return landing on it, a
material point in pure shear following the hardening curve, and, with hardening, rate and softening
all off, the seed's perfectly plastic J2 to the last bit on a drop run."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.mechanics.kinds import JohnsonCook
from sphv.mechanics.solid import plastic_return

A, B, N, C, M = 175e6, 380e6, 0.32, 0.060, 0.55      # Armco iron (Johnson & Cook 1983; docs/references.md §5e)
T0, TM, RATE0, G = 300.0, 1811.0, 1.0, 82e9


class _Mat:
    yield_stress, jc_hardening, jc_hardening_exponent, jc_rate, jc_softening = A, B, N, C, M
    jc_reference_strain_rate, jc_reference_temperature, melting_temperature, shear_modulus = RATE0, T0, TM, G


class _Plain:
    yield_stress, melting_temperature, shear_modulus = 1.2e9, 1280.0, 70e9


class _P(dict):
    """The particle fields the flow stress reads (mat, eps_p, L, T)."""

    def __init__(self, n, **f):
        super().__init__(f)
        self.mat = f.pop("mat", np.zeros(n, np.int32))


def _jc(materials, **kw):
    jc = JohnsonCook(**kw)
    jc.setup(materials)
    return jc


def _reference(eps, rate, T):
    """The formula as published, written out here; clipped where Johnson and Cook's form leaves its
    range: no rate factor below the reference rate, T* in [0, 1]."""
    ts = np.clip((T - T0) / (TM - T0), 0.0, 1.0)
    fr = np.where(rate > RATE0, 1.0 + C * np.log(np.maximum(rate, RATE0) / RATE0), 1.0)
    return (A + B * eps ** N) * fr * (1.0 - ts ** M)


def _shear_L(gdot):
    """Velocity gradient of pure shear (no spin) with engineering rate gdot: D_xy = gdot / 2, the
    equivalent strain rate sqrt(2/3 D':D') = gdot / sqrt(3)."""
    L = np.zeros(9)
    L[1] = L[3] = 0.5 * gdot
    return L


@settings(max_examples=80, deadline=None)
@given(eps=st.floats(0.0, 3.0), lograte=st.floats(-2.0, 9.0), T=st.floats(200.0, 2000.0))
def test_flow_stress_is_johnson_cook(eps, lograte, T):
    gdot = np.sqrt(3.0) * 10.0 ** lograte
    p = _P(1, eps_p=np.array([eps]), L=_shear_L(gdot)[None, :], T=np.array([T]))
    y = _jc([_Mat()]).yield_stress(p, None, 1)[0]
    ref = _reference(eps, 10.0 ** lograte, T)
    assert y == pytest.approx(ref, rel=1e-12, abs=1e-6)


def test_switches_and_defaults():
    """hardening / rate / softening off remove their factors; a material without Johnson-Cook data is
    perfectly plastic at its yield stress unless default_softening gives it an m."""
    p = _P(1, eps_p=np.array([0.5]), L=_shear_L(np.sqrt(3) * 1e6)[None, :], T=np.array([0.5 * (T0 + TM)]))
    assert _jc([_Mat()], hardening=False, rate=False, softening=False).yield_stress(p, None, 1)[0] == A
    assert _jc([_Mat()], rate=False, softening=False).yield_stress(p, None, 1)[0] == pytest.approx(A + B * 0.5 ** N)
    assert _jc([_Mat()], hardening=False, softening=False).yield_stress(p, None, 1)[0] == \
        pytest.approx(A * (1 + C * np.log(1e6)))
    p["T"] = np.array([0.5 * (300.0 + 1280.0)])
    assert _jc([_Plain()]).yield_stress(p, None, 1)[0] == 1.2e9
    assert _jc([_Plain()], default_softening=1.0).yield_stress(p, None, 1)[0] == pytest.approx(0.6e9)
    p["T"] = np.array([1400.0])                      # above the melting point: no strength
    assert _jc([_Plain()], default_softening=1.0).yield_stress(p, None, 1)[0] == 0.0


def test_pure_shear_follows_the_hardening_curve():
    """A material point sheared at 1e5 /s (elastic predictor 2 G D' dt, then the return to the
    Johnson-Cook surface each step, as the mechanics does): once yielding, sqrt(3 J2) equals the flow
    stress at the start-of-step plastic strain to round-off, and the plastic strain is the
    equivalent strain less the elastic part sigma / (3 G), within one step's increment."""
    gdot, dt, T = 1e5, 1e-9, 600.0
    L = _shear_L(gdot)
    jc = _jc([_Mat()])
    S = np.zeros((1, 6))
    eps = np.zeros(1)
    p = _P(1, eps_p=eps, L=L[None, :], T=np.array([T]))
    phase = np.zeros(1, np.int8)
    yielded = 0
    for k in range(20000):
        S[0, 3] += dt * 2 * G * 0.5 * gdot            # the elastic predictor of pure shear
        y = jc.yield_stress(p, None, 1)
        before = eps[0]
        plastic_return(S, p.mat, phase, np.array([G]), y, 1, False, eps)
        if eps[0] > before:
            yielded += 1
            q = np.sqrt(3.0) * abs(S[0, 3])
            assert q == pytest.approx(y[0], rel=1e-12)
            assert y[0] == pytest.approx(_reference(before, gdot / np.sqrt(3), T), rel=1e-12)
    assert yielded > 15000
    eq = gdot / np.sqrt(3) * 20000 * dt                # the equivalent strain
    sigma = np.sqrt(3.0) * abs(S[0, 3])
    assert eps[0] == pytest.approx(eq - sigma / (3 * G), abs=2 * gdot / np.sqrt(3) * dt)
    assert sigma == pytest.approx(_reference(eps[0], gdot / np.sqrt(3), T), rel=1e-4)


def test_plain_johnson_cook_is_the_seed_solid_bit_for_bit(tmp_path):
    """Johnson-Cook with its three factors off is J2 at Y0: a drop run gives the same bits."""
    from sphv.impact import run_scene
    from sphv.scene import load_scene
    base = {"geometry": "axisymmetric", "drop.particles_per_diameter": 8, "stop.max_time": "6 ns",
            "thermal_stage.enabled": False, "output.frame_every": "10 ns"}
    a = run_scene(load_scene(None, overrides=base), tmp_path / "a", quiet=True, echo=lambda t: None)
    jc = dict(base, **{"physics.constitutive": {"model": "johnson-cook", "hardening": False, "rate": False,
                                                "softening": False}})
    b = run_scene(load_scene(None, overrides=jc), tmp_path / "b", quiet=True, echo=lambda t: None)
    for k in ("spread_factor_max", "energy_error_max", "impact_steps"):
        assert a[k] == b[k], k
    assert a["energy_budget_J"]["plastic_J"] == b["energy_budget_J"]["plastic_J"] > 0
    # and the softening is felt: with m = 1 for both materials the hot splat's plastic work changes
    soft = dict(base, **{"physics.constitutive": {"model": "johnson-cook", "default_softening": 1.0}})
    c = run_scene(load_scene(None, overrides=soft), tmp_path / "c", quiet=True, echo=lambda t: None)
    assert c["energy_budget_J"]["plastic_J"] != a["energy_budget_J"]["plastic_J"]
