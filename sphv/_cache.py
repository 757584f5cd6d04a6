"""Numba's on-disk cache and plug-ins.

A compiled sweep that a plug-in's type went into (a kernel, an EOS, a dissipation model: sphv.pairs)
is listed in that function's cache index under the plug-in's type, so reading the index imports
the plug-in's module.  Numba 0.68 lets the import error escape (ModuleNotFoundError from inside
its cache loader, in every later run) once the plug-in is no longer importable.  Here an index
that cannot be read is a cache miss: the function is compiled again and the index rewritten
without the entries it could not read.
"""
from __future__ import annotations

import warnings

from numba.core import caching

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
