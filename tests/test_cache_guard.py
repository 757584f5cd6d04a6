"""sphv._cache: a numba cache index that names a type whose module is gone (an uninstalled plug-in)
is a cache miss with a warning, not a ModuleNotFoundError in every later run."""
import os
import subprocess
import sys
import textwrap


def test_index_naming_a_missing_plugin_type_is_a_miss(tmp_path):
    (tmp_path / "ghostplugin.py").write_text("from collections import namedtuple\nGhost = namedtuple('Ghost', 'a')\n")
    (tmp_path / "userfn.py").write_text(textwrap.dedent("""
        from numba import njit

        @njit(cache=True)
        def f(x):
            return 1.0 if x is None else 2.0
    """))
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(tmp_path))
    first = "import ghostplugin, userfn; userfn.f(ghostplugin.Ghost(1.0)); print(userfn.f(None))"
    r = subprocess.run([sys.executable, "-c", first], env=env, cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "1.0", r.stderr
    (tmp_path / "ghostplugin.py").unlink()                 # the plug-in is uninstalled
    again = "import userfn; print(userfn.f(None))"
    bare = subprocess.run([sys.executable, "-c", again], env=env, cwd=tmp_path, capture_output=True, text=True)
    guarded = subprocess.run([sys.executable, "-c", "import sphv; " + again], env=env, cwd=tmp_path,
                             capture_output=True, text=True)
    assert bare.returncode != 0 and "ghostplugin" in bare.stderr      # numba alone: the import error escapes
    assert guarded.returncode == 0 and guarded.stdout.strip() == "1.0", guarded.stderr
    assert "cannot be loaded" in guarded.stderr
