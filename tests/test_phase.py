"""Phase models: the energy-temperature map is monotone, continuous and invertible; the liquid
fraction stays in [0, 1] and agrees with the phase label; heating/cooling sequences conserve energy."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.materials import material_from_dict
from sphv.particles import make_particles
from sphv.phase import LIQUID, MUSHY, SOLID, Apparent, Enthalpy
from sphv.solver import thermal_solver

STEEL = material_from_dict({"name": "36NHTU", "density": "7870 kg/m^3", "heat_capacity": "560 J/(kg*K)",
                            "heat_capacity_liquid": "700 J/(kg*K)", "conductivity": "28 W/(m*K)",
                            "conductivity_liquid": "20 W/(m*K)", "melting_temperature": "1280 K",
                            "latent_heat": "84 J/g"})
IRON = material_from_dict({"name": "iron", "density": "7870 kg/m^3", "heat_capacity": "447 J/(kg*K)",
                           "conductivity": "80.2 W/(m*K)"})        # no melting temperature: never melts
MODELS = {"enthalpy": lambda: Enthalpy([STEEL, IRON]), "apparent": lambda: Apparent([STEEL, IRON], dT=6.0)}


@pytest.mark.parametrize("name", sorted(MODELS))
@pytest.mark.parametrize("mat", [0, 1])
def test_map_is_monotone_continuous_and_bounded(name, mat):
    model = MODELS[name]()
    e = np.linspace(0.0, 1.5e6, 200001)
    T, f, k, c, ph = model.temperature_of(e, mat)
    assert np.all(np.diff(T) >= 0)                      # monotone (non-decreasing: plateau at T_m)
    # continuous (Lipschitz): T moves by at most de / c_min between neighbouring energies, no jump
    assert np.max(np.abs(np.diff(T))) <= (e[1] - e[0]) / 447.0 * (1 + 1e-9)
    assert np.all((f >= 0) & (f <= 1)) and np.all(np.diff(f) >= 0)
    assert np.all((ph == SOLID) == (f == 0)) and np.all((ph == LIQUID) == (f == 1))
    assert np.all((ph == MUSHY) == ((f > 0) & (f < 1)))
    if mat == 1:
        assert np.all(f == 0)


@settings(max_examples=200, deadline=None)
@given(name=st.sampled_from(sorted(MODELS)), T=st.floats(100.0, 3000.0), liquid=st.floats(0.0, 1.0))
def test_energy_temperature_round_trip(name, T, liquid):
    """e(T) then T(e) gives T back; at T_m the liquid fraction given is recovered."""
    model = MODELS[name]()
    x = np.zeros((1, 1))
    p = make_particles(x, 1e-18, [STEEL, IRON], 0, T, 1)
    model.energy(p, liquid)
    T2, f2, _, _, _ = model.temperature_of(p.e, 0)
    assert T2[0] == pytest.approx(T, rel=1e-12, abs=1e-9)
    p.T[:] = 1280.0
    model.energy(p, liquid)
    T3, f3, _, _, _ = model.temperature_of(p.e, 0)
    expected = 1280.0 if name == "enthalpy" else 1280.0 - 3.0 + 6.0 * liquid   # apparent: inside [T_m -+ dT/2]
    assert T3[0] == pytest.approx(expected, abs=1e-9)
    assert f3[0] == pytest.approx(liquid, abs=1e-12)


@settings(max_examples=25, deadline=None)
@given(name=st.sampled_from(sorted(MODELS)), seed=st.integers(0, 2 ** 31), n=st.integers(5, 60))
def test_heating_and_cooling_conserve_energy(name, seed, n):
    """Random temperatures around T_m in an insulated two-material body: through many steps of
    melting and freezing the total energy changes only by round-off, and f stays in [0, 1]."""
    rng = np.random.default_rng(seed)
    x = rng.random((n, 2)) * 1e-5
    dx = 1e-5 / np.sqrt(n)
    mat = rng.integers(0, 2, n)
    T = rng.uniform(1200.0, 1400.0, n)
    p = make_particles(x, dx * dx, [STEEL, IRON], mat, T, 2)
    p["f"] = rng.random(n)
    kw = {} if name == "enthalpy" else {"phase_options": {"dT": 6.0}}
    s = thermal_solver(p, h=1.3 * dx, phase=name, **kw)
    e0 = s.energy()
    s.run(30 * s.stable_dt())
    assert abs(s.energy() - e0) <= 1e-12 * e0
    f = s.p.real("f")
    assert np.all((f >= 0) & (f <= 1))
    ph = s.p.real("phase")
    assert np.all((ph == SOLID) == (f == 0)) and np.all((ph == LIQUID) == (f == 1))


def test_melting_point_needs_latent_heat():
    from sphv.errors import InputError
    bad = material_from_dict({"name": "x", "density": "1 kg/m^3", "heat_capacity": "1 J/(kg*K)",
                              "conductivity": "1 W/(m*K)", "melting_temperature": "1000 K"})
    with pytest.raises(InputError, match="latent_heat"):
        Enthalpy([bad])
