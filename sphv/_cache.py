"""Numba's on-disk cache and plug-ins.

A compiled sweep that a plug-in's type went into (a kernel, an EOS, a dissipation model: sphv.pairs)
is listed in that function's cache index under the plug-in's type, so reading the index imports
the plug-in's module.  Numba 0.68 lets the import error escape (ModuleNotFoundError from inside
its cache loader, in every later run) once the plug-in is no longer importable.  Here an index
that cannot be read is a cache miss: the function is compiled again and the index rewritten
without the entries it could not read.

Second: numba keys a function's cache on its own source file only (its modification time and size),
so an edit to a function it inlines from another file (a kernel, an EOS, a dissipation model: every
sweep inlines them) leaves the cached machine code of every sweep that inlines it stale, silently, in
a checkout or an install whose cache is warm (a ``git pull`` that changes ``kernels.py`` but not
``halfpair.py``).  Here the stamp of every function defined in a tracked source tree (sphv's package,
and the repository's ``tests``, ``verification`` and ``benchmarks`` beside it where they exist) also
carries a digest of that tree's Python sources, so an edit anywhere in it recompiles every cached
function of it once.  :func:`track` adds a tree (a plug-in package with inlined terms can use it).

Third: the compile flavour (:mod:`sphv.jit`, ``SPHV_INLINE``) changes the machine code but neither the
source nor the signature, so a function of a tracked tree compiled with ``inline="never"`` keeps its cache in
files of its own (``...py311.inline-never.nbi``): the test suite's flavour and the default never load
or evict each other's code.
"""
from __future__ import annotations

import hashlib
import warnings
from pathlib import Path

from numba.core import caching

from .jit import INLINE

_orig = caching.IndexDataCacheFile._load_index
_warned = set()


def _load_index(self):
    try:
        return _orig(self)
    except (ImportError, AttributeError, EOFError) as exc:     # a plug-in type that cannot be unpickled
        if self._index_path not in _warned:
            _warned.add(self._index_path)
            warnings.warn(f"numba cache index {self._index_path} names a type that cannot be loaded ({exc}); "
                          "compiling again", stacklevel=2)
        return {}


if getattr(caching.IndexDataCacheFile._load_index, "__module__", "") != __name__:
    caching.IndexDataCacheFile._load_index = _load_index


# --- cache stamps that see the whole source tree ---------------------------------------------------------
_TREES: dict = {}          # resolved tree root -> digest of its *.py sources


def tree_digest(root) -> str:
    """SHA-1 over the relative paths and contents of every ``*.py`` file under ``root`` (sorted)."""
    root = Path(root)
    h = hashlib.sha1()
    for f in sorted(root.rglob("*.py")):
        h.update(str(f.relative_to(root)).encode())
        h.update(b"\0")
        h.update(f.read_bytes())
    return h.hexdigest()


def track(root) -> None:
    """Make every cached function defined under ``root`` depend on all of ``root``'s Python sources."""
    root = Path(root).resolve()
    if root.is_dir():
        _TREES[root] = tree_digest(root)


def _tree_of(path):
    try:
        p = Path(path).resolve()
    except (OSError, TypeError, ValueError):
        return None
    for root in _TREES:
        if p == root or root in p.parents:
            return root
    return None


_orig_stamp = caching._SourceFileBackedLocatorMixin.get_source_stamp


def _get_source_stamp(self):
    stamp = _orig_stamp(self)
    root = _tree_of(getattr(self, "_py_file", None))
    return stamp if root is None else (stamp, _TREES[root])


if getattr(caching._SourceFileBackedLocatorMixin.get_source_stamp, "__module__", "") != __name__:
    caching._SourceFileBackedLocatorMixin.get_source_stamp = _get_source_stamp

_PKG = Path(__file__).resolve().parent
track(_PKG)
if (_PKG.parent / "pyproject.toml").is_file():        # a source checkout: its tests, cases and benchmarks too
    for _sub in ("tests", "verification", "benchmarks"):
        track(_PKG.parent / _sub)


# --- one set of cache files per compile flavour ----------------------------------------------------------
_orig_filename_base = caching.CacheImpl.get_filename_base


def _get_filename_base(self, fullname, abiflags):
    base = _orig_filename_base(self, fullname, abiflags)
    if _tree_of(getattr(self.locator, "_py_file", None)) is None:     # not sphv's, nor a tracked tree's
        return base
    return f"{base}.inline-{INLINE}"


if INLINE != "always" and getattr(caching.CacheImpl.get_filename_base, "__module__", "") != __name__:
    caching.CacheImpl.get_filename_base = _get_filename_base
