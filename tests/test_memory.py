"""The memory estimate that `sphv run` and `sphv explain` refuse a scene by is held to what the code
allocates: its field table against a real Solver's fields, its particle and ghost counts against the
generated lattice, its neighbour candidates against the built lists."""
from pathlib import Path

import pytest

from sphv.memory import ENV_LIMIT, _parse_bytes, field_bytes, machine_memory, scene_memory
from sphv.scene import build, load_scene
from sphv.solver import Solver

ROOT = Path(__file__).resolve().parents[1]
MAT = str(ROOT / "materials" / "36NHTU.yaml")


@pytest.mark.parametrize("over", [
    {"drop.particles_per_diameter": 8},                                                   # the default, quarter 3D
    {"drop.particles_per_diameter": 8, "geometry": "2d", "substrate.bottom": "free", "physics.thermal": "seed",
     "physics.mechanics": {"eos": "mie-gruneisen", "xsph": 0.5}},
    {"drop.particles_per_diameter": 8, "geometry": "axisymmetric", "physics.surface_tension": "csf"},
    {"drop.particles_per_diameter": 8, "geometry": "axisymmetric", "physics.surface_tension": "balanced_csf"},
    {"drop.particles_per_diameter": 8, "geometry": "2d", "physics.surface_tension": {"model": "pairwise"}},
    {"drop.particles_per_diameter": 8, "geometry": "axisymmetric", "substrate.bottom": "viscous-spring"},
    {"drop.particles_per_diameter": 8, "substrate.thickness": "9 um", "substrate.mechanical_depth": "4 um",
     "substrate.mechanical_interface": "viscous-spring"},
    {"drop.particles_per_diameter": 8, "substrate.mechanical_radius": "12 um"},
])
def test_estimate_matches_what_the_solver_allocates(over):
    sc = load_scene(None, material=MAT, overrides=over)
    p, modules, kw, _ = build(sc)
    s = Solver(p, modules, **kw)
    fields = {k: v.nbytes // v.shape[0] for k, v in s.p.fields.items()}
    assert field_bytes(sc) == fields                     # every field the run allocates, and its width
    est = scene_memory(sc)
    real, ghosts = s.p.n_real, s.p.n - s.p.n_real
    assert abs(est["particles"] - real) <= 0.03 * real
    assert abs(est["ghosts"] - ghosts) <= 0.05 * max(ghosts, 1)
    assert est["neighbour_candidates"] >= s.nl.mean()    # the interior count: no particle has more


def test_default_scene_bytes_per_particle():
    """About 4 kB a particle for the default scene: 486 B of fields (docs/journal: 477 B for the benchmark's
    block, which has no clamp flag) and the 1.56 kB neighbour list of the quintic's 195 candidates,
    held twice at a rebuild and at the switch to the thermal stage."""
    sc = load_scene(None, material=MAT, overrides={"drop.particles_per_diameter": 40})
    est = scene_memory(sc)
    # 478 + the Kirchhoff potential (8 B) + the budget maps (16 B) + balanced_csf's fields (88 B: a_st, st_n,
    # kappa, st_Z, st_kbar, e_st, dedt_st; the drop scene's surface tension since 2026-12-16) + the concentration
    # st_C (8 B) that its default curvature reading (half_force_depth, since 2026-12-17) keeps
    assert est["field_bytes_per_particle"] == 598
    assert est["neighbour_candidates"] == pytest.approx(195.4, abs=0.1)
    assert 3500 < est["bytes_per_particle"] < 5000
    assert scene_memory(sc, 80)["peak_bytes"] > 7 * est["peak_bytes"]       # ~ (n/D)^3


def test_machine_memory_override(monkeypatch):
    monkeypatch.setenv(ENV_LIMIT, "64GiB")
    assert machine_memory() == (64 * 2 ** 30, f"set by {ENV_LIMIT}")
    monkeypatch.delenv(ENV_LIMIT)
    have, where = machine_memory()
    assert have > 2 ** 28 and where
    assert _parse_bytes("1e6") == 1e6 and _parse_bytes("2 GB") == 2e9 and _parse_bytes("512KiB") == 512 * 1024
