"""Layering: the core (sphv) never imports the verification harness; the harness registers its cases."""
import subprocess
import sys


def test_core_does_not_import_verification():
    # every built-in plug-in loaded, a scene's solver built: no module of the harness may be imported
    code = ("import sys; from sphv.registry import REGISTRY; REGISTRY.load(); "
            "import sphv.solver, sphv.scene, sphv.cli; "
            "bad = sorted(m for m in sys.modules if m == 'verification' or m.startswith('verification.')); "
            "print(bad); sys.exit(1 if bad else 0)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_harness_registers_its_cases():
    from sphv.registry import REGISTRY
    from verification.harness import load_cases
    load_cases()
    names = REGISTRY.names("case")
    assert {"C1", "S1", "M1"} <= set(names)
