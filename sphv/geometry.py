"""Geometry (registry kind ``geometry``): chosen once per scene, it supplies what depends on the
coordinates rather than on the physics.

* ``dim`` and ``box``: the dimension that picks the compiled sweeps (sphv.pairs) and the periods;
* ``volume(p)``: particle volume weights, V = m / rho in Cartesian coordinates (the masses come from
  the particle set, m = rho V); an axisymmetric (r, z) geometry will weight both with 2 pi r
  (m = rho 2 pi r A), and energy budgets and splat measures then need no formula of their own;
* ``source_terms(p)``: per-particle terms added after the pair sweep (none in Cartesian
  coordinates; the hoop terms v_r / r, (sigma_rr - sigma_tt) / (rho r), (k / r) dT/dr in (r, z));
* ``mirrors``: the symmetry planes whose mirror ghosts it needs (the axis r = 0 will reuse them);
* ``radius(x)``: distance from the impact axis (the spread of a splat).

The solver builds a :class:`Cartesian` from its ``symmetry`` planes when it is given none, and
hands it to every module (``module.geometry``) before ``allocate``.
"""
from __future__ import annotations

import numpy as np

from .pairs import box_of
from .registry import register


@register("geometry", "cartesian")
class Cartesian:
    """Cartesian coordinates in 1, 2 (plane strain) or 3 dimensions, with optional symmetry planes."""

    def __init__(self, dim: int, domain=None, symmetry=()):
        from .neighbours import Domain
        if dim not in (1, 2, 3):
            raise ValueError(f"a Cartesian geometry has 1, 2 or 3 dimensions, not {dim}")
        self.dim = int(dim)
        self.domain = domain or Domain.open()
        self.box = box_of(self.domain.length, self.dim)
        self.mirrors = list(symmetry)

    def volume(self, p, n: int | None = None) -> np.ndarray:
        """Particle volumes m / rho of the first ``n`` (default: the real) particles."""
        n = p.n_real if n is None else n
        return p.m[:n] / p.rho[:n]

    def source_terms(self, p) -> None:
        """Terms added after the pair sweep: none in Cartesian coordinates."""

    def radius(self, x) -> np.ndarray:
        """Distance from the impact axis (the last coordinate is the axis direction): the lateral
        coordinates' norm (|x| in 2D)."""
        x = np.asarray(x, float)
        return np.linalg.norm(x[:, :self.dim - 1], axis=1)
