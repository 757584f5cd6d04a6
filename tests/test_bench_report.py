"""sphv bench report: the benchmarks' records collected into one Markdown / JSON report and copied for the
documentation site's Benchmarks page; the pair-loop ceiling every benchmark is quoted against."""
import json
from pathlib import Path

import pytest

from benchmarks import report

ROOT = Path(__file__).resolve().parents[1]


def _bar_record():
    return {"date": "2026-12-15T11:00:00", "particles": 1407, "steps": 2000, "dt_s": 1e-9, "ceiling": "x",
            "runs": [{"threads": 1, "pair_loop": "gather", "wall_s": 11.5, "step_s": 0.00575, "pair_visits_per_s": 3e7,
                      "evaluations_per_s": 4.9e5, "final_height_mm": 25.3846, "energy_error": 0.0, "peer_s": 24.95,
                      "speedup_vs_peer": 24.95 / 11.5, "ceiling_loops_per_s": 1.0e6, "ratio_to_ceiling": 0.49}]}


def test_report_collects_records_and_copies_them_for_the_docs(tmp_path):
    (tmp_path / "bar.json").write_text(json.dumps(_bar_record()))
    (tmp_path / "bar.png").write_bytes(b"png")
    docs = tmp_path / "docs"
    rep = report.main(out=tmp_path, docs=docs)
    text = (tmp_path / "report.md").read_text()
    assert "2.17x its 24.9 s" in text and "0.49" in text and "25.3846 mm" in text
    assert "`sphv bench mechanics`: not run." in text
    assert rep["benchmarks"]["bar"]["date"].startswith("2026-12-15") and rep["benchmarks"]["impact"] is None
    assert json.loads((tmp_path / "report.json").read_text())["machine"]["cores"] >= 1
    assert json.loads((docs / "report.json").read_text()) == rep and (docs / "bar.png").read_bytes() == b"png"
    from sphv.docgen import benchmarks_page
    page, figs = benchmarks_page(docs)                    # the site's page is the report's own Markdown
    assert "2.17x its 24.9 s" in page and rep["generated"] in page and figs == [docs / "bar.png"]


def test_the_peer_timed_in_the_same_run_is_tabled(tmp_path):
    """With the peer run beside sphv (SPHV_PYSPH), its times and the median of the pairs' ratios are listed."""
    rec = _bar_record()
    rec["peer_measured"] = [{"threads": 1, "peer_s": [42.9, 27.8, 30.0], "sphv_half_s": [25.7, 20.0, 21.0],
                             "ratio_median": 1.43}]
    text = "\n".join(report._bar(rec))
    assert "42.9 / 27.8 / 30.0 s" in text and "25.7 / 20.0 / 21.0 s" in text and "**1.43x**" in text
    assert "no PySPH was at hand" not in text
    assert "no PySPH was at hand" in "\n".join(report._bar(_bar_record()))


def test_the_ceilings_neighbour_lists_and_sums_against_a_direct_evaluation():
    """benchmarks.ceiling: the lists are every pair within 2h (scipy's k-d tree), and the sweep's sums are the
    formula evaluated pair by pair in NumPy (the cubic spline's gradient, 3D normalisation 1 / (pi h^3))."""
    import numpy as np
    from scipy.spatial import cKDTree
    from benchmarks import ceiling
    st = ceiling.lattice_state(7, seed=4)
    x, h, off, nbr = st["x"], st["h"], st["off"], st["nbr"]
    pairs = cKDTree(x).query_pairs(2 * h, output_type="ndarray")
    want = {(int(i), int(j)) for i, j in pairs} | {(int(j), int(i)) for i, j in pairs}
    got = {(i, int(j)) for i in range(len(x)) for j in nbr[off[i]:off[i + 1]]}
    assert got == want and len(nbr) == len(want)
    ceiling.sweep(x, st["m"], st["rho"], st["sig"], st["q"], off, nbr, h, st["acc"], st["de"])
    i, j = np.array(sorted(want)).T
    r = x[i] - x[j]
    d = np.linalg.norm(r, axis=1)
    s = d / h
    dw = np.where(s < 1, 2.25 * s * s - 3 * s, -0.75 * (2 - s) ** 2) / (np.pi * h ** 4)
    g = (dw / d)[:, None] * r
    sg = st["sig"][i] + st["sig"][j]
    S = np.stack([sg[:, [0, 1, 2]], sg[:, [1, 3, 4]], sg[:, [2, 4, 5]]], 1)
    acc = np.zeros_like(x)
    np.add.at(acc, i, np.einsum("pab,pb->pa", S, g))
    de = np.zeros(len(x))
    np.add.at(de, i, np.einsum("pa,pa->p", st["q"][i] + st["q"][j], g))
    # m = rho = 1; fastmath may reassociate the ~75-term sums: round-off of the terms' size (<= ~10)
    assert np.allclose(st["acc"], acc, rtol=0, atol=1e-12) and np.allclose(st["de"], de, rtol=0, atol=1e-12)


def test_the_strict_ceiling_is_the_ceilings_own_loop_without_fastmath():
    """benchmarks.conduction.strict_sweep: the ceiling's loop, compiled without fastmath as sphv's loops
    are, computes the same sums (to the reassociation's round-off) and carries no fastmath flag."""
    import numpy as np
    import pytest
    from benchmarks.conduction import _ceiling, strict_sweep
    from sphv.particles import lattice
    ceil, _ = _ceiling()
    strict = strict_sweep(ceil)
    assert ceil.sweep.targetoptions.get("fastmath") and not strict.targetoptions.get("fastmath")
    rng = np.random.default_rng(3)
    x = lattice([0, 0, 0], [8, 8, 8], 1.0) + 0.01 * rng.standard_normal((512, 3))
    off, nbr = ceil._neighbours(x, 1.3)
    m, sig, q = np.ones(len(x)), rng.random((len(x), 6)), rng.random((len(x), 3))
    out = []
    for f in (ceil.sweep, strict):
        acc, de = np.zeros((len(x), 3)), np.zeros(len(x))
        f(x, m, m, sig, q, off, nbr, 1.3, acc, de)
        out.append((acc, de))
    # a sum of ~75 terms of either sign reassociated: a few ulps of the terms' size (|terms| <= ~10)
    assert np.allclose(out[0][0], out[1][0], rtol=0, atol=1e-12) and np.allclose(out[0][1], out[1][1], rtol=0, atol=1e-12)
