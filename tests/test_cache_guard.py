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


_INLINED = """
from numba import njit


@njit(cache=True, inline="always")
def term(x):
    return {value} * x
"""

_SWEEP = """
from numba import njit

from .terms import term


@njit(cache=True)
def sweep(x):
    return term(x) + 1.0
"""


def _run(code, env, cwd):
    r = subprocess.run([sys.executable, "-c", code], env=env, cwd=cwd, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout.strip()


def test_an_edit_to_an_inlined_function_in_another_file_recompiles_the_cached_caller(tmp_path):
    """numba keys a cached function on its own file only: editing a term it inlines from another file
    (sphv's kernels, EOS and dissipation models are inlined into every sweep) left the sweep's cached
    machine code stale.  In a tree sphv._cache tracks (sphv's own package and checkout, or ``track(root)``)
    the stamp carries a digest of the whole tree, so the edit recompiles the caller; outside one, numba's
    behaviour is unchanged (the control)."""
    pkg = tmp_path / "tracked"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "terms.py").write_text(_INLINED.format(value="2.0"))
    (pkg / "sweeps.py").write_text(_SWEEP)
    # the default compile flavour: under the suite's SPHV_INLINE=never a tracked tree's functions cache to files
    # of their own (sphv._cache), and the last line below would then pass by those names, not by the stamp
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(tmp_path), SPHV_INLINE="always")
    tracked = "import sphv._cache as c; c.track('tracked'); from tracked.sweeps import sweep; print(sweep(1.0))"
    bare = "from tracked.sweeps import sweep; print(sweep(1.0))"
    assert _run(tracked, env, tmp_path) == "3.0"
    (pkg / "terms.py").write_text(_INLINED.format(value="5.0"))       # the inlined term edited, the sweep not
    assert _run(tracked, env, tmp_path) == "6.0"                       # recompiled with the new term
    # the control, with numba alone: a fresh cache, compiled, the term edited back, and the stale code loaded
    env2 = dict(env, NUMBA_CACHE_DIR=str(tmp_path / "cache2"))
    assert _run(bare, env2, tmp_path) == "6.0"
    (pkg / "terms.py").write_text(_INLINED.format(value="2.0"))
    assert _run(bare, env2, tmp_path) == "6.0", "numba now sees edits to inlined callees: the guard may go"
    assert _run(tracked, env2, tmp_path) == "3.0"
