"""The error model of the drop study's answers (sphv.accuracy): the extrapolation recovers a known limit and
order, the modelled error is the finest level's scaled with the order, the tolerance picks the coarsest
resolution that meets it and names the measures it cannot be met for, and the shipped model belongs to
today's defaults."""
import math
import re
from pathlib import Path

import pytest

from sphv import accuracy

NS = [16, 24, 32, 48, 64]


def _rows(limit=2.0, amp=-3.0, order=1.5, v=150.0, noisy=None):
    """Summaries whose spread follows f(n) = limit + amp n^-order exactly; ``noisy``: a measure that does not
    converge (alternating +-10 %)."""
    rows = []
    for k, n in enumerate(NS):
        r = {"velocity_m_s": v, "particles_per_diameter": n, "wall_s": {"impact": 0.01 * n ** 3},
             accuracy.PRIMARY: limit + amp * n ** -order, "energy_budget_share": {"kinetic_J": 0.1}}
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
    # the bar, 1.25 (the observed order's factor of safety) x 3 n^-1.5 / 2 <= 1 %: n >= 187.5^(2/3) = 32.8,
    # the next even resolution is 34
    assert ch["n"] == 34 and ch["errors"][accuracy.PRIMARY] <= 0.01
    assert accuracy.error_bar(model["speeds"]["150"]["measures"][accuracy.PRIMARY], 32) > 0.01
    assert "not converged" in ch["cannot"]["crystallized_fraction_at_tau"]
    assert "spread_factor_max" in ch["cannot"]            # not in these summaries: no model, said so
    tight = accuracy.choose(model, 1e-4, 150.0)
    assert "beyond 128/D" in tight["cannot"][accuracy.PRIMARY] and accuracy.PRIMARY not in tight["need"]


def test_the_shipped_model_is_fitted_to_its_own_ladder():
    """Every entry of the shipped model is the extrapolation of its own levels (the file is what the fit
    writes, not edited), and the spread at 150 m/s is in it with six levels."""
    model = accuracy.load()
    for v, sp in model["speeds"].items():
        for m, e in sp["measures"].items():
            again = accuracy.fit_measure(e["levels"], e["values"])
            assert again["value"] == e["value"] and again["converged"] == e["converged"], (v, m)
    assert model["speeds"]["150"]["measures"][accuracy.PRIMARY]["levels"] == [16, 24, 32, 48, 64, 128]


def test_the_shipped_model_is_todays_defaults():
    """When a default of the scene, a material or a plug-in parameter changes, the model must be regenerated
    (the command is in sphv/accuracy.py's docstring and in the model)."""
    model = accuracy.load()
    assert model["stamp"] == accuracy.defaults_stamp(), (
        "the defaults changed since sphv/data/error_model.json was fitted: rerun " + model["command"])
    assert math.isclose(model["converged_below"], accuracy.CONVERGED)


def _model_file(tmp_path, monkeypatch, rows):
    import json
    monkeypatch.setattr(accuracy, "defaults_stamp", lambda: "x")
    path = tmp_path / "model.json"
    path.write_text(json.dumps(accuracy.fit(rows)))
    monkeypatch.setattr(accuracy, "MODEL_PATH", path)


def _refusal(tmp_path, capsys, tolerance):
    """sphv run --tolerance in this process: (exit code, its one stderr line), and that nothing ran."""
    from sphv import cli
    capsys.readouterr()
    rc = cli.main(["run", "materials/36NHTU.yaml", f"--tolerance={tolerance}", "--out", str(tmp_path / "never")])
    lines = [ln for ln in capsys.readouterr().err.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in lines[0] and not (tmp_path / "never").exists(), lines
    return rc, lines[0]


def test_a_spread_the_ladder_has_not_converged_is_refused_in_one_line(tmp_path, monkeypatch, capsys):
    """Exit 2, one line, nothing run, where the spread's GCI exceeds CONVERGED of its value (levels alternating
    +-10 %: no order, first order assumed, GCI 3 x the last increment): no tolerance can be promised."""
    rows = _rows()
    for k, r in enumerate(rows):
        r[accuracy.PRIMARY] = 2.0 * (1 + 0.1 * (-1) ** k)
    _model_file(tmp_path, monkeypatch, rows)
    rc, line = _refusal(tmp_path, capsys, "5%")
    assert rc == 2 and "cannot promise" in line and "not converged" in line and "--tolerance" in line, line


def test_a_tolerance_beyond_128_per_diameter_is_refused_with_what_it_needs(tmp_path, monkeypatch, capsys):
    """A spread converging as 2 - 3 n^-1.5 asked for 0.01 %: its bar needs 1.25 x 1.5 n^-1.5 <= 1e-4, n = 708/D,
    refused with that resolution and the ladder's time for it (its 64/D run at 0.01 n^3 s, scaled as n^3)."""
    _model_file(tmp_path, monkeypatch, _rows())
    rc, line = _refusal(tmp_path, capsys, "0.01%")
    n = 2 * math.ceil(64 * (1.25 * 1.5 * 64 ** -1.5 / 1e-4) ** (1 / 1.5) / 2)
    assert rc == 2 and f"needs {n}/D, beyond 128/D" in line, line
    assert f"about {0.01 * n ** 3 / 3600:.1f} h" in line, line


def test_the_shipped_model_refuses_what_it_cannot_promise(tmp_path, capsys):
    """The shipped model, as a user meets it: where its spread at 150 m/s is not converged, --tolerance refuses;
    where it is, the modelled error of the resolution it chooses meets the tolerance."""
    model = accuracy.load()
    ch = accuracy.choose(model, 0.05, 150.0)
    if accuracy.PRIMARY in ch["cannot"]:
        rc, line = _refusal(tmp_path, capsys, "5%")
        assert rc == 2 and ("cannot promise" in line or "beyond" in line), line
    else:
        assert ch["errors"][accuracy.PRIMARY] <= 0.05


@pytest.mark.parametrize("text", ["five", "0", "150%", "-1%"])
def test_a_tolerance_that_is_not_a_relative_error_is_refused(text, tmp_path, capsys):
    rc, line = _refusal(tmp_path, capsys, text)
    assert rc == 2 and "--tolerance" in line and "relative error" in line, line


def test_a_tolerance_the_model_meets_runs_and_prints_error_bars(tmp_path, monkeypatch, capsys):
    """A model whose spread converges as 2 - 3 n^-1.5 at 150 m/s, asked for 30 %: (r, z) at 8/D (the bar
    1.25 x 1.5 x 8^-1.5 = 8.3 % of the limit 2), the table before the run, each measure with its error bar after
    it, and summary.json's error_estimates saying how they were obtained."""
    import json
    _model_file(tmp_path, monkeypatch, _rows())
    from sphv import cli
    out = tmp_path / "run"
    rc = cli.main(["run", "materials/36NHTU.yaml", "--tolerance", "30%", "--quiet", "--out", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["geometry"] == "axisymmetric" and s["particles_per_diameter"] == 8
    est = s["error_estimates"]["measures"][accuracy.PRIMARY]
    assert est["relative"] == pytest.approx(1.25 * 1.5 * 8 ** -1.5, rel=1e-9) and est["order_observed"]
    assert est["absolute"] == pytest.approx(2.0 * est["relative"], rel=1e-9)
    assert s["error_estimates"]["tolerance"] == 0.3 and s["error_estimates"]["default_scene"]
    assert "8 per diameter" in text and f"+- {est['absolute']:.3g} ({est['relative']:.1%})" in text


def test_a_scene_files_tolerance_key_chooses_as_the_flag_does(tmp_path, monkeypatch, capsys):
    """``tolerance: 30%`` in a scene file: the same choice as --tolerance (--explain: nothing run), and refused
    in one line beside a geometry or a resolution of its own, naming the file and the key."""
    from sphv import cli
    _model_file(tmp_path, monkeypatch, _rows())
    f = tmp_path / "tol.yaml"
    mats = Path(accuracy.__file__).resolve().parents[1] / "materials"
    head = f"name: tol\ntolerance: 30%\nsubstrate: {{material: {mats / 'iron.yaml'}}}\n"
    f.write_text(head + f"drop: {{material: {mats / '36NHTU.yaml'}}}\n")
    capsys.readouterr()
    assert cli.main(["run", str(f), "--explain"]) == 0
    text = capsys.readouterr().out
    assert "8 per diameter" in text and "axisymmetric" in text
    for extra in ("geometry: quarter", "drop: {particles_per_diameter: 24, material: " + str(mats / "36NHTU.yaml") + "}"):
        f.write_text(head + (f"drop: {{material: {mats / '36NHTU.yaml'}}}\n" if "drop" not in extra else "")
                     + extra + "\n")
        rc = cli.main(["run", str(f), "--explain"])
        err = [ln for ln in capsys.readouterr().err.splitlines() if ln.strip()]
        assert rc == 2 and len(err) == 1 and str(f) in err[0] and "'tolerance'" in err[0], err


def test_the_ladder_recovers_a_known_limit_and_each_levels_error():
    """accuracy.ladder (what --converge reports) on summaries whose spread is 2 - 3 n^-1.5: the limit, the order,
    and each level's distance from it, 1.5 n^-1.5, to round-off."""
    sp = accuracy.ladder(_rows())["150"]
    e = sp["measures"][accuracy.PRIMARY]
    assert e["value"] == pytest.approx(2.0, rel=1e-10) and e["order"] == pytest.approx(1.5, rel=1e-8)
    for n, err in zip(NS, e["level_errors"]):
        assert err == pytest.approx(1.5 * n ** -1.5, rel=1e-6)
    assert sp["resolutions"] == NS and sp["wall_s"] == [0.01 * n ** 3 for n in NS]


def test_the_main_job_is_the_rz_scene_the_model_gives_bars_for(capsys):
    """``sphv run MATERIAL`` with no scene, geometry or resolution: (r, z) at MAIN_JOB's resolution, a level of
    the shipped ladder (so its bars are the model's at a fitted level, not an extrapolation); the quarter-3D
    preview stays one flag away."""
    from sphv import cli
    n = accuracy.MAIN_JOB["drop.particles_per_diameter"]
    assert n in accuracy.load()["speeds"]["150"]["resolutions"]
    capsys.readouterr()
    assert cli.main(["run", "materials/36NHTU.yaml", "--explain"]) == 0
    text = capsys.readouterr().out
    assert "axisymmetric" in text and f"-v150-n{n} " in text
    assert cli.main(["run", "materials/36NHTU.yaml", "--geometry", "quarter", "--explain"]) == 0
    text = capsys.readouterr().out
    assert "quarter" in text and "axisymmetric" not in text.split("\n")[1] and "-v150-n12 " in text


def test_converge_runs_a_ladder_and_extrapolates_each_measure(tmp_path, capsys):
    """sphv run --converge 8,10,12 in (r, z) (the impact's first 20 ns): three points on the sweep machinery, each measure extrapolated
    from the runs' own summaries (the spread's value is sweep.extrapolate of the three levels, computed here
    from the points' files), converge.json and converge.png written, the table printed with the order flagged."""
    import json

    from sphv import cli
    from sphv.sweep import extrapolate
    out = tmp_path / "ladder"
    mats = Path(accuracy.__file__).resolve().parents[1] / "materials"
    scene = tmp_path / "short.yaml"          # the first 20 ns of the impact, no thermal stage: a short ladder
    scene.write_text(f"name: short\ngeometry: axisymmetric\ndrop: {{material: {mats / '36NHTU.yaml'}}}\n"
                     f"substrate: {{material: {mats / 'iron.yaml'}}}\nstop: {{max_time: 20 ns}}\n"
                     "thermal_stage: {enabled: false}\n")
    capsys.readouterr()
    rc = cli.main(["run", str(scene), "--converge", "8,10,12", "--workers", "1", "--quiet", "--out", str(out)])
    text = capsys.readouterr().out
    assert rc == 0
    rows = sorted((json.loads(f.read_text()) for f in out.glob("points/*/summary.json")),
                  key=lambda r: r["particles_per_diameter"])
    assert [r["particles_per_diameter"] for r in rows] == [8, 10, 12]
    rep = json.loads((out / "converge.json").read_text())["speeds"]["150"]
    want = extrapolate([8, 10, 12], [r["spread_factor_rms_max"] for r in rows])
    got = rep["measures"]["spread_factor_rms_max"]
    assert got["value"] == pytest.approx(want["value"], rel=1e-12) and got["gci"] == pytest.approx(want["error"])
    assert got["order_observed"] == want["order_observed"]
    assert (out / "converge.png").stat().st_size > 0 and "--converge at 150 m/s" in text
    assert ("observed" in text) or ("1 assumed, Fs 3" in text)


def test_fewer_than_three_levels_are_refused(capsys):
    from sphv import cli
    assert cli.main(["run", "materials/36NHTU.yaml", "--converge", "16,32", "--explain"]) == 2
    err = capsys.readouterr().err
    assert "--converge" in err and "three or more" in err


def test_the_model_predicts_a_level_it_was_not_fitted_to():
    """Cross-validation on the shipped ladder at 150 m/s: with any one level left out (the finest kept: it is the
    model's anchor), the refitted model's bar at that level covers the level's actual distance from the whole
    ladder's extrapolated spread.  Leaving out 48/D or 64/D changes the three levels the extrapolation uses, so
    the bar there is a prediction from runs that exclude the one it is checked on."""
    e = accuracy.load()["speeds"]["150"]["measures"][accuracy.PRIMARY]
    ns, fs = e["levels"], e["values"]
    assert len(ns) >= 5
    for k in range(len(ns) - 1):
        part = accuracy.fit_measure(ns[:k] + ns[k + 1:], fs[:k] + fs[k + 1:])
        actual = abs(fs[k] - e["value"]) / abs(e["value"])
        bar = accuracy.error_bar(part, ns[k])
        assert part["converged"], f"without {ns[k]}/D the spread is not converged: GCI {part['gci_relative']:.1%}"
        assert actual <= bar, f"{ns[k]}/D: actual {actual:.2%} beyond the refitted model's bar {bar:.2%}"


@pytest.mark.slow
def test_the_model_predicts_a_fresh_run_between_its_levels(tmp_path):
    """A run at 40/D, 150 m/s, today's default (r, z) scene (a resolution the ladder does not hold): its spread's
    distance from the ladder's extrapolated value is within the bar the model gives it beforehand (about 3 min on
    one thread)."""
    from sphv.impact import run_scene
    model = accuracy.load()
    e = model["speeds"]["150"]["measures"][accuracy.PRIMARY]
    assert e["converged"]
    bar = accuracy.error_bar(e, 40)
    summ = run_scene(accuracy._default_scene(150.0, 40), tmp_path / "r40", quiet=True, echo=lambda t: None)
    actual = abs(summ[accuracy.PRIMARY] - e["value"]) / abs(e["value"])
    assert actual <= bar, f"40/D: actual {actual:.2%} beyond the model's bar {bar:.2%}"
    assert summ["error_estimates"]["measures"][accuracy.PRIMARY]["relative"] == pytest.approx(bar, rel=1e-12)


def test_a_ladder_point_still_running_gives_the_moments_it_has_passed(tmp_path):
    """A run stopped after contact + D0/V (its checkpoint, no summary) contributes its fixed-moment measures to
    the ladder (accuracy.partial_row): the values its finished run reports, to the bit, and none it has not
    reached (the impact stage runs on after the stop)."""
    from sphv.impact import Interrupted, run_scene
    from sphv.scene import load_scene
    sc = load_scene(None, material="materials/36NHTU.yaml", overrides={
        "geometry": "axisymmetric", "drop.particles_per_diameter": 8, "thermal_stage.enabled": False,
        "stop.max_speed": "5 m/s", "stop.max_time": "70 ns"})      # an impact stage that runs on past D0/V at 8/D
    whole = run_scene(sc, tmp_path / "whole", quiet=True, echo=lambda t: None)
    import json
    hist = json.loads((tmp_path / "whole" / "history.json").read_text())
    tau = whole["tau_s"]
    k = next(h["step"] for h in hist if h["t"] > 1.1 * tau)         # a step past D0/V, before the stage ends
    assert k < whole["impact_steps"]
    with pytest.raises(Interrupted):
        run_scene(sc, tmp_path / "part", quiet=True, echo=lambda t: None, interrupt_at=("impact", k))
    row = accuracy.partial_row(tmp_path / "part" / "checkpoint.npz")
    assert row["partial"] and row["particles_per_diameter"] == 8 and row["wall_s"] is None
    for key in ("crystallized_fraction_at_half_tau", "crystallized_fraction_at_tau", "spread_factor_rms_at_tau"):
        assert row[key] == whole[key], key
    assert row["crystallized_fraction_at_2tau"] is None          # stopped at 1.1 D0/V: not reached
