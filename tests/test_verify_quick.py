"""The quick verification set, run as the test suite's gate: no case may FAIL, and the figures the
issue names are asserted directly."""
import json

import pytest

from verification.harness import QUICK_CASES, run_cases


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("verify")
    res = run_cases(QUICK_CASES, quick=True, out=out, echo=lambda *a: None)
    return res, out


def _get(results, case, variant):
    return next(r for r in results if r.case == case and r.variant == variant)


def test_no_case_fails(quick):
    res, _ = quick
    failed = [(r.case, r.variant, [(c.name, c.value) for c in r.checks if not c.passed])
              for r in res if r.status == "FAIL"]
    assert not failed


def test_pairwise_meets_the_issue_tolerances(quick):
    res, _ = quick
    r = _get(res, "C1.sine1d", "pairwise/cubic")
    assert len(r.levels) >= 3
    assert r.levels[-1].errors["L2"] <= 1e-2 and r.order() >= 1.8
    r = _get(res, "C1.sine2d", "pairwise/cubic")
    assert r.levels[-1].errors["L2"] <= 1e-2 and r.order() >= 1.5
    assert _get(res, "C4", "pairwise/cubic").passed          # energy to 1e-12, uniform stays uniform
    c5 = _get(res, "C5", "pairwise/cubic")
    assert c5.passed and c5.metrics["fem_error_estimate"] <= 0.1 * c5.levels[-1].errors["L2"]


def test_seed_weaknesses_are_shown_not_hidden(quick):
    res, _ = quick
    assert _get(res, "C3.1d", "seed/cubic").status == "XFAIL"    # odd-even mode does not decay
    assert _get(res, "C4", "seed/cubic").status == "XFAIL"       # plain gradient at free surfaces


def test_report_written(quick):
    res, out = quick
    rec = json.loads((out / "verification.json").read_text())
    assert len(rec["results"]) == len(res)
    assert all(r["status"] in ("PASS", "XFAIL", "XPASS") for r in rec["results"])
    for case in ("C1.sine1d", "C2", "C5", "S1.solid-ste6.5", "S3"):
        assert (out / f"{case}.png").stat().st_size > 10_000


def test_stefan_fronts_meet_the_issue_tolerances(quick):
    res, _ = quick
    for case in ("S1.solid-ste6.5", "S1.solid-ste0.1", "S2.solid-1000", "S2.solid-1180"):
        r = _get(res, case, "pairwise/enthalpy")
        assert len(r.levels) >= 3
        assert r.levels[-1].errors["front_rel"] <= 1e-2                      # within 1 % at the finest level
        assert max(lv.errors["front_dx"] for lv in r.levels) <= 1.0          # within one spacing at every level
        assert r.order() >= 1.0
    assert _get(res, "S2.solid-1000", "pairwise/enthalpy").levels[-1].errors["checkpoint_max_K"] <= 3.8
    for r in res:
        if r.case == "S2.energy":
            assert r.passed          # sensible + latent energy of an insulated two-phase bar to 1e-10


def test_elastic_wave_speed(quick):
    res, _ = quick
    r = _get(res, "M3", "heun/quintic")          # the kernel whose lattice first moment is exactly 1
    assert r.status == "PASS"
    assert abs(r.levels[-1].errors["speed_err"]) <= 0.02 and r.order() >= 1.5
    assert _get(res, "M3", "heun/cubic").status == "XFAIL"     # h/dx = 1.3: the 2.2 % moment bias


def test_viscous_shear_wave(quick):
    res, _ = quick
    r = _get(res, "M5", "heun/quintic")
    assert r.status == "PASS" and abs(r.levels[-1].errors["rate_err"]) <= 0.01 and r.order() >= 1.5


def test_block_plasticity(quick):
    res, _ = quick
    r = _get(res, "M6", "heun/cubic")
    assert r.status == "PASS"
    assert max(lv.errors["yield_surface_err"] for lv in r.levels) <= 1e-9


def test_unequal_property_fronts(quick):
    """Issue 9: with k_l != k_s and c_l != c_s the front is within 0.5 dx at every level and 0.5 % at
    the finest (the Kirchhoff pair flux), for the default numerics and the drop study's."""
    res, _ = quick
    rs = [r for r in res if r.case.startswith("S2.unequal")]
    assert len(rs) >= 4
    for r in rs:
        assert r.status == "PASS", (r.case, r.variant)
        assert max(lv.errors["front_dx"] for lv in r.levels) <= 0.5
        assert r.levels[-1].errors["front_rel"] <= 5e-3


def test_corrected_gradient(quick):
    """The corrected gradient conserves angular momentum with deviatoric stress (M1) and removes the
    cubic spline's lattice first-moment bias from the wave speed (M3)."""
    res, _ = quick
    assert _get(res, "M1", "anisotropic stress, corrected gradient").status == "PASS"
    r = _get(res, "M3", "heun/cubic/corrected-gradient")
    assert r.status == "PASS" and abs(r.levels[-1].errors["speed_err"]) <= 0.02 and r.order() >= 1.5


def test_freezing_on_the_substrate(quick):
    """S5: the study's contact (melt on iron) against the three-region Neumann solution; the layer's
    relative error falls as the layer gains particles (the figure the drop study's resolution reads)."""
    res, _ = quick
    for variant in ("pairwise/enthalpy", "pairwise-quintic-heun/enthalpy"):
        r = _get(res, "S5", variant)
        assert r.passed and len(r.levels) >= 3
        assert r.levels[-1].errors["front_rel"] <= 1e-2 and r.order() >= 0.8
        band = r.metrics["front_rel_max_at_layer_dx"]
        assert band["8-16"] < band["2-4"] < band["1-2"]
