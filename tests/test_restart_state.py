"""An exact restart, plug-in by plug-in: a solver rebuilt from ``Solver.state()`` must hold what the
running one holds, not just its fields.  Every attribute of every module and of its sub-plug-ins (the
surface tension, the dissipation, the regularisation, the fused conduction) is compared after the
restart, and the next steps must agree bit for bit.  A module that keeps a value it derived from the
state at allocation (a lattice spacing, a cached time-step bound) and leaves it out of its ``state()``
fails here, whichever plug-in it is (test_run's restart cases only see the plug-ins they name)."""
import numbers
from pathlib import Path

import numpy as np
import pytest

from sphv.output import load_checkpoint, save_checkpoint
from sphv.particles import Particles
from sphv.scene import build, load_scene
from sphv.solver import Solver

MAT = str(Path(__file__).resolve().parents[1] / "materials" / "36NHTU.yaml")

CASES = {
    "seed": {},
    "balanced_csf": {"physics.surface_tension": "balanced_csf"},
    # the default (half_force_depth) reads the concentration as 'surface' does and carries its reading depth
    # besides; the particle reading does neither
    "balanced_csf_particle": {"physics.surface_tension": {"model": "balanced_csf", "curvature_at": "particle"}},
    "csf": {"physics.surface_tension": "csf"},
    "pairwise_st": {"physics.surface_tension": "pairwise"},
    "riemann_shifting": {"physics.dissipation": "riemann", "physics.regularisation": "shifting"},
    "rz_balanced_csf": {"geometry": "axisymmetric", "physics.surface_tension": "balanced_csf"},
    "quarter_balanced_csf": {"geometry": "quarter", "physics.surface_tension": "balanced_csf"},
    "seed_conduction": {"physics.thermal": "seed"},
    "half_pair": {"physics.mechanics.pair_loop": "half"},
}


def _scene(over):
    o = {"drop.particles_per_diameter": 8, "geometry": "2d", "physics.surface_tension": None}
    o.update(over)
    return load_scene(None, material=MAT, overrides=o)


def _restarted(sc, solver, tmp_path):
    # through the checkpoint file, as a resumed run reads it (module state as JSON, fields as npz)
    save_checkpoint(tmp_path / "c.npz", solver.state(), {})
    st, _ = load_checkpoint(tmp_path / "c.npz")
    _, modules, kw, mats = build(sc)
    p = Particles(sc.dim, st["fields"], len(st["fields"]["x"]), None, list(mats))
    return Solver(p, modules, restart=st, **kw)


def _differences(a, b, path, out, seen):
    """Paths at which two module trees differ: arrays and numbers exactly, objects attribute by attribute."""
    if id(a) in seen:
        return out
    seen.add(id(a))
    if isinstance(a, np.ndarray):
        if not (isinstance(b, np.ndarray) and a.shape == b.shape and np.array_equal(a, b, equal_nan=True)):
            out.append(path)
    elif isinstance(a, (numbers.Number, str, bytes, type(None))):
        if not (a == b or (a != a and b != b)):
            out.append(f"{path}: {a!r} != {b!r}")
    elif isinstance(a, (list, tuple)):
        if not isinstance(b, (list, tuple)) or len(a) != len(b):
            out.append(path)
        else:
            for i, (x, y) in enumerate(zip(a, b)):
                _differences(x, y, f"{path}[{i}]", out, seen)
    elif isinstance(a, dict):
        if set(a) != set(b):
            out.append(f"{path}: keys")
        for k in a:
            if k in b:
                _differences(a[k], b[k], f"{path}.{k}", out, seen)
    elif hasattr(a, "__dict__") and type(a).__module__.startswith("sphv"):
        if type(a) is not type(b):
            out.append(f"{path}: type")
        else:
            _differences(vars(a), vars(b), path, out, seen)
    return out


@pytest.mark.parametrize("case", list(CASES))
def test_a_restart_holds_what_the_running_solver_holds(case, tmp_path):
    sc = _scene(CASES[case])
    p, modules, kw, _ = build(sc)
    s = Solver(p, modules, **kw)
    for _ in range(30):
        s.step(s.stable_dt())
    r = _restarted(sc, s, tmp_path)
    for i, (m1, m2) in enumerate(zip(s.modules, r.modules)):
        diff = _differences(vars(m1), vars(m2), type(m1).__name__, [], set())
        assert not diff, diff
    nr = s.p.n_real
    for _ in range(5):
        dt = s.stable_dt()
        assert r.stable_dt() == dt
        s.step(dt)
        r.step(dt)
    for k, v in s.p.fields.items():
        assert np.array_equal(v[:nr], r.p.fields[k][:nr]), k
