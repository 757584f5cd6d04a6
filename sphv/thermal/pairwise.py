"""Cleary & Monaghan (1999) pairwise conduction, optionally renormalised.

    de_a/dt = (1/rho_a) sum_b V_b * 4 k_a k_b/(k_a + k_b) * (T_a - T_b) * F_ab / Mbar_ab
    F_ab    = x_ab . grad_a W_ab / (r_ab^2 + eta^2 h^2)          (<= 0)

The harmonic-mean conductivity keeps the flux continuous across a conductivity jump, and every
pair exchanges m_a de_a = -m_b de_b, so an insulated body conserves energy to round-off.

Phase-dependent conductivity (a phase model that writes the Kirchhoff potential ``kirchhoff``,
u = integral of k dT, see sphv.phase): two particles of the *same material* exchange

    2 (u_a - u_b)        instead of       4 k_a k_b / (k_a + k_b) (T_a - T_b).

Where k depends on the phase only, the flux is -grad u, and the difference of u is exact for a
piecewise-linear profile with the front anywhere on the pair; the harmonic mean of the end
conductivities is exact only with the front half-way.  Pairs two to three spacings long straddle
the front, so the mean gave the front an O(dx) thermal resistance error: with k_l/k_s = 0.43 the
solidification front lagged by ~1 dx at every resolution (S2, unequal properties).  Particles of
different materials (drop against substrate) keep the harmonic mean of their conductivities.
Both forms are pairwise antisymmetric: energy is still exchanged exactly.

``renormalize``: divide by Mbar_ab = (M_a + M_b)/2 with M_a = -(1/d) sum_b V_b r_ab^2 F_ab, the
discrete second moment (1 for a full, uniform neighbourhood).  It removes the O(1) bias of the plain
operator at h/dx where the lattice sum misses 1 and the bias of eta, and stays pairwise symmetric.
Measured on the sine-mode slab (verification case C1): order 2 for every h/dx with it, a ~1 %
floor without it at h/dx = 1.2-1.5.
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit, prange

from ..kernels import kernel_fac
from ..module import Module
from ..pairs import box_of, ring_factor, separation
from ..registry import Param, register
from ..jit import INLINE


@njit(cache=True, inline=INLINE)
def pair_conduction(Ti, Tj, ki, kj, ui, uj, same, kir):
    """2 k_ab (T_i - T_j) of one pair, W/m: the Kirchhoff difference 2 (u_i - u_j) for two particles
    of one material when the phase model provides u (``kir``), else the harmonic mean
    4 k_i k_j / (k_i + k_j) (T_i - T_j)."""
    if kir and same:
        return 2.0 * (ui - uj)
    ks = ki + kj
    if ks > 0.0:
        return 4.0 * ki * kj * (Ti - Tj) / ks
    return 0.0


@njit(cache=True, inline=INLINE)
def pair_conductance(ki, kj, same, kir):
    """The pair's 2 k_ab for the Gershgorin bound: with the Kirchhoff form the linearised exchange
    couples k_i (diagonal) and k_j (off-diagonal), so k_i + k_j bounds its row."""
    if kir and same:
        return ki + kj
    ks = ki + kj
    return 4.0 * ki * kj / ks if ks > 0.0 else 0.0


@njit(cache=True, inline=INLINE)
def pair_F(x, i, j, box, kid, h, s, eta2):
    d0, d1, d2, r2 = separation(x, i, j, box)
    return s * kernel_fac(kid, len(box), np.sqrt(r2) / h) * r2 / (r2 + eta2), r2


#: the conduction pair term of a fused sweep (sphv.mechanics.momentum): temperatures, conductivities,
#: the Kirchhoff potential (u, mat, kir: see pair_conduction), the second moments M, (eta h)^2, and in
#: (r, z) the ring radii (None in Cartesian coordinates; sphv.pairs.ring_factor)
PairHeat = namedtuple("PairHeat", "T k u mat kir M eta2 ring", defaults=(None,))


@njit(cache=True, inline=INLINE)
def heat_pair(heat, i, j, m, rho, f, r2):
    """One pair's share of rho_a de_a/dt (f: s fac(q), the kernel-gradient factor of the sweep)."""
    qc = pair_conduction(heat.T[i], heat.T[j], heat.k[i], heat.k[j], heat.u[i], heat.u[j],
                         heat.mat[i] == heat.mat[j], heat.kir)
    M = heat.M
    return 2.0 * m[j] * qc * ring_factor(heat.ring, i, j) * f * r2 / ((M[i] + M[j]) * (r2 + heat.eta2) * rho[j])


@njit(parallel=True, cache=True)
def second_moment(x, m, rho, n_real, off, nbr, box, kid, h, s, eta2, M):
    for i in prange(n_real):
        acc = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            F, r2 = pair_F(x, i, j, box, kid, h, s, eta2)
            acc += m[j] / rho[j] * r2 * F
        M[i] = -acc / len(box)


@njit(parallel=True, cache=True)
def pairwise_dedt(x, m, rho, T, k, u, mat, kir, M, n_real, off, nbr, box, kid, h, s, eta2, out, ring=None):
    """de/dt of the real particles (``u``, ``mat``, ``kir``: the Kirchhoff form, see pair_conduction;
    ``ring``: ring radii, with rho the areal density eta, or None: sphv.pairs.ring_factor)."""
    ih = 1.0 / h
    for i in prange(n_real):
        acc = 0.0
        ki = k[i]
        Mi = M[i]
        Ti = T[i]
        ui = u[i] if kir else 0.0
        mi = mat[i]
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            fac = kernel_fac(kid, len(box), np.sqrt(r2) * ih)
            q = pair_conduction(Ti, T[j], ki, k[j], ui, u[j] if kir else 0.0, mi == mat[j], kir)
            acc += 2.0 * m[j] * q * ring_factor(ring, i, j) * fac * r2 / ((Mi + M[j]) * (r2 + eta2) * rho[j])
        out[i] = s * acc / rho[i]


@njit(parallel=True, cache=True)
def pairwise_rowsum(x, m, rho, k, c, mat, kir, M, n_real, off, nbr, box, kid, h, s, eta2, out, ring=None):
    """Half the Gershgorin row sums D_a of the (linearised) map T -> dT/dt: forward Euler is stable
    for dt <= 1/max D (``ring``: as pairwise_dedt)."""
    for i in prange(n_real):
        acc = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            F, r2 = pair_F(x, i, j, box, kid, h, s, eta2)
            kbar = pair_conductance(k[i], k[j], mat[i] == mat[j], kir)
            acc += m[j] / rho[j] * kbar * ring_factor(ring, i, j) * abs(F) / (0.5 * (M[i] + M[j]))
        out[i] = acc / (rho[i] * c[i])


class ThermalBase(Module):
    """What both conduction schemes share: kernel constants and the domain's periods."""

    reads = ("x", "m", "rho", "T", "k")
    writes = ("dedt",)

    def __init__(self, kernel, h, dim, domain, eta=0.1, dt_factor=0.5):
        self.kernel, self.h, self.dim = kernel, float(h), int(dim)
        self.box = box_of(domain.length, self.dim)
        self.eta2 = (float(eta) * self.h) ** 2
        self.dt_factor = float(dt_factor)
        self.s = kernel.norm(self.dim, self.h) / self.h ** 2   # grad W = s * fac(q) * x_ij
        self.kid = kernel.kid

    def _args(self):
        return self.box, self.kid, self.h, self.s, self.eta2


@register("thermal", "pairwise", params=[
    Param("renormalize", True, "1", "divide by the discrete second moment of the kernel (pairwise-symmetric)"),
    Param("eta", 0.1, "h", "regularisation: r^2 + (eta h)^2 in the denominator", low=0.0, low_open=True,
          why="eta = 0 divides by r^2 = 0 for coincident particles; negative eta^2 h^2 is no regularisation"),
    Param("dt_factor", 0.5, "1", "time step as a fraction of the Gershgorin forward-Euler limit", low=0.0,
          low_open=True, high=1.0, why="1 is the Gershgorin bound that guarantees forward-Euler stability; "
          "above it the step may be unstable"),
])
class Pairwise(ThermalBase):
    """Cleary-Monaghan pairwise conduction (harmonic-mean conductivity), exact pairwise energy exchange.

    Axisymmetric (r, z) (sphv.geometry.Axisymmetric): eta de/dt = div(2 pi r k grad T) in the
    plane, the 2D operator on the areal density eta = 2 pi r rho with each pair's conductance
    weighted by 2 pi (r_a + r_b) / 2.  Each pair still exchanges
    m_a de_a = -m_b de_b (ring masses): an insulated body conserves its energy to round-off."""

    optional_reads = ("kirchhoff", "f")
    geometries = ("cartesian", "axisymmetric")

    def __init__(self, kernel, h, dim, domain, renormalize=True, eta=0.1, dt_factor=0.5):
        super().__init__(kernel, h, dim, domain, eta, dt_factor)
        self.renormalize = bool(renormalize)
        self.fused = False          # True: a mechanics module computes dedt in its own pair loop
        self._dt = None             # cached stable step (see stable_dt)
        self._dt_calls = 0
        self.dt_refresh = 1         # re-evaluate the bound every n-th call (the solver sets 10 when particles move)

    #: the cached bound and its call count: a restart takes the step the interrupted run would have
    carried = Module.carried + ("_dt", "_dt_calls")

    def prepare(self, p, nl):
        """Geometry-dependent work, after each neighbour rebuild: the second moment M."""
        self._dt = None
        M = p.add("M_lap", fill=1.0)
        if self.renormalize:
            second_moment(p.x, p.m, self._rho(p), p.n_real, nl.off, nl.nbr, *self._args(), M)
            if p.ghosts is not None and p.ghosts.n:
                M[p.n_real:] = M[p.ghosts.src]
        else:
            M[:] = 1.0

    def _rho(self, p):
        """The density of the pair sums: rho, or eta = 2 pi r rho in (r, z) (sphv.geometry)."""
        return p.rho if self.geometry is None else self.geometry.pair_density(p)

    def _ring(self, p):
        return None if self.geometry is None else self.geometry.ring_radius(p)

    def kirchhoff_args(self, p):
        """(u, mat, kir): the Kirchhoff potential when the phase model writes one."""
        if self.has("kirchhoff"):
            return p["kirchhoff"], p.mat, True
        return p.T, p.mat, False

    def compute(self, p, nl):
        out = p.add("dedt")
        if self.fused:
            return
        pairwise_dedt(p.x, p.m, self._rho(p), p.T, p.k, *self.kirchhoff_args(p), p["M_lap"], p.n_real, nl.off,
                      nl.nbr, *self._args(), out, self._ring(p))

    def bound_properties(self, p):
        """(k, c) for the time-step bound.  With phase change, k and c of a particle change as it melts
        or freezes, and a bound computed from today's state would not hold tomorrow (a melt at 1380 K
        with k_l/c_l 4.5 times below the solid's k_s/c_s ran unstable once it froze: S2, k_l/k_s = 0.3).
        So each particle of a material that can change phase takes the envelope of its states,
        max(k_s, k_l) and min(c_s, c_l); without phase change its own k and c."""
        if not self.has("f"):
            return p.k, p.c
        mats = p.materials
        melts = np.array([m.melting_temperature is not None for m in mats])
        kmax = np.array([max(m.conductivity, m.conductivity_liquid or m.conductivity) for m in mats])
        cmin = np.array([min(m.heat_capacity, m.heat_capacity_liquid or m.heat_capacity) for m in mats])
        ch = melts[p.mat]
        return np.where(ch, kmax[p.mat], p.k), np.where(ch, cmin[p.mat], p.c)

    def stable_dt_parts(self, p, nl) -> dict:
        """{"conduction": dt}: half the Gershgorin bound (``dt_factor``) over the envelope of the particles' phase states
        (``bound_properties``).  A moving scene asks every step; the bound (a full pair loop) is then
        re-evaluated at each neighbour rebuild and every ``dt_refresh``-th call (10), which its
        factor-2 margin covers (it changes with positions, slow on that scale)."""
        self._dt_calls += 1
        if self._dt is not None and self._dt_calls % self.dt_refresh:
            return {"conduction": self._dt}
        D = np.empty(p.n_real)
        _, mat, kir = self.kirchhoff_args(p)
        k, c = self.bound_properties(p)
        pairwise_rowsum(p.x, p.m, self._rho(p), k, c, mat, kir, p["M_lap"], p.n_real, nl.off, nl.nbr, *self._args(),
                        D, self._ring(p))
        dmax = D.max() if D.size else 0.0
        self._dt = self.dt_factor / dmax if dmax > 0 else np.inf
        return {"conduction": self._dt}
