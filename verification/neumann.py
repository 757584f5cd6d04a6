"""Neumann similarity solutions of the 1D Stefan problem (REFERENCES.md section 2; Carslaw & Jaeger
1959 §11.2, Crank 1984 ch. 3), solved here with scipy's brentq, independently of sphv.

Geometry: a wall at x = 0 held at T_w, the growing phase next to it, the front at
s(t) = 2 lambda sqrt(alpha_g t) with alpha_g the diffusivity of the growing phase.
"""
from __future__ import annotations

from dataclasses import dataclass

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


def lambda_one_phase(ste: float) -> float:
    """lambda e^(lambda^2) erf(lambda) = Ste / sqrt(pi)."""
    return brentq(lambda l: l * np.exp(l * l) * erf(l) - ste / np.sqrt(np.pi), 1e-12, 10.0, xtol=1e-15, rtol=1e-15)


def lambda_two_phase(grow: Phase, other: Phase, L: float, T_w: float, T_m: float, T_0: float) -> float:
    """Two-phase Neumann: the phase next to the wall (``grow``) grows into ``other`` initially at T_0.
    Works for solidification (T_w < T_m < T_0) and melting (T_w > T_m > T_0)."""
    ste_g = grow.c * abs(T_m - T_w) / L
    ratio = np.sqrt(grow.alpha / other.alpha)
    coef = (other.k * np.sqrt(grow.alpha)) / (grow.k * np.sqrt(other.alpha)) * grow.c * abs(T_0 - T_m) / L

    def g(l):
        return (ste_g * np.exp(-l * l) / erf(l) - coef * np.exp(-l * l * ratio ** 2) / erfc(l * ratio)
                - l * np.sqrt(np.pi))
    return brentq(g, 1e-9, 5.0, xtol=1e-15, rtol=1e-15)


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
