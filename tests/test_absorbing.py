"""The absorbing substrate bottom (substrate.bottom: absorbing): the layer's rates integrate to the
Lysmer-Kuhlemeyer dashpot's, the energy it carries out is booked, and a drop run with it keeps its
energy balance.  (Its reflection coefficient is verification case B1, in the quick set.)"""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.boundaries import absorbing_layer
from sphv.impact import run_scene
from sphv.scene import load_scene


@settings(max_examples=40, deadline=None)
@given(dx=st.floats(1e-8, 1e-5), cp=st.floats(100, 1e4), cs=st.floats(50, 5e3), rows=st.integers(1, 8),
       ramp=st.floats(0, 3))
def test_layer_integrates_to_the_dashpot(dx, cp, cs, rows, ramp):
    """Per column, sum gamma dx = c (the dashpot's rho c per unit area, as a drag on rho dx per row),
    normal and shear; nothing above the layer."""
    z = (np.arange(3 * rows) + 0.5) * dx             # a bottom at z = 0: no cancellation in (z - bottom) / dx
    x = np.c_[np.zeros_like(z), z]
    g = absorbing_layer(x, 0.0, dx, 1, cp, cs, rows=rows, ramp=ramp)
    assert np.sum(g[:, 1]) * dx == pytest.approx(cp, rel=1e-12)
    assert np.sum(g[:, 0]) * dx == pytest.approx(cs, rel=1e-12)
    assert np.all(g[rows:] == 0) and np.all(g[:rows, :2] > 0)


def test_drop_on_an_absorbing_substrate(tmp_path):
    base = {"geometry": "axisymmetric", "drop.particles_per_diameter": 8, "stop.max_time": "20 ns",
            "thermal_stage.enabled": False, "output.frame_every": "10 ns"}
    a = run_scene(load_scene(None, overrides={**base, "substrate.bottom": "absorbing"}), tmp_path / "a", quiet=True,
                  echo=lambda t: None)
    f = run_scene(load_scene(None, overrides=base), tmp_path / "f", quiet=True, echo=lambda t: None)
    rad = a["energy_budget_J"]["radiated_J"]
    assert rad > 0.005 * a["impact_energy_J"]                # the impact's waves leave through the bottom
    assert "radiated_J" not in f["energy_budget_J"]
    assert a["energy_error_max"] <= 1e-3                      # booked: the balance holds (the seed's bound is 4e-2)
