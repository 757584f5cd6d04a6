"""benchmarks.substrate_zone: the depth table read from a run folder, against sums written out by hand."""
import json

import meshio
import numpy as np
import pytest

from benchmarks.substrate_zone import main, profile


def _run(tmp_path, geometry, x, mat, work):
    (tmp_path / "frames").mkdir()
    (tmp_path / "scene.json").write_text(json.dumps({"scene": {"geometry": geometry}}))
    for k, w in enumerate((np.zeros_like(work), work)):       # plastic work grows from zero
        meshio.write(tmp_path / "frames" / f"frame_{k:05d}.vtu",
                     meshio.Mesh(x, [("vertex", np.arange(len(x))[:, None])],
                                 point_data={"material": mat.astype(float), "plastic_work": w}))
    return tmp_path


def test_quarter_shares_and_bound(tmp_path):
    # 10 substrate particles at depths 0.5 .. 9.5 um (material 1), 2 drop particles above (material 0)
    z = -(np.arange(10) + 0.5) * 1e-6
    x = np.zeros((12, 3))
    x[:10, 2] = z
    x[10:, 2] = 1e-6
    mat = np.r_[np.ones(10), np.zeros(2)]
    work = np.r_[np.arange(10, 0, -1.0), 50.0, 50.0]        # the drop's own work must not count
    rec = profile(_run(tmp_path, "quarter", x, mat, work))
    row = {round(r["depth_m"] * 1e6): r for r in rec["rows"]}
    total = work[:10].sum()
    for d in (1, 4, 9):
        below = np.arange(10) + 0.5 >= d
        assert row[d]["substrate_below"] == pytest.approx(below.mean(), rel=1e-12)
        assert row[d]["plastic_work_below"] == pytest.approx(work[:10][below].sum() / total, rel=1e-12)
        # 3D: the zone below d coarsened by 2 on each axis keeps 1/8 of its particles
        assert row[d]["saving_bound"] == pytest.approx(12 / (12 - below.sum() * 7 / 8), rel=1e-12)


def test_axisymmetric_weights_by_ring_radius(tmp_path):
    # two substrate particles at the same depth band, at r = 1 and 3 um; one shallow, one deep
    x = np.array([[1e-6, -0.5e-6, 0.0], [3e-6, -2.5e-6, 0.0], [0.0, 1e-6, 0.0]])
    mat = np.array([1.0, 1.0, 0.0])
    work = np.array([1.0, 1.0, 0.0])
    rec = profile(_run(tmp_path, "axisymmetric", x, mat, work))
    row = {round(r["depth_m"] * 1e6): r for r in rec["rows"]}
    assert row[1]["plastic_work_below"] == pytest.approx(3.0 / 4.0, rel=1e-12)   # ring-weighted, not 1/2
    assert row[1]["saving_bound"] == pytest.approx(3 / (3 - 1 * 3 / 4), rel=1e-12)   # 2D lattice: 1/4 kept


def test_a_folder_without_frames_exits_2_with_the_path(tmp_path, capsys):
    (tmp_path / "scene.json").write_text(json.dumps({"scene": {"geometry": "quarter"}}))
    with pytest.raises(SystemExit) as e:
        main([str(tmp_path)])
    assert e.value.code == 2
    assert str(tmp_path / "frames") in capsys.readouterr().err


def test_interface_moments_are_the_lattice_s_away_from_it_and_off_at_it():
    from benchmarks.substrate_zone import interface
    rows = {z: (g, m) for z, g, m in interface("h", fine_rows=8, coarse_rows=5, columns=16)}
    # rows two supports and more from the interface and the free faces: the uniform lattice's sums, the same
    # on the coarse lattice as on the fine one (a lattice scaled with h)
    for z in (3.5, 4.5, 5.5, -5.0):
        assert abs(rows[z][0]) < 1e-12
        assert rows[z][1] == pytest.approx(rows[4.5][1], rel=1e-12)
        assert abs(rows[z][1] - 1.0) < 2e-3          # the quintic at h = dx misses 1 by 8e-4 on a square lattice
    # at the interface the first moment is off by several per cent: what the docs/journal states
    assert max(abs(rows[z][1] - 1.0) for z in (-1.0, 0.5, 1.5)) > 0.05
