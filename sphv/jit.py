"""How sphv's pair terms are compiled into its sweeps: ``INLINE``, numba's ``inline=`` option of every
small jitted function and overload that a sweep calls (kernel, EOS, pair terms, dissipation models).

``"always"`` (the default): numba inlines them into each sweep at its IR level, before LLVM sees the
sweep.  That is what the benchmarks measure and what ``sphv run`` uses: on the half-pair momentum sweep
it is 8-19 % faster than ``"never"`` (``benchmarks.ab_half``, 1 thread, 2026-12-18: Taylor bar 1.14,
quarter 3D 1.09, (r, z) 1.19 the time with ``"never"``), and it costs compile time: numba re-types every
inlined body at every call site, so one sweep specialisation takes 3-4 x longer to compile (the half-pair
property test, 8 sweep compiles from an empty cache: 205 s against 60 s).  Inlining only the leaves (kernel,
pair geometry, EOS) and calling the terms compiled it in 84 s but left the sweep at 1.22 / 1.085 / 1.19 the
time: the speed is in inlining the terms themselves.

``"never"``: each term is compiled once as its own function and called (LLVM still inlines what it
judges small).  The results are the same bits: no sphv loop may reassociate floating point (no
fastmath), so where the arithmetic is lowered does not change it (``benchmarks.bitcheck`` gives the
same output for its 15 scenes either way; ``tests/test_jit_flavours.py`` compares the two flavours'
sweeps in every test run).  The test suite compiles this flavour (``tests/conftest.py``): it compiles
about 80 sweep specialisations, and each would otherwise dominate its test's time.

Chosen by the environment variable ``SPHV_INLINE`` (``always`` | ``never``) before sphv is imported.
Each flavour keeps its own numba cache files (``sphv._cache``), so switching never loads the other's
machine code and never evicts it.
"""
from __future__ import annotations

import os
import warnings

FLAVOURS = ("always", "never")


def _flavour() -> str:
    value = os.environ.get("SPHV_INLINE", "always").strip().lower() or "always"
    if value not in FLAVOURS:
        warnings.warn(f"environment variable SPHV_INLINE={value!r}: expected one of {', '.join(FLAVOURS)}; "
                      "using 'always'", stacklevel=2)
        return "always"
    return value


#: numba's ``inline=`` for sphv's terms: ``"always"`` (default) or ``"never"`` (SPHV_INLINE)
INLINE = _flavour()
