"""The pair engine: the geometry of one pair, computed once, and the conventions that let pair terms
compose at compile time.

**Dimension.**  A sweep receives ``box``, a tuple of one period per dimension (0.0: open), made by
:func:`box_of`.  Its length is part of the compiled signature, so ``len(box)`` is a compile-time
constant: each sweep is compiled once per dimension, and a 1D or 2D compile never touches the
separation's and the kernel gradient's unused components (the terms guard them with
``if len(box) >= 2`` / ``== 3``, branches LLVM removes).  Velocities, forces and stresses keep
their three components in every dimension (a 1D bar can carry a transverse shear wave, a 2D body
an anti-plane one): only the gradient's columns beyond the dimension are dropped.  Skipping a
product with an exactly zero gradient component leaves every sum unchanged, bit for bit.

**Terms.**  A pair term is a small ``@njit(inline=INLINE)`` function (:mod:`sphv.jit`) of one pair (i, j) that
receives the shared geometry from :func:`separation` (x_ij, r^2) and the kernel factor, and returns
its contribution; a sweep adds the contributions of the terms it is given.  A term's data travel
as one argument, a named tuple; a term that is off is passed as ``None`` and numba prunes its
branch when it compiles that signature (each combination of terms is its own compile, and all stay
cacheable, since their types are static).  Interchangeable models of one kind (the dissipation:
Monaghan's artificial viscosity, a Riemann solver) are one generic function, overloaded on the
type of the model's named tuple (``numba.extending.overload``), so a new model is a new file with
its named tuple and its overload: the sweep does not change.

**Gather only.**  Particle i writes only to i, so the result does not depend on the thread count.
"""
from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.extending import overload

from .neighbours import _min_image
from .jit import INLINE


def box_of(length, dim: int) -> tuple:
    """The sweep's ``box``: the periods of the first ``dim`` axes (0.0 where open), a tuple of floats."""
    return tuple(float(v) for v in np.asarray(length, float)[:dim])


@njit(cache=True, inline=INLINE)
def period(box, a):
    """The period of axis ``a`` (0.0 beyond the dimension; an index that is not a literal, so a
    branch that is never taken still types)."""
    return box[a] if a < len(box) else 0.0


@njit(cache=True, inline=INLINE)
def separation(x, i, j, box):
    """(d0, d1, d2, r2): x_i - x_j (minimum image in a periodic box) and its square length; the
    components beyond the dimension are 0.0 and never computed."""
    d0 = _min_image(x[i, 0] - x[j, 0], box[0])
    d1 = 0.0
    d2 = 0.0
    r2 = d0 * d0
    if len(box) >= 2:
        d1 = _min_image(x[i, 1] - x[j, 1], period(box, 1))
        r2 += d1 * d1
    if len(box) == 3:
        d2 = _min_image(x[i, 2] - x[j, 2], period(box, 2))
        r2 += d2 * d2
    return d0, d1, d2, r2


# --- ring weights of axisymmetric (r, z) sweeps (sphv.geometry.Axisymmetric) -------------------------
# Generic functions overloaded on the type of ``ring``: None (Cartesian) compiles to the constant 1,
# an array of ring radii to the weight, so a Cartesian sweep pays nothing (a None inside a named tuple
# is not pruned by numba's dead-branch pass; an overload on its type is).

def ring_factor(ring, i, j):
    """The pair's ring factor pi (r_i + r_j) (2 pi times the mean radius), or 1 without rings."""
    if ring is None:
        return 1.0
    return np.pi * (ring[i] + ring[j])


def ring_circumference(ring, i):
    """2 pi r_i, or 1 without rings."""
    if ring is None:
        return 1.0
    return 2.0 * np.pi * ring[i]


@overload(ring_factor, inline=INLINE)
def _ring_factor(ring, i, j):
    if isinstance(ring, types.NoneType):
        return lambda ring, i, j: 1.0
    return lambda ring, i, j: np.pi * (ring[i] + ring[j])


@overload(ring_circumference, inline=INLINE)
def _ring_circumference(ring, i):
    if isinstance(ring, types.NoneType):
        return lambda ring, i: 1.0
    return lambda ring, i: 2.0 * np.pi * ring[i]
