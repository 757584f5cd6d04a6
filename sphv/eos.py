"""Equations of state P(rho, e) (registry kind ``eos``), DualSPHysics-style: one pure numba function
over a per-material constants row, selected by an integer kind inside jitted loops.

    linear         P = K (rho/rho0 - 1)                                c^2 = K / rho0
    tait           P = B ((rho/rho0)^gamma - 1),  B = rho0 c0^2/gamma   c^2 = c0^2 (rho/rho0)^(gamma-1)
    mie-gruneisen  eta = 1 - rho0/rho;  P_H = rho0 c0^2 eta/(1 - s eta)^2 (eta > 0), rho0 c0^2 eta (eta <= 0)
                   P = P_H (1 - Gamma0 eta / 2) + Gamma0 rho0 de      (docs/references.md §6; Gamma rho = Gamma0 rho0)

``de`` is the specific internal energy above the particle's initial state (so a body starts at zero
pressure whatever its temperature; thermal expansion is not modelled).  Constants row layout:
[kind, rho0, a, b, c] with (K) for linear, (c0, gamma) for tait, (c0, s, Gamma0) for mie-gruneisen.

Jitted loops call the generic ``pressure(model, c, rho, de)`` and ``sound_speed(model, c, rho, de)``,
overloaded on the type of ``model``: sphv's own EOS pass the integer 0 and dispatch on the row's
kind; a plug-in EOS (a package's file, no edit here) sets ``model`` to an instance of its own
named-tuple class and overloads both functions for that type (see ``tests/plugins_demo.py``).
"""
from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.extending import overload

from .errors import InputError
from .registry import Param, register
from .jit import INLINE

LINEAR, TAIT, MIE_GRUNEISEN = 0, 1, 2


@njit(cache=True, inline=INLINE)
def _hugoniot(c, rho):
    """Mie-Gruneisen reference curve: eta = 1 - rho0/rho, P_H(eta) and dP_H/deta."""
    rho0, c0, s = c[1], c[2], c[3]
    eta = 1.0 - rho0 / rho
    k0 = rho0 * c0 * c0
    if eta > 0.0:
        d = 1.0 - s * eta
        return eta, k0 * eta / (d * d), k0 * (1.0 + s * eta) / (d * d * d)
    return eta, k0 * eta, k0


@njit(cache=True, inline=INLINE)
def eos_pressure(c, rho, de):
    kind = int(c[0])
    rho0 = c[1]
    if kind == LINEAR:
        return c[2] * (rho / rho0 - 1.0)
    if kind == TAIT:
        c0, gam = c[2], c[3]
        return rho0 * c0 * c0 / gam * ((rho / rho0) ** gam - 1.0)
    g0 = c[4]
    eta, ph, _ = _hugoniot(c, rho)
    return ph * (1.0 - 0.5 * g0 * eta) + g0 * rho0 * de


@njit(cache=True, inline=INLINE)
def eos_sound_speed(c, rho, de):
    """Adiabatic sound speed (dP/drho at constant entropy, with the Gruneisen term), m/s."""
    kind = int(c[0])
    rho0 = c[1]
    if kind == LINEAR:
        return np.sqrt(c[2] / rho0)
    if kind == TAIT:
        return c[2] * (rho / rho0) ** (0.5 * (c[3] - 1.0))
    c0, g0 = c[2], c[4]
    # dP/drho at constant de, plus (P / rho^2) dP/de (the isentropic correction)
    eta, ph, dph = _hugoniot(c, rho)
    deta = rho0 / (rho * rho)
    dp_drho = (dph * (1.0 - 0.5 * g0 * eta) - 0.5 * g0 * ph) * deta
    p = eos_pressure(c, rho, de)
    c2 = dp_drho + p / (rho * rho) * g0 * rho0
    return np.sqrt(max(c2, 0.01 * c0 * c0))


def pressure(model, c, rho, de):
    """P(rho, de) of the EOS ``model`` with the material row ``c`` (Pa); jitted: the overloads."""
    return _eval_p(model, np.asarray(c, float), float(rho), float(de))


def sound_speed(model, c, rho, de):
    """Sound speed (m/s) of the EOS ``model`` with the material row ``c``; jitted: the overloads."""
    return _eval_c(model, np.asarray(c, float), float(rho), float(de))


@overload(pressure, inline=INLINE)
def _ov_pressure(model, c, rho, de):
    if isinstance(model, types.Integer):
        return lambda model, c, rho, de: eos_pressure(c, rho, de)


@overload(sound_speed, inline=INLINE)
def _ov_sound_speed(model, c, rho, de):
    if isinstance(model, types.Integer):
        return lambda model, c, rho, de: eos_sound_speed(c, rho, de)


@njit(cache=True)
def _eval_p(model, c, rho, de):
    return pressure(model, c, rho, de)


@njit(cache=True)
def _eval_c(model, c, rho, de):
    return sound_speed(model, c, rho, de)


class EOS:
    """A registered EOS: ``constants(material)`` builds the row the jitted functions read, ``model``
    selects the jitted pressure and sound speed (0: sphv's own, by the row's kind)."""

    kind = -1
    model = 0

    def constants(self, material) -> np.ndarray:
        raise NotImplementedError

    def pressure(self, material, rho, de=0.0):
        c = self.constants(material)
        return np.vectorize(lambda r, e: pressure(self.model, c, r, e))(rho, de)

    def sound_speed(self, material, rho, de=0.0):
        c = self.constants(material)
        return np.vectorize(lambda r, e: sound_speed(self.model, c, r, e))(rho, de)


def _need(material, key, why):
    v = getattr(material, key)
    if v is None:
        from .materials import PROPERTIES
        raise InputError(f"the {why} EOS needs it", file=getattr(material, "source", None), key=key,
                         unit=PROPERTIES[key].unit)
    return v


@register("eos", "linear", params=[Param("bulk_modulus", "material", "Pa",
                                         "from the material's bulk_modulus, else K = E G / (3 (3 G - E))",
                                         kind="float", choices=("material",), low=0.0, low_open=True,
                                         why="a non-positive bulk modulus gives no sound speed")])
class Linear(EOS):
    """Linear (acoustic) EOS P = K (rho/rho0 - 1)."""

    kind = LINEAR

    def __init__(self, bulk_modulus="material"):
        self.bulk_modulus = None if bulk_modulus == "material" else float(bulk_modulus)

    def constants(self, m):
        K = self.bulk_modulus if self.bulk_modulus is not None else m.bulk_modulus
        if K is None:
            E, G = _need(m, "youngs_modulus", "linear"), _need(m, "shear_modulus", "linear")
            if not 3 * G > E:
                raise InputError(f"E = {E:.3g} Pa and G = {G:.3g} Pa give no positive bulk modulus (need 3G > E)",
                                 file=m.source, key="shear_modulus", unit="Pa")
            K = E * G / (3.0 * (3.0 * G - E))
        return np.array([LINEAR, m.density, K, 0.0, 0.0])


@register("eos", "tait", params=[Param("gamma", 7.0, "1", "stiffness exponent", low=0.0, low_open=True,
                                       why="P = B ((rho/rho0)^gamma - 1) must rise with density (B > 0 needs gamma > 0)")])
class Tait(EOS):
    """Tait / stiffened EOS P = B ((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma."""

    kind = TAIT

    def __init__(self, gamma=7.0):
        self.gamma = float(gamma)

    def constants(self, m):
        return np.array([TAIT, m.density, _need(m, "sound_speed", "tait"), self.gamma, 0.0])


@register("eos", "mie-gruneisen")
class MieGruneisen(EOS):
    """Mie-Gruneisen with a linear U_s-u_p Hugoniot (c0, s, Gamma0 from the material)."""

    kind = MIE_GRUNEISEN

    def constants(self, m):
        return np.array([MIE_GRUNEISEN, m.density, _need(m, "sound_speed", "mie-gruneisen"),
                         _need(m, "hugoniot_slope", "mie-gruneisen"), _need(m, "gruneisen", "mie-gruneisen")])
