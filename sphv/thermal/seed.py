"""The seed paper's conduction, eq. (12): a heat flux by the SPH gradient, then its symmetrised
divergence,

    q_a     = k_a sum_b V_b T_b grad_a W_ab                      ('plain', as written)
    q_a     = k_a sum_b V_b (T_b - T_a) grad_a W_ab              ('differenced', docs/references.md §3d)
    de_a/dt = (1/rho_a) sum_b V_b (q_a + q_b) . grad_a W_ab

The divergence is antisymmetric in a, b, so energy is exchanged pair by pair.  Known weaknesses
(the harness shows them): the plain gradient is not zero for a uniform T near a free surface; the
two-pass Laplacian has a near-null space for the 2 dx (odd-even) mode; k_a rather than an interface
mean makes the flux discontinuous at a conductivity jump.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..boundaries import update_gradient
from ..kernels import kernel_fac
from ..pairs import separation
from ..registry import Param, register
from .pairwise import ThermalBase


@njit(parallel=True, cache=True)
def seed_flux(x, m, rho, T, k, differenced, n_real, off, nbr, box, kid, h, s, q):
    for i in prange(n_real):
        g0 = 0.0
        g1 = 0.0
        g2 = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            f = s * kernel_fac(kid, len(box), np.sqrt(r2) / h)
            w = m[j] / rho[j] * (T[j] - T[i] if differenced else T[j]) * f
            g0 += w * d0
            g1 += w * d1
            g2 += w * d2
        q[i, 0] = k[i] * g0
        q[i, 1] = k[i] * g1
        q[i, 2] = k[i] * g2


@njit(parallel=True, cache=True)
def seed_divergence(x, m, rho, q, n_real, off, nbr, box, kid, h, s, out):
    for i in prange(n_real):
        acc = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            f = s * kernel_fac(kid, len(box), np.sqrt(r2) / h)
            acc += m[j] / rho[j] * f * ((q[i, 0] + q[j, 0]) * d0 + (q[i, 1] + q[j, 1]) * d1
                                        + (q[i, 2] + q[j, 2]) * d2)
        out[i] = acc / rho[i]


@register("thermal", "seed", params=[
    Param("gradient", "plain", "1", "'plain' (eq. 12 as written: sum V_b T_b grad W) or 'differenced' (T_b - T_a)",
          choices=("plain", "differenced")),
    Param("dt_factor", 0.5, "1", "time step as a fraction of the forward-Euler limit from a power-iteration estimate",
          low=0.0, low_open=True, high=1.0, why="1 is the forward-Euler limit 2 / lambda_max (estimated with a 1.2 "
          "margin); above it the step is unstable"),
])
class Seed(ThermalBase):
    """The seed paper's eq. (12): SPH heat-flux gradient, then its symmetrised divergence."""

    reads = ("x", "m", "rho", "T", "k")
    writes = ("dedt", "q")

    def __init__(self, kernel, h, dim, domain, gradient="plain", dt_factor=0.5):
        super().__init__(kernel, h, dim, domain, 0.0, dt_factor)
        if gradient not in ("plain", "differenced"):
            from ..errors import InputError
            raise InputError(f"unknown gradient '{gradient}'", key="gradient", expected="plain or differenced")
        self.differenced = gradient == "differenced"

    def prepare(self, p, nl):
        p.add("q", (3,))

    def compute(self, p, nl):
        q = p.add("q", (3,))
        out = p.add("dedt")
        box, kid, h, s, _ = self._args()
        seed_flux(p.x, p.m, p.rho, p.T, p.k, self.differenced, p.n_real, nl.off, nl.nbr, box, kid, h, s, q)
        update_gradient(p, "q")
        seed_divergence(p.x, p.m, p.rho, q, p.n_real, nl.off, nl.nbr, box, kid, h, s, out)

    def stable_dt_parts(self, p, nl, iterations=40) -> dict:
        """{"conduction": dt}: forward Euler needs dt <= 2/lambda_max of T -> dT/dt; lambda_max by power iteration on a
        copy (homogeneous: ghosts' wall offsets removed), with a 1.2 margin for its under-estimate."""
        from ..boundaries import update_scalar
        w = p.copy()
        if w.ghosts is not None:
            w.ghosts = type(w.ghosts)(w.ghosts.src, w.ghosts.a, np.zeros_like(w.ghosts.b), w.ghosts.vsign)
        rng = np.random.default_rng(12345)
        v = rng.standard_normal(p.n_real)
        lam = 0.0
        for _ in range(iterations):
            v /= np.linalg.norm(v)
            w.fields["T"][:p.n_real] = v
            update_scalar(w, "T", True)
            self.compute(w, nl)
            Av = -w.fields["dedt"][:p.n_real] / p.real("c")
            lam = float(v @ Av)
            v = Av
        lam = abs(lam) * 1.2
        return {"conduction": self.dt_factor * 2.0 / lam if lam > 0 else np.inf}
