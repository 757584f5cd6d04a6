"""The run-time guards (sphv.guards), each tripped by a fault injected into a small drop run: the run
stops with one GuardTripped naming the guard, step, time, particle, field and value, and the
offending particle and its neighbours are written (NumPy and ParaView files) beside the run."""
import meshio
import numpy as np
import pytest

from sphv.guards import GuardTripped, Guards
from sphv.scene import build, load_scene
from sphv.solver import Solver


def _solver(tmp_path, **guards):
    sc = load_scene(None, overrides={"geometry": "2d", "drop.particles_per_diameter": 8})
    p, modules, kw, _ = build(sc)
    return Solver(p, modules, guards=Guards(dump_dir=tmp_path, **guards), **kw)


def _trip(s, t_end=1e-9):
    with pytest.raises(GuardTripped) as e:
        s.run(t_end, check_every=1)
    return e.value


def _dump_has(err, particle):
    d = np.load(err.dump)
    assert d["rows"][0] == particle and str(d["guard"]) == err.guard
    assert len(d["rows"]) > 5                          # its neighbours came with it
    m = meshio.read(str(err.dump).replace(".npz", ".vtu"))
    assert m.point_data["offender"].sum() == 1 and len(m.points) == len(d["rows"])


def test_density_guard(tmp_path):
    s = _solver(tmp_path)
    i = int(np.flatnonzero(s.p.real("mat") == 0)[3])
    s.p.fields["rho"][i] *= 0.1
    err = _trip(s)
    assert err.guard == "density" and err.particle == i and err.field == "rho"
    assert "outside [0.2, 5]" in str(err) and "step" in str(err) and "particle" in str(err)
    _dump_has(err, i)


def test_finite_guard(tmp_path):
    s = _solver(tmp_path)
    i = int(np.flatnonzero(s.p.real("mat") == 1)[7])
    s.p.fields["e"][i] = np.nan
    with pytest.raises(GuardTripped) as e:            # as before a checkpoint is written
        s._check_finite()
    err = e.value
    assert err.guard == "finite" and err.particle == i and err.field == "e"
    _dump_has(err, i)
    err = _trip(s)                                    # within a run the NaN has spread in one step
    assert err.guard == "finite" and "1 particle" not in str(err)


def test_time_step_collapse_guard(tmp_path):
    s = _solver(tmp_path)
    s.run(2e-11)                                      # a few steps: the first step is known
    i = int(np.flatnonzero(s.p.real("mat") == 0)[0])
    s.p.fields["v"][i, 1] = -1e7                       # a particle flung at 10^4 km/s
    err = _trip(s, 1e-9)
    assert err.guard == "time_step" and "collapsed" in str(err) and err.value < 1e-3 * s.guards.dt0


def test_domain_guard(tmp_path):
    s = _solver(tmp_path, box=(np.array([-1e-4, -1e-4]), np.array([1e-4, 1e-4])), box_name="the test box")
    i = int(np.flatnonzero(s.p.real("mat") == 0)[2])
    s.p.fields["x"][i, 0] = 5e-4
    err = _trip(s)
    assert err.guard == "domain" and err.particle == i and "the test box" in str(err)


def test_neighbour_guard(tmp_path):
    s = _solver(tmp_path, neighbour_factor=3.0)      # this small scene has 244 particles
    k = 4 * int(s.guards.median_neighbours)           # this many particles collapse onto one spot
    rows = np.arange(k)
    s.p.fields["x"][rows] = s.p.fields["x"][0] + 1e-3 * s.h * np.random.default_rng(0).random((k, 3)) * np.r_[1, 1, 0]
    with pytest.raises(GuardTripped) as e:
        s.rebuild()
    assert e.value.guard == "neighbours" and e.value.particle in rows and e.value.value >= k - 1


def test_untouched_run_trips_nothing(tmp_path):
    """The bounds are physical: a normal impact stage never meets them (and writes no dump)."""
    s = _solver(tmp_path)
    s.run(3e-9, check_every=1)
    assert not list(tmp_path.glob("guard_*"))
    assert s.guards.dt0 is not None and s.guards.median_neighbours > 10
