"""A continuum surface force balanced against the discrete pressure operator ("balanced CSF").

The curvature is Morris's (sphv.surface_tension.csf: the concentration's gradient, the reliable-normal
filter, kappa = -div n^ renormalised over the reliable neighbours, the azimuthal term in (r, z)).  What
differs is the delta function.  SPH's own momentum equation already carries one: at a free surface the
missing neighbours leave a uniform pressure P a net acceleration P D_a on every particle a of the
surface layers (outwards), D_a the *pressure defect* (:meth:`sphv.mechanics.solid.Mechanics.pressure_defect`: the
acceleration of a uniform unit pressure under the scene's own operator, -2 grad C_a / rho_a for the
Cartesian symmetrized form, with the ring weights and the hoop stress in (r, z)).  Here the capillary
force is

    a_a = -sigma kappa_a D_a        (sigma kappa_a the Laplace pressure at a's part of the surface)

on every melt particle, kappa_a carried from the reliable particles into the whole melt body (their N V
W-weighted mean blended with the melt neighbours' previous values: :func:`spread_curvature_sweep`), so
that it varies smoothly from particle to particle and is uniform inside a drop at rest.  A uniform
pressure sigma kappa then balances it particle by particle, on any arrangement of the particles and in
any geometry, so a static drop's interior sits at Laplace's pressure with no calibration constant (the
CSF's S) and the force follows every layer's spacing as the pressure's does.  For a constant kappa the net force is zero to round-off in Cartesian
scenes (the pressure operator's pair antisymmetry), where the CSF's is zero only by symmetry.

The price: one more stress sweep per evaluation (the unit pressure's), paid only by scenes with it.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from numba import njit, prange

from ..boundaries import sync_mirrors
from ..kernels import kernel_w
from ..pairs import separation
from ..registry import Param, register
from .csf import CSF, CURVATURE_AT, flat_surface_gradient, force_depth, reliable_normal


def surface_weight(kernel, dim: int, h: float, dx: float) -> float:
    """Z_s = sum over the outer layer of a flat free surface of the scene's lattice of V W, from one of
    its particles, itself included: the reliable weight that a surface particle has around it."""
    R = kernel.support * h
    k = np.arange(-int(np.ceil(R / dx)) - 1, int(np.ceil(R / dx)) + 2) * dx
    pts = np.stack([a.ravel() for a in np.meshgrid(*([k] * (dim - 1)), indexing="ij")], axis=1)
    r = np.linalg.norm(pts, axis=1)
    return float(np.sum(kernel.norm(dim, h) * np.array([kernel.shape(dim, q) for q in r / h])) * dx ** dim)


@njit(parallel=True, cache=True)
def spread_curvature_sweep(box, x, m, rho, n_real, off, nbr, kid, h, s, w0, normal, thr, Z, Zs, kappa, liquid, kold,
                           lam, kbar, rows=None):
    """The curvature carried into the body: for every melt particle b (a solid one carries none),

        kbar_b = (sum_a N_a V_a W_ab kappa_a + lam Zs sum_c V_c W_bc kold_c) / (sum_a N_a V_a W_ab + lam Zs sum_c V_c W_bc)

    a over the reliable particles near b and c over the melt particles near b (both with b itself, W(0) =
    w0): the reliable neighbours' N V W-mean of Morris's curvature, blended with the Shepard mean of the
    melt neighbours' previous kbar (``kold``) at the weight ``lam`` of a flat surface's outer layer (``Zs``,
    :func:`surface_weight`).  On the surface layers the reliable term dominates (the previous values take
    a share ~ lam / (1 + lam)); a particle with no reliable neighbour takes its melt neighbours' previous
    mean, so the curvature spreads into the whole melt body, one kernel support per evaluation, and varies
    smoothly from particle to particle.  (It used to fade to zero 2-3 spacings inside the surface.  The
    force -sigma kbar_a D_a is the uniform pressure -sigma kbar's only where kbar is the same on both sides
    of every pair with a defect, so a fade, and the particle-to-particle noise of the few reliable
    neighbours deep down, made it non-conservative: on a static (r, z) drop under a weak viscosity it did
    steady work on a parasitic circulation 2-3 spacings inside the surface, which grew to 3 % of the
    capillary speed in 1.5 us, and an oscillating drop's mode decayed at a fifth of Lamb's rate.)"""
    ih = 1.0 / h
    dim = len(box)
    nq = n_real
    if rows is not None:
        nq = rows.shape[0]
    for bb in prange(nq):
        b = np.int64(bb)
        if rows is not None:
            b = np.int64(rows[bb])
        if liquid[b] == 0:              # no force on a solid particle: it carries none
            kbar[b] = 0.0
            continue
        Nb = reliable_normal(normal, b, h, thr)[1]
        vb = m[b] / rho[b]
        num = Nb * vb * w0 * kappa[b]
        den = Z[b] + Nb * vb * w0
        snum = vb * w0 * kold[b]
        sden = vb * w0
        for p in range(off[b], off[b + 1]):
            a = nbr[p]
            Na = reliable_normal(normal, a, h, thr)[1]
            if Na == 0.0 and liquid[a] == 0:
                continue
            d0, d1, d2, r2 = separation(x, b, a, box)
            w = m[a] / rho[a] * s * h * h * kernel_w(kid, dim, np.sqrt(r2) * ih)
            if Na != 0.0:
                num += Na * w * kappa[a]
            if liquid[a] != 0:
                snum += w * kold[a]
                sden += w
        d = den + lam * Zs * sden
        kbar[b] = (num + lam * Zs * snum) / d if d > 0.0 else 0.0


#: the most sweeps that carry a fresh start's curvature into the body (until it changes by < 1e-10)
START_SWEEPS = 5000


@register("surface_tension", "balanced_csf", params=[
    Param("normal_threshold", 0.2, "1", "the reliable-normal filter of the curvature, as the csf model's (where the "
          "curvature is measured; the force acts on every surface layer)",
          low=0.0, low_open=True, high=0.6,
          why="0 would take every bulk particle's noise for a surface; above 0.6 a flat surface's outer layer (0.46) "
              "no longer counts fully"),
    replace(CURVATURE_AT, default="half_force_depth"),
    Param("carry_weight", 0.1, "1", "lam: the weight of the melt neighbours' previous carried curvature (their Shepard "
          "mean) against the reliable neighbours' curvature, as a fraction of a flat surface's outer layer: on the "
          "surface it smooths the particle-to-particle noise of Morris's curvature (a share ~ lam / (1 + lam)); "
          "inside it carries the surface's curvature into the body, so the force stays the uniform pressure's "
          "where the curvature is uniform (docs/journal, T2)", low=0.0, low_open=True, high=1.0,
          why="0 would leave the inner particles no curvature (the fade to zero that drove a parasitic "
              "circulation); above 1 the previous values outweigh the surface's own curvature on the surface"),
])
class BalancedCSF(CSF):
    """Continuum surface force whose delta function is the pressure operator's own free-surface defect:
    a uniform Laplace pressure balances it particle by particle."""

    name = "balanced_csf"
    carried = CSF.carried + ("Zs",)      # the flat surface's weight at the scene's lattice

    def __init__(self, normal_threshold=0.2, curvature_at="half_force_depth", carry_weight=0.1):
        super().__init__(normal_threshold, curvature_at)
        self.carry = float(carry_weight)

    def flat_force_depth(self, kernel, dim, h, dx) -> float:
        """d_F of the pressure defect on a flat surface of the lattice: -2 grad C / rho layer by layer (the
        Cartesian symmetrized operator), so grad C's signed profile (0.575 dx for the quintic at h = dx in 2D,
        0.567 in 3D)."""
        return force_depth(flat_surface_gradient(kernel, dim, h, dx), dx)

    def allocate(self, p, mech):
        super().allocate(p, mech)
        self.Zs = surface_weight(mech.kernel, mech.dim, mech.h, self.dx)
        p.add("st_kbar")

    def apply(self, p, nl, mech, liquid):
        nr = p.n_real
        # kappa wherever reliable near the melt (the melt's rows are selected below)
        rho_s, rows0, _ = self.curvature(p, nl, mech, np.ones(p.n), liquid)
        if p.ghosts is not None and p.ghosts.n:
            sync_mirrors(p, ("kappa",))
        # the carried curvature is state (each evaluation spreads it one support further from its previous
        # values; restarts keep it as a field).  A fresh start (no particle has one yet) sweeps until it has
        # spread through the body, so the start is the carried state's own, not a fade from zero.
        kb = p["st_kbar"]
        kb[:nr][liquid[:nr] == 0] = 0.0        # a solid particle carries none
        fresh = not np.any(kb[:nr])
        for _ in range(START_SWEEPS if fresh else 1):
            kold = kb.copy()
            spread_curvature_sweep(mech.box, p.x, p.m, rho_s, nr, nl.off, nl.nbr, mech.kernel.kid, mech.h, mech.s,
                                   self.w0, p["st_n"], self.threshold, p["st_Z"], self.Zs, p["kappa"], liquid, kold,
                                   self.carry, kb, rows0)
            if p.ghosts is not None and p.ghosts.n:
                sync_mirrors(p, ("st_kbar",))
            if not fresh or np.max(np.abs(kb[:nr] - kold[:nr])) <= 1e-10 * np.max(np.abs(kb[:nr])):
                break
        D = mech.pressure_defect(p, nl, rows0)
        c = -np.where(liquid[:nr] != 0, self.sigma[p.mat[:nr]], 0.0) * p["st_kbar"][:nr]
        p["a_st"][:nr] = c[:, None] * D
        p["dvdt"][:nr] += p["a_st"][:nr]

    def describe(self) -> dict:
        return {"model": "balanced_csf", "normal_threshold": self.threshold, "curvature_at": self.curvature_at,
                "carry_weight": self.carry}
