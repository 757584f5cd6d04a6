"""Surface tension (registry kind ``surface_tension``): the capillary force on the melt's free surface.

A model is a plug-in class (subclass of :class:`SurfaceTension`) that the mechanics calls once per
evaluation, after its momentum sweep: ``apply(p, nl, mech, liquid)`` adds the capillary acceleration
of the real particles to ``dvdt`` and keeps it in ``a_st``.  (A surface stress in the symmetric
momentum equation, T = sigma (|n| I - n n / |n|) delta (Lafaurie et al. 1994), would make momentum
exact, but it is a tension along the surface, and on a free surface it clumps the surface particles:
SPH's tensile instability; tried on T1, the static drop's parasitic current reached twice the
capillary velocity.)

``liquid`` (int8 over real particles and ghosts) marks the particles that feel it: the melt (a
phase model's label; in a scene without strength, every particle), of a material with a
``surface_tension``.  A particle that crystallizes stops feeling it.

Energy.  The mechanics integrates a surface energy per unit mass ``e_st`` beside e, with the rate
minus the capillary power, -a_st . v, and adds sum m e_st to the total energy: kinetic + internal +
surface is then conserved to the integrator's error for a conservative force, and the energy error
stays meaningful with surface tension on.

* ``none``: no surface tension (the seed's: it names this as its main limitation).
* ``csf``: continuum surface force for a free surface (Morris 2000; Brackbill et al. 1992), the
  normal from the particle concentration, a reliable-normal filter, the curvature from the
  divergence of the filtered unit normal (sphv.surface_tension.csf).
* ``pairwise``: a cohesive pair force with a compact potential (Tartakovsky & Meakin 2005), its
  strength derived from sigma for the kernel's support and the lattice (sphv.surface_tension.pairwise).

In the contact of the melt with a solid (the substrate, crystallized melt) no model puts a force:
the concentration counts every particle (csf), the cohesion acts on every pair with a melt
particle in it (pairwise), so the solid continues the melt and the contact line is left to the
flow (no wetting model; the contact angle is not imposed).
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ..registry import register


class SurfaceTension:
    """The surface-tension protocol.  ``active``: whether ``apply`` does anything (a scene without
    one pays nothing).  ``geometries``: the geometries it supports (the mechanics refuses others,
    naming the model).  An active model sets ``sigma`` (N/m per material) in ``setup``."""

    active = False
    geometries = ("cartesian", "axisymmetric")
    name = "none"

    def setup(self, mech, materials) -> None:
        """Once, when the mechanics is built: the materials' sigma (N/m) and whatever is derived from
        the kernel and h."""

    def allocate(self, p, mech) -> None:
        pass

    def apply(self, p, nl, mech, liquid) -> None:
        """Add the capillary acceleration of the real particles to ``p["dvdt"]`` and store it in
        ``p["a_st"]``."""

    def dt_parts(self, p, mech) -> dict:
        """Its time-step limits, by name (s): the capillary one of an active model."""
        return {"capillary": capillary_dt(p, mech, self.sigma)} if self.active else {}

    def describe(self) -> dict:
        return {"model": self.name}


@register("surface_tension", "none")
class NoSurfaceTension(SurfaceTension):
    """No surface tension: the seed's (a free surface carries no capillary force)."""


@njit(cache=True)
def _grow(mask, n_real, off, nbr, src):
    """mask (real rows) with every listed neighbour of a marked row added; a mirror ghost marks its real
    source, whose values it copies (sync_mirrors)."""
    out = mask.copy()
    for i in range(n_real):
        if mask[i]:
            for p in range(off[i], off[i + 1]):
                j = nbr[p]
                out[j if j < n_real else src[j - n_real]] = True
    return out


def melt_halo(liquid, n_real, off, nbr, src):
    """(melt rows, melt and neighbour rows, and one support further), int64 indices of the real
    particles: where a surface-tension model's force acts, where the curvature and the reliable weight
    it reads are needed, and where the normals they read are needed.  The CSF sweeps run over these
    only (each particle's sums are the same as over all rows, bit for bit), so a scene pays for the
    melt, not for the substrate under it (96 % of the preview's particles)."""
    m0 = np.asarray(liquid[:n_real]) != 0
    m1 = _grow(m0, n_real, off, nbr, src)
    m2 = _grow(m1, n_real, off, nbr, src)
    return np.flatnonzero(m0), np.flatnonzero(m1), np.flatnonzero(m2)


def material_sigma(materials) -> np.ndarray:
    """Each material's surface tension, N/m (0 where the file gives none)."""
    return np.array([float(getattr(m, "surface_tension", None) or 0.0) for m in materials])


def capillary_dt(p, mech, sigma) -> float:
    """Brackbill et al.'s (1992) capillary limit 0.25 sqrt(rho h^3 / (2 pi sigma)) (s), over the
    materials with a surface tension (the fastest capillary wave a spacing h can carry)."""
    nr = p.n_real
    sig = sigma[p.mat[:nr]]
    on = sig > 0
    if not on.any():
        return np.inf
    return 0.25 * float(np.sqrt(np.min(p.rho[:nr][on] / sig[on]) * mech.h ** 3 / (2.0 * np.pi)))


def lattice_spacing(p, mech) -> float:
    """The particle spacing of the scene: the median over real particles of (particle volume)^(1/d),
    the volume in the pair sums' measure (the area m / eta in (r, z))."""
    nr = p.n_real
    rho = mech.geometry.pair_density(p)[:nr] if mech.axisymmetric else p.rho[:nr]
    return float(np.median((p.m[:nr] / rho) ** (1.0 / mech.dim)))


from . import balanced, csf, pairwise  # noqa: E402,F401  (registers sphv's own models)
