"""Geometry (registry kind ``geometry``): chosen once per scene, it supplies what depends on the
coordinates rather than on the physics.

* ``dim`` and ``box``: the dimension that picks the compiled sweeps (sphv.pairs) and the periods;
* ``volume(p)``: particle volume weights, V = m / rho (the masses come from the particle set,
  m = rho V; in axisymmetric (r, z) coordinates the ring's, m = rho 2 pi r A, so energy budgets and
  splat measures need no formula of their own);
* ``pair_density(p)`` and ``ring_radius(p)``: what the pair sweeps take for rho (rho, or the areal
  density 2 pi r rho) and the ring radii of their ring weights (None in Cartesian coordinates);
* ``source_terms(p)``: per-particle terms added after the pair sweep (none; the (r, z) hoop terms
  belong to the modules, which own the fields: sphv.mechanics.solid.Mechanics._hoop);
* ``mirrors``: the symmetry planes whose mirror ghosts it needs (the axis r = 0 will reuse them);
* ``radius(x)``: distance from the impact axis (the spread of a splat).

The solver builds a :class:`Cartesian` from its ``symmetry`` planes when it is given none, and
hands it to every module (``module.geometry``) before ``allocate``.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .pairs import box_of
from .registry import register


@njit(parallel=True, cache=True)
def _ring_weights(x, rho, sig, src, nr, with_sig):
    """(eta, ring, sig_s): eta = 2 pi r rho with r its real root's radius (a ghost's src), ring = |x[0]|
    of every particle, and (``with_sig``) sig_s = sigma 2 pi ring; NumPy's operations in its order."""
    n = x.shape[0]
    eta = np.empty(n)
    ring = np.empty(n)
    sig_s = np.empty((n if with_sig else 0, 6))
    for i in prange(n):
        r = abs(x[i, 0])
        ring[i] = r
        root = abs(x[src[i - nr], 0]) if i >= nr else r
        eta[i] = 2.0 * np.pi * root * rho[i]
        if with_sig:
            w = 2.0 * np.pi * r
            for k in range(6):
                sig_s[i, k] = sig[i, k] * w
    return eta, ring, sig_s


class _Geometry:
    """What every geometry shares: volumes from the particles' own masses and densities."""

    def volume(self, p, n: int | None = None) -> np.ndarray:
        """Particle volumes m / rho of the first ``n`` (default: the real) particles (an (r, z) ring's
        volume with its ring mass)."""
        n = p.n_real if n is None else n
        return p.m[:n] / p.rho[:n]

    def source_terms(self, p) -> None:
        """Terms added after the pair sweep: none (the (r, z) hoop terms belong to the modules)."""


@register("geometry", "cartesian")
class Cartesian(_Geometry):
    """Cartesian coordinates in 1, 2 (plane strain) or 3 dimensions, with optional symmetry planes."""

    name = "cartesian"

    def __init__(self, dim: int, domain=None, symmetry=()):
        from .neighbours import Domain
        if dim not in (1, 2, 3):
            raise ValueError(f"a Cartesian geometry has 1, 2 or 3 dimensions, not {dim}")
        self.dim = int(dim)
        self.domain = domain or Domain.open()
        self.box = box_of(self.domain.length, self.dim)
        self.mirrors = list(symmetry)

    def particle_volume(self, x, dx: float):
        """The volume of a lattice particle of spacing ``dx`` (m^dim), for building a particle set."""
        return dx ** self.dim

    def ring_radius(self, p):
        """None: no ring weights (the sweeps' compile-time switch; see Axisymmetric)."""
        return None

    def pair_density(self, p) -> np.ndarray:
        """The density the pair sweeps take: rho itself."""
        return p.rho

    def radius(self, x) -> np.ndarray:
        """Distance from the impact axis (the last coordinate is the axis direction): the lateral
        coordinates' norm (|x| in 2D)."""
        x = np.asarray(x, float)
        return np.linalg.norm(x[:, :self.dim - 1], axis=1)


@register("geometry", "axisymmetric")
class Axisymmetric(_Geometry):
    """Axisymmetric (r, z) coordinates: 2D particles in the half-plane r = x[0] >= 0, z = x[1] the axis
    direction, each standing for its ring (mass m = 2 pi r rho dA, so every budget, sum m e or
    sum m v^2 / 2, is the 3D body's).

    The pair sweeps run in 2D on the *ring-weighted* fields (docs/references.md §10c; García-Senz et al.
    2012, Omang et al. 2006): a module that supports the geometry passes

    * the areal density ``eta = 2 pi r rho`` where a Cartesian sweep takes rho, so that the volume
      weight m_b / eta_b is the particle's area dA_b (a ghost's from its real root's radius);
    * ``ring_radius(p)``, the radius r_b >= 0 of every particle (a ghost behind the axis has its
      root's), for the terms whose flux crosses a ring: a pair's conductance is 2 pi (r_a + r_b) / 2
      times its 2D one, symmetric in a and b, so each pair, a particle and a ghost of another
      included, exchanges m_a de_a = -m_b de_b.  (The signed radius, a weight linear through the
      axis, was tried: it breaks that symmetry for the pairs across the axis, and an insulated sphere
      lost 8e-6 of its energy in 29 steps, with the same error: A1's errors sit at the surface, not
      the axis.)  The mechanics' stress term does use the signed radius, in its r-row only, with the
      work that this adds booked in the energy equation (sphv.mechanics.momentum.momentum_sweep):
      there the kink of |r| left a uniform pressure pushing the axis particles.

    The axis is a mirror (Symmetry(0, 0, 'lo'), the symmetry-plane machinery): scalars even, v_r odd.
    Further mirrors (z = const) may be given.
    """

    dim = 2
    name = "axisymmetric"

    def __init__(self, domain=None, symmetry=()):
        from .boundaries import Symmetry
        from .neighbours import Domain
        self.domain = domain or Domain.open()
        if len(self.domain.periodic) and self.domain.periodic[0]:
            raise ValueError("the radial direction of an axisymmetric geometry cannot be periodic")
        self.box = box_of(self.domain.length, 2)
        planes = [s for s in symmetry if s.axis != 0]
        self.mirrors = [Symmetry(0, 0.0, "lo"), *planes]

    @staticmethod
    def ring_volume(x, area) -> np.ndarray:
        """The ring volume 2 pi r dA of particles at (r, z) = ``x`` with cross-section ``area`` (m^2)."""
        return 2.0 * np.pi * np.asarray(x, float)[:, 0] * area

    def particle_volume(self, x, dx: float) -> np.ndarray:
        """The ring volume 2 pi r dx^2 of lattice particles at (r, z) = ``x`` (m^3)."""
        return self.ring_volume(x, dx * dx)

    def ring_radius(self, p) -> np.ndarray:
        """Radius |x[0]| of every particle, real and ghost (a mirror ghost behind the axis has its
        root's radius)."""
        return np.abs(p.x[:, 0])

    def pair_density(self, p) -> np.ndarray:
        """eta = 2 pi r rho of every particle, r the radius of its real root (a mirror ghost's volume
        weight m / eta is then its root's area dA)."""
        return self.ring_weighted(p)[0]

    def ring_weighted(self, p, sig=None):
        """(pair_density, ring_radius, sig * 2 pi ring or None) in one compiled pass (the mechanics' sums
        take all three at every evaluation)."""
        src = p.ghosts.src if p.ghosts is not None and p.ghosts.n else np.zeros(0, np.int64)
        if p.n > p.n_real and src.size != p.n - p.n_real:
            raise ValueError("every particle beyond the real ones must be a ghost with a root")
        eta, ring, sig_s = _ring_weights(p.x, p.rho, p.rho[:, None] if sig is None else sig, src, p.n_real,
                                         sig is not None)
        return eta, ring, (sig_s if sig is not None else None)

    def radius(self, x) -> np.ndarray:
        """Distance from the axis: r = x[0]."""
        return np.abs(np.asarray(x, float)[:, 0])
