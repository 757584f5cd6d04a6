"""Every scene and sweep file the docs point to under docs/ still loads: a renamed or removed key
would otherwise surface only when a reader runs the command beside it."""
from pathlib import Path

import pytest

from sphv.scene import load_scene
from sphv.sweep import load_sweep

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("path", sorted((ROOT / "docs" / "scenes").glob("*.yaml")), ids=lambda p: p.name)
def test_scene_file_loads(path):
    sc = load_scene(path, material=str(ROOT / "materials" / "36NHTU.yaml"))
    assert sc.dx > 0


@pytest.mark.parametrize("path", sorted((ROOT / "docs" / "sweeps").glob("*.yaml")), ids=lambda p: p.name)
def test_sweep_file_loads(path):
    spec, _ = load_sweep(path)
    assert spec is not None
