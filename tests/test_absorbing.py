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


@settings(max_examples=40, deadline=None)
@given(dx=st.floats(1e-8, 1e-5), kn=st.floats(1e12, 1e18), kt=st.floats(1e12, 1e18), rho=st.floats(1e3, 2e4),
       rows=st.integers(1, 8))
def test_springs_integrate_to_the_stiffness(dx, kn, kt, rho, rows):
    """Per column, sum rho kappa dx = K (the springs per unit area), normal and shear; nothing above
    the layer; with the dashpots' ramp."""
    from sphv.boundaries import spring_layer
    z = (np.arange(3 * rows) + 0.5) * dx
    x = np.c_[np.zeros_like(z), z]
    k = spring_layer(x, 0.0, dx, 1, kn, kt, rho, rows=rows)
    assert np.sum(rho * k[:, 1]) * dx == pytest.approx(kn, rel=1e-12)
    assert np.sum(rho * k[:, 0]) * dx == pytest.approx(kt, rel=1e-12)
    g = absorbing_layer(x, 0.0, dx, 1, 1.0, 1.0, rows=rows)
    assert np.allclose(k[:, 1] / kn * rho, g[:, 1], rtol=1e-12)      # the dashpots' ramp
    assert np.all(k[rows:] == 0)


@settings(max_examples=60, deadline=None)
@given(r=st.floats(0.0, 5e-5), depth=st.floats(1e-7, 2e-5), nu=st.floats(0.0, 0.49))
def test_normal_spring_is_boussinesq(r, depth, nu):
    """K_N is the ratio of the traction to the displacement that Boussinesq's point load makes on the
    plane ``depth`` below the surface, from the solution's Cartesian form (Johnson 1985, eq. 3.22:
    sigma_z = -3 P z^3 / (2 pi rho^5), u_z = P / (4 pi G) (z^2 / rho^3 + 2 (1 - nu) / rho))."""
    from sphv.boundaries import boussinesq_stiffness
    G, P = 8e10, 1.0
    z, rr = depth, np.hypot(r, depth)
    sigma_z = -3 * P * z ** 3 / (2 * np.pi * rr ** 5)
    u_z = P / (4 * np.pi * G) * (z ** 2 / rr ** 3 + 2 * (1 - nu) / rr)
    kn, kt = boussinesq_stiffness(r, depth, G, nu)
    assert kn == pytest.approx(-sigma_z / u_z, rel=1e-12)
    assert kt == pytest.approx(2 / 3 * G / rr, rel=1e-12) and kt > 0


def test_drop_on_a_viscous_spring_substrate(tmp_path):
    """A thin substrate on the viscous-spring bottom: the impact's waves leave, and the springs hold
    energy that is booked (the balance holds to the absorbing bottom's bound)."""
    base = {"geometry": "axisymmetric", "drop.particles_per_diameter": 8, "stop.max_time": "20 ns",
            "thermal_stage.enabled": False, "output.frame_every": "10 ns", "substrate.thickness": "4 um"}
    a = run_scene(load_scene(None, overrides={**base, "substrate.bottom": "viscous-spring"}), tmp_path / "a",
                  quiet=True, echo=lambda t: None)
    rad = a["energy_budget_J"]["radiated_J"]
    assert rad > 0.005 * a["impact_energy_J"]
    assert a["energy_error_max"] <= 1e-3
    assert a["energy_budget_J"]["spring_J"] > 0


def test_viscous_spring_in_2d_is_refused(tmp_path):
    from sphv.errors import InputError
    with pytest.raises(InputError, match="substrate.bottom"):
        load_scene(None, overrides={"geometry": "2d", "substrate.bottom": "viscous-spring"})


@pytest.mark.parametrize("geometry", ["axisymmetric", "2d", "quarter"])
def test_absorbing_sides_are_the_bottoms_dashpots_turned(geometry):
    """substrate.sides: absorbing puts the bottom's layer on each outer side face (the + faces only in
    a quarter and in (r, z), where the others are symmetry planes or the axis): along a line of
    particles into a face, away from the bottom and the other faces, sum gamma dx = c_p normal to it
    and c_s across, and nothing on the drop."""
    from sphv.boundaries import elastic_wave_speeds
    from sphv.scene import build, scene_eos
    sc = load_scene(None, overrides={"geometry": geometry, "drop.particles_per_diameter": 8,
                                     "substrate.sides": "absorbing", "substrate.thickness": "8 um"})
    p, _, _, (_, sub) = build(sc)
    cp, cs = elastic_wave_speeds(sub, scene_eos(sc))
    x, g, dx, dim = p.x[:p.n_real], p["absorb"][:p.n_real], sc.dx, sc.dim
    zs = np.unique(x[:, dim - 1])
    mid = np.abs(x[:, dim - 1] - zs[len(zs) // 3]) < 0.1 * dx   # one row at a third of the depth, above the bottom layer
    faces = [(0, 1)] if geometry != "2d" else [(0, 1), (0, -1)]
    for a, sign in faces:
        line = mid & (sign * x[:, a] > 0)
        for b in range(1, dim - 1):                          # and away from the other faces
            line &= np.abs(x[:, b] - np.min(np.abs(x[line, b]))) < 1e-12
        assert np.sum(g[line, a]) * dx == pytest.approx(cp, rel=1e-9)
        assert np.sum(g[line, dim - 1]) * dx == pytest.approx(cs, rel=1e-9)
    assert np.all(g[p.mat[:p.n_real] == 0] == 0)
    # nothing inside, off every face (the symmetry planes and the axis carry none) and above the bottom
    inner = np.all(np.abs(x[:, :dim - 1]) < 0.5 * sc.substrate.width - 5 * dx, axis=1)
    assert np.all(g[inner & (x[:, dim - 1] > -8e-6 + 5 * dx)] == 0)
