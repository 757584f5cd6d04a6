"""Neumann similarity solutions of the 1D Stefan problem (docs/references.md §2; Carslaw & Jaeger
1959 §11.2, Crank 1984 ch. 3), solved here with scipy's brentq, independently of sphv.

Geometry: a wall at x = 0 held at T_w, the growing phase next to it, the front at
s(t) = 2 lambda sqrt(alpha_g t) with alpha_g the diffusivity of the growing phase.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.optimize import brentq
from scipy.special import erf, erfc


@dataclass(frozen=True)
class Phase:
    k: float
    rho: float
    c: float

    @property
    def alpha(self) -> float:
        return self.k / (self.rho * self.c)

    @property
    def effusivity(self) -> float:
        """k / sqrt(alpha) = sqrt(k rho c): what sets a contact temperature."""
        return self.k / np.sqrt(self.alpha)


def lambda_one_phase(ste: float) -> float:
    """lambda e^(lambda^2) erf(lambda) = Ste / sqrt(pi)."""
    return brentq(lambda l: l * np.exp(l * l) * erf(l) - ste / np.sqrt(np.pi), 1e-12, 10.0, xtol=1e-15, rtol=1e-15)


def _stefan_residual(grow: Phase, other: Phase, L: float, dT_w: float, dT_0: float, l: float) -> float:
    """The two-phase Stefan condition at the front s = 2 l sqrt(alpha_grow t), divided through:
    zero at the similarity solution.  dT_w = |T_m - T_w| drives the growing phase, dT_0 = |T_0 - T_m|
    the other phase's superheat (or subcooling)."""
    ratio = np.sqrt(grow.alpha / other.alpha)
    coef = (other.k * np.sqrt(grow.alpha)) / (grow.k * np.sqrt(other.alpha)) * grow.c * dT_0 / L
    return (grow.c * dT_w / L * np.exp(-l * l) / erf(l) - coef * np.exp(-l * l * ratio ** 2) / erfc(l * ratio)
            - l * np.sqrt(np.pi))


def lambda_two_phase(grow: Phase, other: Phase, L: float, T_w: float, T_m: float, T_0: float) -> float:
    """Two-phase Neumann: the phase next to the wall (``grow``) grows into ``other`` initially at T_0.
    Works for solidification (T_w < T_m < T_0) and melting (T_w > T_m > T_0)."""
    return brentq(lambda l: _stefan_residual(grow, other, L, abs(T_m - T_w), abs(T_0 - T_m), l), 1e-9, 5.0,
                  xtol=1e-15, rtol=1e-15)


@dataclass(frozen=True)
class Neumann:
    """T(x, t) and s(t) of a one- or two-phase Neumann problem."""

    grow: Phase
    other: Phase
    L: float
    T_w: float
    T_m: float
    T_0: float          # initial temperature of the other phase (T_m for the one-phase problem)
    lam: float

    @staticmethod
    def one_phase(grow: Phase, L, T_w, T_m) -> "Neumann":
        return Neumann(grow, grow, L, T_w, T_m, T_m, lambda_one_phase(grow.c * abs(T_m - T_w) / L))

    @staticmethod
    def two_phase(grow: Phase, other: Phase, L, T_w, T_m, T_0) -> "Neumann":
        return Neumann(grow, other, L, T_w, T_m, T_0, lambda_two_phase(grow, other, L, T_w, T_m, T_0))

    def front(self, t):
        return 2.0 * self.lam * np.sqrt(self.grow.alpha * np.asarray(t, float))

    def temperature(self, x, t):
        x = np.asarray(x, float)
        s = self.front(t)
        ag, ao = self.grow.alpha, self.other.alpha
        Tg = self.T_w + (self.T_m - self.T_w) * erf(x / (2 * np.sqrt(ag * t))) / erf(self.lam)
        if self.T_0 == self.T_m:
            To = np.full_like(x, self.T_m)
        else:
            r = np.sqrt(ag / ao)
            To = self.T_0 - (self.T_0 - self.T_m) * erfc(x / (2 * np.sqrt(ao * t))) / erfc(self.lam * r)
        return np.where(x < s, Tg, To)


def _interface_temperature(e_s, e_b, T_m, T_b, lam):
    """The contact temperature of the solidifying layer on the substrate: flux continuity at x = 0,
    e_b (T_i - T_b) = e_s (T_m - T_i) / erf(lambda), with e the effusivity."""
    a = e_s / erf(lam)
    return (e_b * T_b + a * T_m) / (e_b + a)


def lambda_on_substrate(solid: Phase, liquid: Phase, sub: Phase, L: float, T_m: float, T_0: float,
                        T_b: float) -> float:
    """Three-region Neumann problem: a melt at T_0 > T_m meets a semi-infinite substrate at T_b < T_m
    at x = 0, t = 0 (perfect contact); a solid layer 0 < x < s(t) = 2 lambda sqrt(alpha_s t) grows
    between them (Carslaw & Jaeger 1959 §11.2, with the wall replaced by a conducting half-space).
    Every field is self-similar, so the contact temperature T_i is constant; lambda solves the
    two-phase Stefan condition with T_w = T_i(lambda)."""
    def g(l):
        T_i = _interface_temperature(solid.effusivity, sub.effusivity, T_m, T_b, l)
        return _stefan_residual(solid, liquid, L, T_m - T_i, T_0 - T_m, l)
    return brentq(g, 1e-9, 5.0, xtol=1e-15, rtol=1e-15)


@dataclass(frozen=True)
class NeumannOnSubstrate:
    """T(x, t) (substrate x < 0, solid 0 < x < s, melt x > s) and s(t) of the three-region problem."""

    solid: Phase
    liquid: Phase
    sub: Phase
    L: float
    T_m: float
    T_0: float
    T_b: float

    @cached_property
    def lam(self) -> float:
        return lambda_on_substrate(self.solid, self.liquid, self.sub, self.L, self.T_m, self.T_0, self.T_b)

    @cached_property
    def T_i(self) -> float:
        return float(_interface_temperature(self.solid.effusivity, self.sub.effusivity, self.T_m, self.T_b, self.lam))

    def front(self, t):
        return 2.0 * self.lam * np.sqrt(self.solid.alpha * np.asarray(t, float))

    def temperature(self, x, t):
        x = np.asarray(x, float)
        lam, T_i = self.lam, self.T_i
        a_s, a_l, a_b = self.solid.alpha, self.liquid.alpha, self.sub.alpha
        nu = np.sqrt(a_s / a_l)
        Tb = self.T_b + (T_i - self.T_b) * erfc(-x / (2.0 * np.sqrt(a_b * t)))
        Ts = T_i + (self.T_m - T_i) * erf(x / (2.0 * np.sqrt(a_s * t))) / erf(lam)
        Tl = self.T_0 - (self.T_0 - self.T_m) * erfc(x / (2.0 * np.sqrt(a_l * t))) / erfc(lam * nu)
        return np.where(x < 0.0, Tb, np.where(x < self.front(t), Ts, Tl))
