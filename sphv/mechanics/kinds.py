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
from numba import njit, prange

from ..registry import Param, register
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
    """``strength``: the solid carries a deviatoric stress (evolved, returned to the yield surface);
    ``yield_stress(p, mech, n)``: the flow stress of each of the first n particles, Pa (read at the
    start of the return: explicit in the plastic strain, the strain rate and the temperature)."""

    strength = True

    def check(self, G, materials) -> None:
        pass

    def setup(self, materials) -> None:
        pass

    def yield_stress(self, p, mech, n) -> np.ndarray:
        return mech.Y[p.mat[:n]]


@register("constitutive", "elastic-plastic")
class ElasticPlastic(Constitutive):
    """Hypoelastic (Jaumann rate) with von Mises J2 radial return at Y0, perfectly plastic (the seed's)."""

    def check(self, G, materials) -> None:
        from ..errors import InputError
        if np.any(G <= 0):
            bad = next(m for m, g in zip(materials, G) if g <= 0)
            raise InputError("an elastic-plastic solid needs a shear_modulus", file=getattr(bad, "source", None),
                             key="shear_modulus", unit="Pa")


@njit(parallel=True, cache=True)
def johnson_cook_flow_stress(mat, eps_p, L, T, A, B, nexp, C, rate0, m, T0, Tm, n, out):
    """sigma_y = (A + B eps_p^n)(1 + C ln(rate / rate0))(1 - T*^m), T* = (T - T0) / (Tm - T0) in [0, 1]
    (Johnson & Cook 1983), the rate the equivalent strain rate sqrt(2/3 D':D') of L, its factor never
    below 1 (no softening under the reference rate)."""
    for i in prange(n):
        k = mat[i]
        Dxx, Dyy, Dzz = L[i, 0], L[i, 4], L[i, 8]
        t3 = (Dxx + Dyy + Dzz) / 3.0
        dxy = 0.5 * (L[i, 1] + L[i, 3])
        dxz = 0.5 * (L[i, 2] + L[i, 6])
        dyz = 0.5 * (L[i, 5] + L[i, 7])
        dd = (Dxx - t3) ** 2 + (Dyy - t3) ** 2 + (Dzz - t3) ** 2 + 2.0 * (dxy * dxy + dxz * dxz + dyz * dyz)
        rate = np.sqrt(2.0 / 3.0 * dd)
        fr = 1.0
        if C[k] > 0.0 and rate > rate0[k]:
            fr = 1.0 + C[k] * np.log(rate / rate0[k])
        ts = (T[i] - T0[k]) / (Tm[k] - T0[k])
        ft = 1.0
        if ts >= 1.0:
            ft = 0.0
        elif ts > 0.0:
            ft = 1.0 - ts ** m[k]
        fh = A[k]
        if B[k] > 0.0 and eps_p[i] > 0.0:
            fh = A[k] + B[k] * eps_p[i] ** nexp[k]
        out[i] = fh * fr * ft


@register("constitutive", "johnson-cook", params=[
    Param("hardening", True, "1", "strain hardening B eps_p^n (from the material's jc_hardening, jc_hardening_exponent)"),
    Param("rate", True, "1", "strain-rate factor 1 + C ln(rate / rate0) (jc_rate, jc_reference_strain_rate)"),
    Param("softening", True, "1", "thermal softening 1 - T*^m (jc_softening, jc_reference_temperature, "
                                  "melting_temperature)"),
    Param("default_softening", None, "1", "m for a material whose file gives no jc_softening (null: such a "
                                          "material does not soften)", kind="float", optional=True, low=0.0,
          low_open=True, why="1 - T*^m falls from 1 at T0 to 0 at the melting point only for m > 0"),
])
class JohnsonCook(Constitutive):
    """Johnson & Cook (1983) flow stress with J2 radial return: (A + B eps^n)(1 + C ln rate*)(1 - T*^m); A is yield_stress."""

    def __init__(self, hardening=True, rate=True, softening=True, default_softening=None):
        self.hardening, self.rate, self.softening = bool(hardening), bool(rate), bool(softening)
        self.default_softening = None if default_softening is None else float(default_softening)

    def check(self, G, materials) -> None:
        ElasticPlastic().check(G, materials)

    def setup(self, materials) -> None:
        def get(m, key, default):
            v = getattr(m, key, None)
            return default if v is None else float(v)
        self.A = np.array([get(m, "yield_stress", np.inf) for m in materials])
        self.B = np.array([get(m, "jc_hardening", 0.0) if self.hardening else 0.0 for m in materials])
        self.nexp = np.array([get(m, "jc_hardening_exponent", 1.0) for m in materials])
        self.C = np.array([get(m, "jc_rate", 0.0) if self.rate else 0.0 for m in materials])
        self.rate0 = np.array([get(m, "jc_reference_strain_rate", 1.0) for m in materials])
        self.T0 = np.array([get(m, "jc_reference_temperature", 300.0) for m in materials])
        Tm, ms = [], []
        for m in materials:
            mm = get(m, "jc_softening", self.default_softening if self.default_softening is not None else np.nan)
            tm = getattr(m, "melting_temperature", None)
            soft = self.softening and np.isfinite(mm) and tm is not None
            Tm.append(float(tm) if soft else np.inf)
            ms.append(mm if soft else 1.0)
        self.Tm, self.m = np.array(Tm), np.array(ms)

    def yield_stress(self, p, mech, n) -> np.ndarray:
        out = np.empty(n)
        T = p["T"] if "T" in p else np.full(n, 300.0)
        johnson_cook_flow_stress(p.mat, p["eps_p"], p["L"], T, self.A, self.B, self.nexp, self.C, self.rate0,
                                 self.m, self.T0, self.Tm, n, out)
        return out


@register("constitutive", "none")
class NoStrength(Constitutive):
    """No strength: a fluid everywhere (its deviatoric stress is the viscosity's)."""

    strength = False


class Viscosity:
    #: False: the viscous stress 2 mu dev D is part of sigma (two passes: D from one sweep, its divergence in
    #: the next); True: a pair term of the momentum sweep (sphv.mechanics.momentum._viscous_pair)
    pairwise = False

    def mu(self, materials) -> np.ndarray:
        """The dynamic viscosity of each material's melt, Pa s."""
        raise NotImplementedError


@register("viscosity", "newtonian")
class Newtonian(Viscosity):
    """2 mu dev(D) in the melt with the material's viscosity (the seed's eq. 5)."""

    def mu(self, materials) -> np.ndarray:
        return np.array([m.viscosity or 0.0 for m in materials])


@register("viscosity", "pairwise")
class PairwiseNewtonian(Newtonian):
    """The same Newtonian melt (2 mu dev D, zero bulk viscosity) with its Laplacian part div(mu grad v)
    as a pair term (Morris, Fox & Zhu 1997; sphv.mechanics.momentum._viscous_pair) and the rest,
    (mu/3) tr(D) I, in the stress: the Laplacian in one sweep instead of the stress's two, so its
    modal error is the kernel's second moment's (decay rate of the Taylor-Green mode at 50 particles a
    wavelength: -0.3 % against -1.4 %), and its heating is >= 0 pair by pair.  Cartesian geometries
    only (the (r, z) hoop term -mu v_r / r^2 is not in it)."""

    pairwise = True


@register("viscosity", "none")
class Inviscid(Viscosity):
    """An inviscid melt (mu = 0)."""

    def mu(self, materials) -> np.ndarray:
        return np.zeros(len(materials))
