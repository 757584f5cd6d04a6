"""The clamped substrate far from the impact (scene keys substrate.mechanical_depth / _radius):
the clamped particles with only clamped neighbours skip the momentum sweep (sphv.mechanics.solid,
dormant_rows), which must change nothing: the run is bit for bit the one that sweeps them."""
import numpy as np
import pytest

import sphv.mechanics.solid as solid
from sphv.errors import InputError
from sphv.mechanics.momentum import dormant_rows
from sphv.scene import build, load_scene
from sphv.solver import Solver


def _run(geometry, physics, skip, monkeypatch, steps=25):
    if not skip:       # every real particle swept, as before the dormant rows existed
        monkeypatch.setattr(solid, "dormant_rows", lambda fixed, nr, off, nbr: (np.arange(nr), np.zeros(0, np.int64)))
    else:
        monkeypatch.setattr(solid, "dormant_rows", dormant_rows)
    ov = {"geometry": geometry, "drop.particles_per_diameter": 8 if geometry == "quarter" else 12,
          "substrate.width": "20 um", "substrate.thickness": "4 um",
          "substrate.mechanical_depth": "1.5 um", "substrate.mechanical_radius": "6 um", **physics}
    p, mods, kw, _ = build(load_scene(None, overrides=ov))
    sub = p.mat == 1           # a temperature gradient across the substrate: the dormant rows conduct
    p["T"][sub] = 300.0 + 2e7 * np.abs(p.x[sub, 0])
    s = Solver(p, mods, **kw)
    dt = 0.5 * s.stable_dt()
    for _ in range(steps):
        s.step(dt)
    return s


# the dormant rows run in the gather sweep (the half-pair sweep, the default, refuses a dormant zone), so the
# reference sweeps every row with gather too
@pytest.mark.parametrize("geometry,physics", [
    ("quarter", {"physics.mechanics.pair_loop": "gather"}),
    ("axisymmetric", {"physics.dissipation": "riemann", "physics.mechanics.pair_loop": "gather"}),
    ("2d", {"physics.mechanics": {"xsph": 0.3, "pair_loop": "gather"}})])
def test_dormant_rows_change_nothing(geometry, physics, monkeypatch):
    ref = _run(geometry, physics, False, monkeypatch)
    got = _run(geometry, physics, True, monkeypatch)
    assert got.modules[0].dormant > 0.2 * got.p.n_real, "the zone should leave many particles dormant"
    assert ref.modules[0].dormant == 0
    for f in ("x", "v", "e", "rho", "S", "T"):
        assert np.array_equal(ref.p.real(f), got.p.real(f)), f
    assert ref.energy_error() == got.energy_error()


def test_the_clamped_zone_is_at_rest_and_conducts(monkeypatch):
    s = _run("2d", {}, True, monkeypatch)
    mech = s.modules[0]
    d = mech._dormant
    assert d is not None and d.size
    assert np.all(s.p.real("v")[s.p.real("fixed").astype(bool)] == 0.0)
    assert np.count_nonzero(s.p["dedt"][d]) > 0.5 * d.size
    assert np.all(s.p["dvdt"][d] == 0.0) and np.all(s.p["L"][d] == 0.0)


@pytest.mark.parametrize("key,value", [("substrate.mechanical_depth", "-1 um"), ("substrate.mechanical_radius", "0 um"),
                                       ("substrate.mechanical_depth", "3 K")])
def test_bad_zone_is_refused(key, value):
    with pytest.raises(InputError) as e:
        load_scene(None, overrides={key: value})
    assert key in str(e.value)


# --- the absorbing interface: below it the substrate is thermal only (substrate.mechanical_interface) -----------

def _interface_solver(geometry, physics=None, drop_it=False):
    """The drop on a substrate whose iron below 1.5 um is thermal only; ``drop_it``: the same scene with that
    iron removed (the reference of the mechanical part's sums)."""
    ov = {"geometry": geometry, "drop.particles_per_diameter": 8 if geometry == "quarter" else 12,
          "substrate.width": "20 um", "substrate.thickness": "4 um", "substrate.bottom": "free",
          "substrate.mechanical_depth": "1.5 um", "substrate.mechanical_interface": "absorbing",
          "physics.surface_tension": None, **(physics or {})}
    p, mods, kw, _ = build(load_scene(None, overrides=ov))
    sub = p.mat == 1
    p["T"][sub] = 300.0 + 2e8 * np.abs(p.x[sub, p.dim - 1])     # a vertical gradient: heat flows across
    if drop_it:
        from sphv.particles import Particles
        keep = ~p["thermal_only"]
        p = Particles(p.dim, {k: v[keep] for k, v in p.fields.items() if k != "thermal_only"}, int(keep.sum()), None,
                      list(p.materials))
    return Solver(p, mods, **kw)


@pytest.mark.parametrize("geometry,physics", [("2d", None), ("axisymmetric", {"physics.dissipation": "riemann"}),
                                              ("quarter", None)])
def test_the_mechanics_leaves_the_thermal_only_substrate_out(geometry, physics):
    """The mechanical particles' accelerations and velocity gradients are those of the scene without the
    thermal-only iron (to round-off: the same pair terms in another order); the thermal-only particles
    get no mechanical rate and keep conducting; the pairwise conduction across the interface conserves
    energy to round-off; the dashpots sit on the 4 rows above the interface."""
    s = _interface_solver(geometry, physics)
    r = _interface_solver(geometry, physics, drop_it=True)
    p, q = s.p, r.p
    to = p.real("thermal_only").astype(bool)
    assert to.sum() > 0.2 * p.n_real
    assert s.modules[0].dormant >= to.sum()
    mech = ~to
    for f, scale in (("dvdt", np.abs(q.real("dvdt")).max()), ("L", np.abs(q.real("L")).max())):
        assert np.abs(p.real(f)[mech] - q.real(f)).max() <= 1e-12 * scale, f
    assert np.all(p.real("dvdt")[to] == 0.0) and np.all(p.real("L")[to] == 0.0)
    assert np.count_nonzero(p.real("dedt")[to]) > 0.5 * to.sum()
    m, de = p.real("m"), p.real("dedt")
    assert abs(np.sum(m * de)) <= 1e-12 * np.sum(m * np.abs(de))
    z = p.real("x")[:, p.dim - 1]
    layer = p.real("absorb")[:, p.dim - 1] > 0
    dx = 8e-6 / (8 if geometry == "quarter" else 12)
    assert layer.any() and np.all(layer <= ((z >= -1.5e-6) & (z < -1.5e-6 + 4.01 * dx)))


def test_an_absorbing_interface_needs_a_depth():
    with pytest.raises(InputError) as e:
        load_scene(None, overrides={"substrate.mechanical_interface": "absorbing"})
    assert e.value.key == "substrate.mechanical_interface"


@pytest.mark.parametrize("option", [{"physics.mechanics.gradient": "corrected"}, {"physics.mechanics.density": "summation"}])
def test_options_that_would_count_the_thermal_only_iron_are_refused(option):
    """The corrected gradient's moment matrices and the summation density sum over every neighbour, the
    thermal-only ones too, which the momentum sums leave out: such a scene is refused, naming the key."""
    with pytest.raises(InputError) as e:
        _interface_solver("2d", option)
    assert e.value.key == "substrate.mechanical_interface"


@pytest.mark.parametrize("geometry", ["2d", "axisymmetric"])
def test_surface_tension_over_a_thermal_only_substrate_is_the_clamped_interfaces(geometry):
    """A surface tension counts the thermal-only iron as matter (its concentration sums every particle, as
    over any solid) and acts on the melt only: with the melt pressed into the substrate, through the
    interface, its forces are those of the same scene with a clamped interface, bit for bit, while the
    momentum sums differ there (they see a free surface at the interface)."""
    st = {"physics.surface_tension": "balanced_csf"}
    out = []
    for interface in ("absorbing", "clamped"):
        s = _interface_solver(geometry, {**st, "substrate.mechanical_interface": interface})
        p = s.p
        # molten drop steel in place of the substrate between 0.5 and 2.5 um deep, across the interface at 1.5 um
        # (the iron's file gives no sigma)
        z = p.x[:, p.dim - 1]
        hot = (p.mat == 1) & (z < -0.5e-6) & (z > -2.5e-6)
        p.mat[hot] = 0
        p["T"][hot] = 1600.0
        s.phase.energy(p, np.where(hot, 1.0, p["f"]))
        s.evaluate(p)
        out.append((p.real("a_st").copy(), p.real("dvdt").copy(), hot[:p.n_real]))
    (a_abs, dv_abs, hot), (a_cl, dv_cl, _) = out
    assert np.count_nonzero(np.abs(a_abs).sum(axis=1)[hot]) > 10         # the melt there feels a force
    assert np.array_equal(a_abs, a_cl)
    assert not np.allclose(dv_abs[hot], dv_cl[hot])                      # while the momentum sums see the interface
