"""A low-dissipation acoustic Riemann solver as the pair dissipation (Zhang, Hu & Adams 2017,
"A weakly compressible SPH method based on a low-dissipation Riemann solver", J. Comput. Phys. 335,
605-620; REFERENCES.md 10b).

Along the line of centres e_ab = (x_b - x_a)/r of each pair, the left state is a, the right b:
pressures P_a, P_b, normal velocities U_L = v_a . e_ab, U_R = v_b . e_ab, acoustic impedances
Z = rho c.  The linearised (acoustic) interface pressure, with the averages weighted by impedance
(as SPHinXsys does for interfaces of different materials; with Z_a = Z_b they are plain means):

    P*_ab = (Z_b P_a + Z_a P_b) / (Z_a + Z_b)  +  Z_a Z_b / (Z_a + Z_b) * (beta / cbar) (U_L - U_R)
    beta  = min(eta max(U_L - U_R, 0), cbar),   eta = 3,   cbar = (c_a + c_b) / 2

For equal states this is Zhang et al.'s P* = Pbar + rhobar beta (U_L - U_R) / 2.  The limiter
makes the dissipative part act only in compression (U_L > U_R) and scale with the square of the
velocity jump, against the full acoustic solver's Z (U_L - U_R) / 2 (``limiter: false``, beta = cbar
for either sign).  The limiter was designed for weakly compressible flow with an artificial sound
speed (Mach ~0.1, eta U ~ 0.3 c); at a solid's real sound speed and the seed's 100-200 m/s (Mach
~0.02) it gives a few per cent of the acoustic dissipation, and a shock rings (R1 measures it).

The momentum equation takes P* in place of the pair's mean pressure: the sweep's stress term
already holds m_b (sigma_a + sigma_b) / (rho_a rho_b) . grad W (the seed's eq. 11, whose
pressure part is -m_b (P_a + P_b) / (rho_a rho_b) grad W, and whose deviatoric part stays), so this
term adds the difference as a symmetric pair coefficient,

    Pi_ab = (2 P*_ab - P_a - P_b) / (rho_a rho_b),      dv_a/dt -= sum_b m_b Pi_ab grad_a W_ab,

and the internal energy takes its work, de_a/dt += 1/2 sum_b m_b Pi_ab (v_a - v_b) . grad_a W_ab,
so the total energy is conserved pair by pair (the same identity as the artificial viscosity's).
The interface velocity U* (Zhang et al.'s continuity equation) is not used: the density keeps the
seed's continuity equation from the velocity gradient.
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

from ..registry import Param, register
from . import Dissipation, pair_model

#: the pair term's data: the limiter's eta, pressures and sound speeds of the particles
RiemannAcoustic = namedtuple("RiemannAcoustic", "eta limited P cs")


@pair_model(RiemannAcoustic)
def _riemann_pair(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
    if r2 <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    P, cs = model.P, model.cs
    za = rho[i] * cs[i]
    zb = rho[j] * cs[j]
    zs = za + zb
    jump = (u0 * d0 + u1 * d1 + u2 * d2) / np.sqrt(r2)      # U_L - U_R = (v_a - v_b) . e_ab
    cbar = 0.5 * (cs[i] + cs[j])
    beta = min(model.eta * max(jump, 0.0), cbar) if model.limited else cbar
    pstar = (zb * P[i] + za * P[j]) / zs + za * zb / zs * (beta / cbar) * jump
    pi = (2.0 * pstar - P[i] - P[j]) / (rho[i] * rho[j])
    mp = m[j] * pi
    return -(mp * w0), -(mp * w1), -(mp * w2), -(0.5 * mp * (u0 * w0 + u1 * w1 + u2 * w2))


@register("dissipation", "riemann", params=[
    Param("eta", 3.0, "1", "limiter coefficient: beta = min(eta max(U_L - U_R, 0), cbar) (3 in Zhang, Hu & Adams "
          "2017)", low=0.0, why="eta scales the compression-only dissipation; a negative one would feed energy into "
          "every compression (0: no dissipation, the impedance-weighted pressure alone)"),
    Param("limiter", True, "1", "Zhang et al.'s low-dissipation limiter (true); false: the full linearised "
          "acoustic solver, beta = cbar in compression and expansion (dissipation Z (U_L - U_R)^2 / 2 per pair)"),
])
class Riemann(Dissipation):
    """Low-dissipation acoustic Riemann solver (Zhang, Hu & Adams 2017) with impedance-weighted states."""

    budget_key = "riemann_dissipation_J"

    def __init__(self, eta=3.0, limiter=True):
        self.eta, self.limiter = float(eta), bool(limiter)

    def term(self, p, h: float):
        return RiemannAcoustic(self.eta, self.limiter, p["P"], p["cs"])
