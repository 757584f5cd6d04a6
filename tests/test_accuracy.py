"""The error model of the drop study's answers (sphv.accuracy): the extrapolation recovers a known limit and
order, the modelled error is the finest level's scaled with the order, the tolerance picks the coarsest
resolution that meets it and names the measures it cannot be met for, and the shipped model belongs to
today's defaults."""
import math
import re

import pytest

from sphv import accuracy

NS = [16, 24, 32, 48, 64]


def _rows(limit=2.0, amp=-3.0, order=1.5, v=150.0, noisy=None):
    """Summaries whose spread follows f(n) = limit + amp n^-order exactly; ``noisy``: a measure that does not
    converge (alternating +-10 %)."""
    rows = []
    for k, n in enumerate(NS):
        r = {"velocity_m_s": v, "particles_per_diameter": n, "wall_s": {"impact": 0.01 * n ** 3},
             "spread_factor_rms_max": limit + amp * n ** -order, "energy_budget_share": {"kinetic_J": 0.1}}
        if noisy:
            r[noisy] = 0.3 * (1 + 0.1 * (-1) ** k)
        rows.append(r)
    return rows


def test_a_sequence_with_known_limit_and_order():
    """Richardson with the observed order on f(n) = 2 - 3 n^-1.5: the limit and the order to round-off, and the
    modelled error at any n is the exact one, 3 n^-1.5 / 2."""
    e = accuracy.fit_measure(NS, [2.0 - 3.0 * n ** -1.5 for n in NS])
    assert e["order_observed"] and e["order"] == pytest.approx(1.5, rel=1e-8)
    assert e["value"] == pytest.approx(2.0, rel=1e-10)
    for n in (16, 40, 128):
        assert accuracy.predicted_error(e, n) == pytest.approx(3.0 * n ** -1.5 / 2.0, rel=1e-6)
    assert e["converged"]


def test_first_order_and_a_safety_factor_where_no_order_is_observed():
    """Oscillating levels give no order: first order is assumed, the GCI's safety factor is 3, and a GCI above
    CONVERGED of the value marks the measure not converged."""
    fs = [0.3 * (1 + 0.1 * (-1) ** k) for k in range(len(NS))]
    e = accuracy.fit_measure(NS, fs)
    assert not e["order_observed"] and e["order"] == 1.0
    d = (fs[-1] - fs[-2]) / (64 / 48 - 1)
    assert e["gci"] == pytest.approx(3.0 * abs(d), rel=1e-12) and not e["converged"]


def test_the_tolerance_chooses_the_coarsest_resolution_that_meets_it(monkeypatch):
    monkeypatch.setattr(accuracy, "defaults_stamp", lambda: "x")
    model = accuracy.fit(_rows(noisy="crystallized_fraction_at_tau"))
    ch = accuracy.choose(model, 0.01, 150.0)
    # 3 n^-1.5 / 2 <= 1 %: n >= 150^(2/3) = 28.2, the next even resolution is 30
    assert ch["n"] == 30 and ch["errors"]["spread_factor_rms_max"] <= 0.01
    assert accuracy.predicted_error(model["speeds"]["150"]["measures"]["spread_factor_rms_max"], 28) > 0.01
    assert "not converged" in ch["cannot"]["crystallized_fraction_at_tau"]
    assert "spread_factor_max" in ch["cannot"]            # not in these summaries: no model, said so
    tight = accuracy.choose(model, 1e-4, 150.0)
    assert "beyond 128/D" in tight["cannot"]["spread_factor_rms_max"] and "spread_factor_rms_max" not in tight["need"]


def test_the_shipped_model_is_fitted_to_its_own_ladder():
    """Every entry of the shipped model is the extrapolation of its own levels (the file is what the fit
    writes, not edited), and the spread at 150 m/s is in it with five levels."""
    model = accuracy.load()
    for v, sp in model["speeds"].items():
        for m, e in sp["measures"].items():
            again = accuracy.fit_measure(e["levels"], e["values"])
            assert again["value"] == e["value"] and again["converged"] == e["converged"], (v, m)
    assert model["speeds"]["150"]["measures"]["spread_factor_rms_max"]["levels"] == [16, 24, 32, 48, 64]


def test_the_shipped_model_is_todays_defaults():
    """When a default of the scene, a material or a plug-in parameter changes, the model must be regenerated
    (the command is in sphv/accuracy.py's docstring and in the model)."""
    model = accuracy.load()
    assert model["stamp"] == accuracy.defaults_stamp(), (
        "the defaults changed since sphv/data/error_model.json was fitted: rerun " + model["command"])
    assert math.isclose(model["converged_below"], accuracy.CONVERGED)


def _sphv(*args):
    import subprocess
    import sys
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    return subprocess.run([sys.executable, "-m", "sphv.cli", *args], capture_output=True, text=True, cwd=root)


def test_a_tolerance_the_model_cannot_promise_is_refused_in_one_line(tmp_path, monkeypatch, capsys):
    """Exit 2, one line, no traceback, nothing run: where the spread is not converged by the ladder (today's
    model: 64/D is its finest level), and where it needs more than 128/D (a model whose spread converges as
    2 - 3 n^-1.5, asked for 0.01 %), naming the resolution and the time it would need."""
    r = _sphv("run", "materials/36NHTU.yaml", "--tolerance", "5%", "--out", str(tmp_path / "never"))
    model = accuracy.load()
    if not model["speeds"]["150"]["measures"][accuracy.PRIMARY]["converged"]:
        assert r.returncode == 2 and "cannot promise" in r.stderr and "not converged" in r.stderr, r.stderr
        assert len([ln for ln in r.stderr.splitlines() if ln.strip()]) == 1 and not (tmp_path / "never").exists()
    import json
    monkeypatch.setattr(accuracy, "defaults_stamp", lambda: "x")
    path = tmp_path / "model.json"
    path.write_text(json.dumps(accuracy.fit(_rows())))
    from sphv import cli
    monkeypatch.setattr(accuracy, "MODEL_PATH", path)
    capsys.readouterr()
    rc = cli.main(["run", "materials/36NHTU.yaml", "--tolerance", "0.01%", "--out", str(tmp_path / "never")])
    err = capsys.readouterr().err
    assert rc == 2 and re.search(r"needs \d+/D, beyond 128/D \(about [\d.]+ h", err), err
    assert not (tmp_path / "never").exists()


@pytest.mark.parametrize("text", ["five", "0", "150%", "-1%"])
def test_a_tolerance_that_is_not_a_relative_error_is_refused(text):
    r = _sphv("run", "materials/36NHTU.yaml", "--tolerance", text)
    assert r.returncode == 2 and "--tolerance" in r.stderr and "Traceback" not in r.stderr, r.stderr


def test_a_tolerance_the_model_meets_runs_and_prints_error_bars(tmp_path, monkeypatch, capsys):
    """A model whose spread converges as 2 - 3 n^-1.5 at 150 m/s, asked for 30 %: (r, z) at 8/D (the modelled
    error 1.5 * 8^-1.5 = 6.6 %), the table before the run, each measure with its error bar after it, and
    summary.json's error_estimates saying how they were obtained."""
    import json
    monkeypatch.setattr(accuracy, "defaults_stamp", lambda: "x")
    path = tmp_path / "model.json"
    path.write_text(json.dumps(accuracy.fit(_rows())))
    monkeypatch.setattr(accuracy, "MODEL_PATH", path)
    from sphv import cli
    out = tmp_path / "run"
    rc = cli.main(["run", "materials/36NHTU.yaml", "--tolerance", "30%", "--quiet", "--out", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["geometry"] == "axisymmetric" and s["particles_per_diameter"] == 8
    est = s["error_estimates"]["measures"]["spread_factor_rms_max"]
    assert est["relative"] == pytest.approx(1.5 * 8 ** -1.5, rel=1e-9) and est["order_observed"]
    assert s["error_estimates"]["tolerance"] == 0.3 and s["error_estimates"]["default_scene"]
    assert "8 per diameter" in text and f"+- {s['spread_factor_rms_max'] * est['relative']:.3g}" in text
