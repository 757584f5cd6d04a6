"""The small plug-in kinds the mechanics is assembled from, besides ``eos`` (sphv.eos) and
``dissipation`` (sphv.dissipation).  The ``seed`` preset (sphv.mechanics.solid) builds one of each
from its own options; a scene can name any of them instead (``physics: {density: {model: summation}}``).

* ``density``: how rho is known: ``continuity`` (drho/dt = -rho tr L, integrated: the seed's) or
  ``summation`` (rho = sum_b m_b W_ab at every evaluation; deficient at a free surface).
* ``constitutive``: the deviatoric stress of the solid: ``elastic-plastic`` (hypoelastic with the
  Jaumann rate, J2 radial return at Y0, perfectly plastic: the seed's) or ``none`` (no strength:
  the body is a fluid everywhere, its deviatoric stress viscous).
* ``viscosity``: the melt's deviatoric stress: ``newtonian`` (2 mu dev D with the material's
  viscosity: the seed's eq. 5) or ``none`` (an inviscid melt).
"""
from __future__ import annotations

import numpy as np

from ..registry import register
from .momentum import summation_density


class DensityModel:
    """``evolved``: rho is integrated from drho/dt; ``update(p, nl, mech)``: set rho before the stress."""

    evolved = True

    def update(self, p, nl, mech) -> None:
        pass


@register("density", "continuity")
class Continuity(DensityModel):
    """drho/dt = -rho tr L, integrated (the seed's)."""


@register("density", "summation")
class Summation(DensityModel):
    """rho = sum_b m_b W_ab at every evaluation (not integrated; deficient at a free surface)."""

    evolved = False

    def update(self, p, nl, mech) -> None:
        nr = p.n_real
        summation_density(p.x, p.m, nr, nl.off, nl.nbr, mech.box, mech.kernel.kid, mech.h,
                          mech.kernel.norm(mech.dim, mech.h), p.rho)
        if p.ghosts is not None and p.ghosts.n:
            p.rho[nr:] = p.rho[p.ghosts.src]


class Constitutive:
    """``strength``: the solid carries a deviatoric stress (evolved, returned to the yield surface)."""

    strength = True

    def check(self, G, materials) -> None:
        pass


@register("constitutive", "elastic-plastic")
class ElasticPlastic(Constitutive):
    """Hypoelastic (Jaumann rate) with von Mises J2 radial return at Y0, perfectly plastic (the seed's)."""

    def check(self, G, materials) -> None:
        from ..errors import InputError
        if np.any(G <= 0):
            bad = next(m for m, g in zip(materials, G) if g <= 0)
            raise InputError("an elastic-plastic solid needs a shear_modulus", file=getattr(bad, "source", None),
                             key="shear_modulus", unit="Pa")


@register("constitutive", "none")
class NoStrength(Constitutive):
    """No strength: a fluid everywhere (its deviatoric stress is the viscosity's)."""

    strength = False


class Viscosity:
    def mu(self, materials) -> np.ndarray:
        """The dynamic viscosity of each material's melt, Pa s."""
        raise NotImplementedError


@register("viscosity", "newtonian")
class Newtonian(Viscosity):
    """2 mu dev(D) in the melt with the material's viscosity (the seed's eq. 5)."""

    def mu(self, materials) -> np.ndarray:
        return np.array([m.viscosity or 0.0 for m in materials])


@register("viscosity", "none")
class Inviscid(Viscosity):
    """An inviscid melt (mu = 0)."""

    def mu(self, materials) -> np.ndarray:
        return np.zeros(len(materials))
