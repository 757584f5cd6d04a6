"""Monaghan's artificial viscosity (Monaghan 1992, docs/references.md §5d) with the optional Balsara switch.

    Pi_ab = fbar_ab (-alpha cbar_ab mu_ab + beta mu_ab^2) / rhobar_ab    for approaching pairs (v_ab . x_ab < 0)
    mu_ab = h v_ab . x_ab / (r_ab^2 + 0.01 h^2)
    dv_a/dt -= sum_b m_b Pi_ab grad_a W_ab,      de_a/dt += 1/2 sum_b m_b Pi_ab v_ab . grad_a W_ab

``fbar_ab = (f_a + f_b)/2`` is the Balsara (1995) factor f = |div v| / (|div v| + |curl v| + 1e-4 c/h)
from the previous evaluation's velocity gradient (1 everywhere without the switch): 1 in
compression (shocks), near 0 in shear and rotation (the spreading melt).
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit, prange

from ..registry import Param, register
from . import Dissipation, pair_model
from . import reconstruction
from .reconstruction import RECONSTRUCTION, reconstructed_jump

#: the pair term's data: coefficients, h, the regularisation 0.01 h^2, sound speeds, Balsara factors
MonaghanAV = namedtuple("MonaghanAV", "alpha beta h eta2 cs fav Lr", defaults=(None,))


@pair_model(MonaghanAV)
def _monaghan_pair(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
    # v_ij . x_ij = -r J, J the normal jump along e_ab (reconstructed: sphv.dissipation.reconstruction)
    vr = -reconstructed_jump(model.Lr, i, j, d0, d1, d2, u0 * d0 + u1 * d1 + u2 * d2)
    # computed for every pair and selected for the approaching ones (vr < 0), not branched on: whether a
    # neighbour approaches is random from pair to pair, and the branch's mispredictions cost more than the
    # arithmetic (the half-pair sweep on the preview's state 0.933 of its time, the same bits; the Taylor bar,
    # where nearly every pair approaches, 1.01-1.02).  The divisors are positive for any pair (eta2 > 0).
    cs, fav = model.cs, model.fav
    mu = model.h * vr / (r2 + model.eta2)
    pi = (0.5 * (fav[i] + fav[j]) * (-model.alpha * 0.5 * (cs[i] + cs[j]) * mu + model.beta * mu * mu)
          / (0.5 * (rho[i] + rho[j])))
    mp = m[j] * pi
    on = vr < 0.0
    return ((-(mp * w0)) if on else 0.0, (-(mp * w1)) if on else 0.0, (-(mp * w2)) if on else 0.0,
            (-(0.5 * m[j] * pi * (u0 * w0 + u1 * w1 + u2 * w2))) if on else 0.0)


@njit(parallel=True, cache=True)
def balsara(L, cs, h, n, out):
    """Balsara (1995) switch |div v| / (|div v| + |curl v| + 1e-4 c / h) from the velocity gradient."""
    for i in prange(n):
        div = abs(L[i, 0] + L[i, 4] + L[i, 8])
        c0 = L[i, 7] - L[i, 5]
        c1 = L[i, 2] - L[i, 6]
        c2 = L[i, 3] - L[i, 1]
        curl = np.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
        out[i] = div / (div + curl + 1e-4 * cs[i] / h)


_WHY = "a negative artificial viscosity would feed energy into every compression (anti-dissipation)"


@register("dissipation", "monaghan", params=[
    Param("alpha", 1.0, "1", "linear term (shock capturing)", low=0.0, why=_WHY),
    Param("beta", 2.0, "1", "quadratic term (against interpenetration)", low=0.0, why=_WHY),
    Param("balsara", False, "1", "Balsara switch: off in shear and rotation, on in compression"),
    RECONSTRUCTION,
])
class Monaghan(Dissipation):
    """Monaghan (1992) artificial viscosity, optionally with the Balsara (1995) switch."""

    def __init__(self, alpha=1.0, beta=2.0, balsara=False, reconstruction="none"):
        self.alpha, self.beta, self.balsara = float(alpha), float(beta), bool(balsara)
        self.reconstruction = str(reconstruction)
        self._Lr = None

    def allocate(self, p) -> None:
        p.add("f_av", fill=1.0)
        reconstruction.allocate(p, self.reconstruction)

    def prepare(self, p, h: float) -> None:
        self._Lr = reconstruction.rate_copy(p, self.reconstruction)
        if self.balsara:
            balsara(p["L"], p["cs"], h, p.n, p["f_av"])

    def term(self, p, h: float, ring=None):
        """(r, z): Pi_ab over the mean areal density (eta_a + eta_b) / 2 is the ring-weighted form as it
        stands (a viscous pressure ~ rho Pi, times 2 pi r), so ``ring`` changes nothing."""
        if not (self.alpha > 0.0 or self.beta > 0.0):
            return None
        return MonaghanAV(self.alpha, self.beta, float(h), 0.01 * h * h, p["cs"], p["f_av"], self._Lr)
