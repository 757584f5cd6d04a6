"""A low-dissipation acoustic Riemann solver as the pair dissipation (Zhang, Hu & Adams 2017,
"A weakly compressible SPH method based on a low-dissipation Riemann solver", J. Comput. Phys. 335,
605-620; docs/references.md §10b).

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
**Continuity** (``continuity: true``; default false): the interface velocity of the same linearised
problem, impedance-weighted,

    U*_ab = (Z_a U_L + Z_b U_R + P_a - P_b) / (Z_a + Z_b)      (= Ubar + (P_a - P_b) / (2 rho c) for equal Z),

replaces the pair's mean normal velocity in the continuity equation (Zhang et al.'s eq. for
d rho / dt, as SPHinXsys's density relaxation does; unlimited, as there):

    d rho_a / dt = -rho_a tr L_a  +  2 rho_a sum_b V_b (Ubar_ab - U*_ab) e_ab . grad_a W_ab.

The added term diffuses the pressure (a particle above its neighbours' pressure loses density),
which damps the acoustic noise of a weakly compressible flow.  It changes no momentum and no
energy: the internal energy keeps its rate sigma : L / rho, so eq. (13)'s identity and the total
energy stay exact; what it does change is the density the EOS sees, so e and rho are no longer
related by the adiabat alone (with a barotropic EOS the removed compression energy stays in e).
SPHinXsys takes twice this interface-velocity jump (p_jump / rhobar cbar); sphv keeps the
linearised solver's value.
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

from ..pairs import ring_circumference
from ..registry import Param, register
from . import Dissipation, continuity_model, pair_model
from . import reconstruction
from .reconstruction import RECONSTRUCTION, reconstructed_jump

#: the pair term's data: the limiter's eta, pressures and sound speeds of the particles, and in (r, z)
#: their ring radii (None in Cartesian coordinates)
RiemannAcoustic = namedtuple("RiemannAcoustic", "eta limited P cs ring Lr", defaults=(None, None))
#: the continuity term's data: pressures and sound speeds
RiemannContinuity = namedtuple("RiemannContinuity", "P cs")


@pair_model(RiemannAcoustic)
def _riemann_pair(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
    if r2 <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    P, cs = model.P, model.cs
    ra = ring_circumference(model.ring, i)      # (r, z): rho is eta = 2 pi r rho; the states are physical
    rb = ring_circumference(model.ring, j)      # (1.0 without rings)
    za = rho[i] / ra * cs[i]
    zb = rho[j] / rb * cs[j]
    zs = za + zb
    r = np.sqrt(r2)
    jump = reconstructed_jump(model.Lr, i, j, d0, d1, d2, u0 * d0 + u1 * d1 + u2 * d2) / r  # U_L - U_R = (v_a - v_b) . e_ab
    cbar = 0.5 * (cs[i] + cs[j])
    beta = min(model.eta * max(jump, 0.0), cbar) if model.limited else cbar
    pstar = (zb * P[i] + za * P[j]) / zs + za * zb / zs * (beta / cbar) * jump
    # (r, z): the pair's ring factor 2 pi (r_a + r_b) / 2, symmetric, so the exchange stays pairwise
    pi = 0.5 * (ra + rb) * (2.0 * pstar - P[i] - P[j]) / (rho[i] * rho[j])
    mp = m[j] * pi
    return -(mp * w0), -(mp * w1), -(mp * w2), -(0.5 * mp * (u0 * w0 + u1 * w1 + u2 * w2))


@continuity_model(RiemannContinuity)
def _riemann_continuity(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
    if r2 <= 0.0:
        return 0.0
    P, cs = model.P, model.cs
    za = rho[i] * cs[i]
    zb = rho[j] * cs[j]
    r = np.sqrt(r2)
    jump = (u0 * d0 + u1 * d1 + u2 * d2) / r               # U_L - U_R
    dstar = (0.5 * (za - zb) * jump + P[i] - P[j]) / (za + zb)   # U* - Ubar
    # e_ab . grad_a W = -(x_a - x_b) . grad_a W / r
    return 2.0 * rho[i] * m[j] / rho[j] * dstar * (d0 * w0 + d1 * w1 + d2 * w2) / r


@register("dissipation", "riemann", params=[
    Param("eta", 3.0, "1", "limiter coefficient: beta = min(eta max(U_L - U_R, 0), cbar) (3 in Zhang, Hu & Adams "
          "2017)", low=0.0, why="eta scales the compression-only dissipation; a negative one would feed energy into "
          "every compression (0: no dissipation, the impedance-weighted pressure alone)"),
    Param("limiter", True, "1", "Zhang et al.'s low-dissipation limiter (true); false: the full linearised "
          "acoustic solver, beta = cbar in compression and expansion (dissipation Z (U_L - U_R)^2 / 2 per pair)"),
    Param("continuity", False, "1", "the interface velocity U* in the continuity equation (Zhang et al. 2017): "
          "diffuses the pressure, damping acoustic noise; false (default): the seed's drho/dt = -rho tr L (R2: U* "
          "damps the Taylor-Green vortex's kinetic energy by 4 % more at 50 x 50 and does not lower its L1 error)"),
    RECONSTRUCTION,
])
class Riemann(Dissipation):
    """Low-dissipation acoustic Riemann solver (Zhang, Hu & Adams 2017) with impedance-weighted states."""

    budget_key = "riemann_dissipation_J"

    def __init__(self, eta=3.0, limiter=True, continuity=False, reconstruction="none"):
        self.eta, self.limiter, self.continuity = float(eta), bool(limiter), bool(continuity)
        self.reconstruction = str(reconstruction)
        self._Lr = None

    def allocate(self, p) -> None:
        if self.continuity:
            p.add("drho_d")
        reconstruction.allocate(p, self.reconstruction)

    def prepare(self, p, h: float) -> None:
        self._Lr = reconstruction.rate_copy(p, self.reconstruction)

    def continuity_term(self, p, h: float):
        return RiemannContinuity(p["P"], p["cs"]) if self.continuity else None

    def term(self, p, h: float, ring=None):
        """(r, z) (``ring``): P* from the physical states (impedances rho c with rho = eta / (2 pi r)),
        its pair force weighted by the ring factor pi (r_a + r_b): a uniform pressure exerts none."""
        return RiemannAcoustic(self.eta, self.limiter, p["P"], p["cs"], ring, self._Lr)
