"""sphv bench report: the benchmarks' records collected into one Markdown / JSON report, and the
README's Benchmarks section regenerated between its markers (nothing else in the file touched)."""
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


def test_report_collects_records_and_regenerates_the_readme_section(tmp_path):
    (tmp_path / "bar.json").write_text(json.dumps(_bar_record()))
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\nbefore\n\n{report.START}\nold figures\n{report.END}\n\nafter\n")
    rep = report.main(out=tmp_path, readme=readme)
    text = readme.read_text()
    assert "old figures" not in text and text.startswith("# x\n\nbefore\n") and text.endswith("after\n")
    assert "2.17x its 24.9 s" in text and "0.49" in text and "25.3846 mm" in text
    assert "`sphv bench mechanics`: not run." in text
    assert rep["benchmarks"]["bar"]["date"].startswith("2026-12-15") and rep["benchmarks"]["impact"] is None
    assert json.loads((tmp_path / "report.json").read_text())["machine"]["cores"] >= 1
    report.main(out=tmp_path, readme=readme)              # idempotent: the markers survive a second pass
    assert readme.read_text().count(report.START) == 1


def test_the_peer_timed_in_the_same_run_is_tabled(tmp_path):
    """With the peer run beside sphv (SPHV_PYSPH), its times and the median of the pairs' ratios are listed."""
    rec = _bar_record()
    rec["peer_measured"] = [{"threads": 1, "peer_s": [42.9, 27.8, 30.0], "sphv_half_s": [25.7, 20.0, 21.0],
                             "ratio_median": 1.43}]
    text = "\n".join(report._bar(rec))
    assert "42.9 / 27.8 / 30.0 s" in text and "25.7 / 20.0 / 21.0 s" in text and "**1.43x**" in text
    assert "no PySPH was at hand" not in text
    assert "no PySPH was at hand" in "\n".join(report._bar(_bar_record()))


def test_a_readme_without_markers_is_refused(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("# no markers\n")
    with pytest.raises(ValueError, match="markers"):
        report.splice(readme, "x")


def test_the_project_readme_has_the_generated_section():
    text = (ROOT / "README.md").read_text()
    assert text.count(report.START) == 1 and text.count(report.END) == 1


def test_the_strict_ceiling_is_the_ceilings_own_loop_without_fastmath():
    """benchmarks.conduction.strict_sweep: the shared ceiling's loop, compiled without fastmath as sphv's loops
    are, computes the same sums (to the reassociation's round-off) and carries no fastmath flag."""
    import numpy as np
    import pytest
    from benchmarks.conduction import _ceiling, strict_sweep
    from sphv.particles import lattice
    ceil, _ = _ceiling()
    if ceil is None:
        pytest.skip("../shared/bench/pairloop_ceiling.py is not beside this checkout")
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
