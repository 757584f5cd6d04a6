"""The full verification set (every scheme variant and kernel, all resolutions): `pytest -m slow`."""
import pytest

from verification.harness import load_cases, run_cases


@pytest.mark.slow
def test_full_verification_has_no_failures(tmp_path):
    from sphv.registry import REGISTRY
    load_cases()
    res = run_cases(REGISTRY.names("case"), quick=False, out=tmp_path, echo=lambda *a: None)
    failed = [(r.case, r.variant, [(c.name, c.value, c.tol) for c in r.checks if not c.passed])
              for r in res if r.status == "FAIL"]
    assert not failed
    assert all(len(r.levels) >= 3 for r in res)
