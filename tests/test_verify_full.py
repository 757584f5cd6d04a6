"""The full verification set (every scheme variant and kernel, all resolutions): `pytest -m slow`."""
import pytest

from verification.harness import run_cases


@pytest.mark.slow
def test_full_verification_has_no_failures(tmp_path):
    res = run_cases(["C1", "C2", "C3", "C4", "C5"], quick=False, out=tmp_path, echo=lambda *a: None)
    failed = [(r.case, r.variant, [(c.name, c.value, c.tol) for c in r.checks if not c.passed])
              for r in res if r.status == "FAIL"]
    assert not failed
    assert all(len(r.levels) >= 3 for r in res)
