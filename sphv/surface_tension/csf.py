"""Continuum surface force on a free surface (Brackbill, Kothe & Zemach 1992; Morris 2000, Int. J.
Numer. Meth. Fluids 33, 333; docs/references.md §10d).

Three passes (ordered stages, each a gather-only sweep):

1. **Normal.**  n_a = grad C_a = sum_b V_b grad_a W_ab, the gradient of the particle concentration
   C = sum_b V_b W_ab over every neighbour (any material: a solid continues the melt).  It vanishes
   in the bulk and points inwards at a free surface with |n| ~ 1 / h: the surface's delta function
   times its inward unit normal.
2. **Reliable normals** (Morris's filter, made continuous): N_a = smoothstep(|n_a| h / t - 1/2) with
   t = ``normal_threshold`` (0 below t / 2, 1 above 3 t / 2); a bulk particle's noisy n would
   otherwise give a normal without a surface, and a hard switch turns forces on and off (T2 measured
   both).  The curvature from the divergence of the filtered unit normal n^ = n / |n|, renormalised by
   the reliable neighbours' share of the kernel (as Morris 2000 does), since the free surface cuts the
   support:

       kappa_a = -[sum_b N_b V_b (n^_b - n^_a) . grad_a W_ab] / [sum_b N_b V_b W_ab]

   (n^ inward, so kappa = -div n^ is positive on a convex drop; in (r, z) the azimuthal curvature
   -n^_r / r is added, blended within h of the axis into the in-plane curvature, which it equals there).
3. **Force.**  a_a = N_a sigma kappa_a n^_a H_a / (S rho_a) on the reliable melt particles, with
   H_a = sum_{b != a} V_b |n_b| W_ab / Z_b and Z_b = sum_{c != b} N_c V_c W_bc: every layer's delta
   function V_b |n_b| is shared out among b's reliable neighbours in proportion to N V W.  Summed over every
   layer the delta function does not depend on the layers' spacing; the outer layer's alone does,
   and with it the force did (a disc's 0.965 / 1.030 / 1.060 x sigma kappa A at 0.83 / 1 / 1.25 x
   the spacing across its surface; T4's column grew at 0.75 of Rayleigh's rate), now 1.019 /
   1.027 / 1.038 and 1.02 (tests/test_surface_tension.py).

**Calibration of the delta function.**  At a free surface the particles sample only the inside of
the concentration's fall, so sum V |n| across the surface is S < 1 (0.487 over every layer for the
quintic at h = dx; the continuum's 1/2).  S is computed, not fitted: the sum over a column of the flat
surface of the scene's lattice (spacing dx, the kernel at h, every layer), so that the force
integrated across a flat layer is sigma kappa per unit area.

The force is not a pair force: momentum is conserved only as far as the surface is symmetric (T3
measures the departure).  Its work is booked as surface energy (sphv.surface_tension).
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..boundaries import sync_mirrors
from ..kernels import kernel_fac, kernel_w
from ..pairs import separation
from ..registry import Param, register
from . import SurfaceTension, lattice_spacing, material_sigma, melt_halo
from ..jit import INLINE


@njit(parallel=True, cache=True)
def normal_sweep(box, x, m, rho, n_real, off, nbr, kid, h, s, normal, w0=0.0, conc=None, rows=None):
    """n_a = sum_b V_b grad_a W_ab over every neighbour (gather only); with ``conc`` also the concentration
    C_a = V_a W(0) + sum_b V_b W_ab (``w0`` = W(0)) into it.  ``rows``: the real particles to compute
    (int64; None: all ``n_real``), the others left as they are (here and in the sweeps below:
    :func:`sphv.surface_tension.melt_halo`)."""
    ih = 1.0 / h
    dim = len(box)
    nq = n_real
    if rows is not None:
        nq = rows.shape[0]
    for ii in prange(nq):
        i = np.int64(ii)
        if rows is not None:
            i = np.int64(rows[ii])
        cc = m[i] / rho[i] * w0
        c0 = c1 = c2 = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            if conc is not None:
                cc += m[j] / rho[j] * s * h * h * kernel_w(kid, dim, np.sqrt(r2) * ih)
            if r2 == 0.0:
                continue
            f = s * kernel_fac(kid, len(box), np.sqrt(r2) * ih) * m[j] / rho[j]
            c0 += f * d0
            c1 += f * d1
            c2 += f * d2
        normal[i, 0] = c0
        normal[i, 1] = c1
        normal[i, 2] = c2
        if conc is not None:
            conc[i] = cc


@njit(cache=True, inline=INLINE)
def reliability(a, h, thr):
    """Morris's reliable-normal indicator, made continuous: 0 below |n| h = thr / 2, 1 above 3 thr / 2,
    a smoothstep between (a hard switch turns a particle's force on and off as its |n| crosses the
    threshold, which pumps energy into the surface)."""
    t = (a * h / thr - 0.5)
    if t <= 0.0:
        return 0.0
    if t >= 1.0:
        return 1.0
    return t * t * (3.0 - 2.0 * t)


@njit(cache=True, inline=INLINE)
def reliable_normal(normal, j, h, thr):
    """(|n_j|, N_j): particle j's normal length and its reliability."""
    nj = np.sqrt(normal[j, 0] ** 2 + normal[j, 1] ** 2 + normal[j, 2] ** 2)
    return nj, reliability(nj, h, thr)


@njit(parallel=True, cache=True)
def curvature_sweep(box, x, m, rho, rho_phys, n_real, off, nbr, kid, h, s, w0, normal, thr, coef, axis_r, Z,
                    kappa, a_st, conc=None, dscale=1.0, rows=None, dread=0.0):
    """kappa_a from the reliable unit normals and the acceleration N_a coef_a kappa_a n_a / rho_a on the
    particles with coef_a > 0 (``coef`` = sigma / S on the melt, else 0), N the reliability;
    ``axis_r``: the ring radii in (r, z) (adds the azimuthal curvature), or an empty array; ``Z``: the
    reliable neighbours' kernel sum (:func:`reliable_weight_sweep`), which with a's own N V W(0) is
    Morris's renormalisation."""
    ih = 1.0 / h
    dim = len(box)
    nq = n_real
    if rows is not None:
        nq = rows.shape[0]
    for ii in prange(nq):
        i = np.int64(ii)
        if rows is not None:
            i = np.int64(rows[ii])
        a_st[i, 0] = 0.0
        a_st[i, 1] = 0.0
        a_st[i, 2] = 0.0
        kappa[i] = 0.0
        ni, Ni = reliable_normal(normal, i, h, thr)
        if coef[i] <= 0.0 or Ni == 0.0:
            continue
        u0, u1, u2 = normal[i, 0] / ni, normal[i, 1] / ni, normal[i, 2] / ni
        div = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            nj, Nj = reliable_normal(normal, j, h, thr)
            if Nj == 0.0:
                continue
            d0, d1, d2, r2 = separation(x, i, j, box)
            if r2 == 0.0:
                continue
            f = s * kernel_fac(kid, dim, np.sqrt(r2) * ih) * Nj * m[j] / rho[j]
            div += f * ((normal[j, 0] / nj - u0) * d0 + (normal[j, 1] / nj - u1) * d1 + (normal[j, 2] / nj - u2) * d2)
        k = -div / (Z[i] + Ni * w0 * m[i] / rho[i])
        # ``conc``: the curvature of the surface itself, not of the level set through the particle: a
        # particle a depth d inside a surface of principal curvature k_s sees k_s / (1 - k_s d), so
        # k_s = k / (1 + k d), with d = dscale (C - 1/2) / |grad C| (C = 1/2 on the surface, to first order;
        # ``dscale`` makes it exact for the outer layer of a flat surface of the scene's lattice:
        # :func:`flat_surface_depth_scale`).  ``dread`` > 0 reads it on the level set that far below the
        # surface instead (``curvature_at: half_force_depth``): d is then the particle's height above that
        # level set, negative for a particle shallower than it
        d = 0.0
        if conc is not None:
            d = min(max(dscale * (conc[i] - 0.5) / ni, 0.0), 2.0 * h) - dread
        if axis_r.size > 0:
            # the azimuthal curvature -n_r / r; within h of the axis blended into the in-plane one, which it
            # equals on the axis by symmetry (-n_r / r -> the meridional curvature as r -> 0), since there a
            # small error in n_r divided by a small r is a large force (a spurious normal at r = dx / 2 drove
            # a static drop unstable).  At the surface: the ring's radius there, r - d n_r (n inwards), kept
            # above r / 2, as the meridional reading is kept within twice the particle's (1 + k d >= 1 / 2).
            # (Unbounded, it drove the (r, z) impact: a melt particle 0.8 dx from the axis on the wall of a
            # hole there, its depth estimate 1.7 h (C ~ 1), put the ring's radius across the axis, and the
            # old floor of 1e-3 h read its curvature as 800 / dx; the capillary work ended at -2.9 % of the
            # impact energy, more than the drop's whole surface energy.  tests/test_surface_tension.py,
            # the readings' bound on random particle sets.)
            k = k / max(1.0 + k * d, 0.5)
            ra = axis_r[i]
            wa = min(ra / h, 1.0)
            k += wa * (-u0 / max(ra - d * u0, 0.5 * ra, 1e-3 * h)) + (1.0 - wa) * k
        elif dim == 3:
            k = k / max(1.0 + 0.5 * k * d, 0.5)      # the mean curvature with k_1 = k_2 (a sphere's offset)
        else:
            k = k / max(1.0 + k * d, 0.5)
        kappa[i] = k
        c = Ni * coef[i] * k / rho_phys[i]
        a_st[i, 0] = c * normal[i, 0]
        a_st[i, 1] = c * normal[i, 1]
        a_st[i, 2] = c * normal[i, 2]


@njit(parallel=True, cache=True)
def reliable_weight_sweep(box, x, m, rho, n_real, off, nbr, kid, h, s, normal, thr, Z, rows=None):
    """Z_b = sum_{c != b} N_c V_c W_bc: how much reliable surface b has around it, itself excluded
    (gather only; the neighbour lists hold no self-pair)."""
    ih = 1.0 / h
    dim = len(box)
    nq = n_real
    if rows is not None:
        nq = rows.shape[0]
    for bb in prange(nq):
        b = np.int64(bb)
        if rows is not None:
            b = np.int64(rows[bb])
        z = 0.0
        for p in range(off[b], off[b + 1]):
            c = nbr[p]
            Nc = reliable_normal(normal, c, h, thr)[1]
            if Nc == 0.0:
                continue
            d0, d1, d2, r2 = separation(x, b, c, box)
            z += Nc * m[c] / rho[c] * s * h * h * kernel_w(kid, dim, np.sqrt(r2) * ih)
        Z[b] = z


@njit(parallel=True, cache=True)
def delta_share_sweep(box, x, m, rho, n_real, off, nbr, kid, h, s, normal, thr, Z, H, rows=None):
    """H_a = sum_{b != a} V_b |n_b| W_ab / Z_b on the reliable particles: the delta function of every
    layer b near a (sum V |n| over a column is the same whatever the layers' spacing), shared out among
    b's reliable neighbours in proportion to their kernel weight N V W (b itself excluded, as in Z; the
    shares of each b sum to one)."""
    ih = 1.0 / h
    dim = len(box)
    nq = n_real
    if rows is not None:
        nq = rows.shape[0]
    for ii in prange(nq):
        i = np.int64(ii)
        if rows is not None:
            i = np.int64(rows[ii])
        H[i] = 0.0
        if reliable_normal(normal, i, h, thr)[1] == 0.0:
            continue
        g = 0.0
        for p in range(off[i], off[i + 1]):
            b = nbr[p]
            if Z[b] <= 0.0:
                continue
            nb = np.sqrt(normal[b, 0] ** 2 + normal[b, 1] ** 2 + normal[b, 2] ** 2)
            d0, d1, d2, r2 = separation(x, i, b, box)
            g += m[b] / rho[b] * nb * s * h * h * kernel_w(kid, dim, np.sqrt(r2) * ih) / Z[b]
        H[i] = g


def flat_surface_normals(kernel, dim: int, h: float, dx: float) -> np.ndarray:
    """|n| of the particle layers under a flat free surface of the square / cubic lattice (spacing dx,
    the body below the plane, the particles at depths (k + 1/2) dx), from the outermost inwards, over
    the kernel's support."""
    return np.abs(flat_surface_gradient(kernel, dim, h, dx))


def flat_surface_gradient(kernel, dim: int, h: float, dx: float) -> np.ndarray:
    """The surface-normal component of grad C, signed, in each particle layer under a flat free surface
    of the scene's lattice (as :func:`flat_surface_normals`; negative: the gradient points into the
    body)."""
    R = kernel.support * h
    n = int(np.ceil(R / dx)) + 1
    g = (np.arange(-n, n + 1)) * dx
    out = []
    for k in range(n + 1):                   # the particle at depth (k + 1/2) dx below the surface
        z_i = -(k + 0.5) * dx
        axes = np.meshgrid(*([g] * (dim - 1) + [-(np.arange(2 * n + k + 2) + 0.5) * dx]), indexing="ij")
        L = np.stack([a.ravel() for a in axes], axis=1)
        rel = np.zeros_like(L)
        rel[:, :-1] = -L[:, :-1]            # x_i - x_j with x_i at the origin of the tangential axes
        rel[:, -1] = z_i - L[:, -1]
        r = np.linalg.norm(rel, axis=1)
        keep = (r > 0) & (r < R)
        grad = kernel.grad(rel[keep], h, dim) * dx ** dim
        out.append(float(grad[:, -1].sum()))
    return np.array(out)


def force_depth(weights, dx: float) -> float:
    """The force-weighted mean depth below a flat surface of forces ``weights`` on the particle layers
    at depths (k + 1/2) dx (signed weights: a layer pulled the other way counts against): where a mode's
    flow, (r / R)^(n - 1) of the surface's, does the restoring work (docs/journal, "The second error: the
    force's depth")."""
    w = np.asarray(weights, dtype=float)
    return float(np.sum(w * (np.arange(len(w)) + 0.5) * dx) / np.sum(w))


def flat_surface_depth_scale(kernel, dim: int, h: float, dx: float) -> float:
    """(dx / 2) / ((C - 1/2) / |grad C|) for the outer layer of a flat free surface of the scene's lattice
    (spacing dx, kernel at h; C = V W(0) + sum V W): the factor that turns the first-order depth estimate
    (C - 1/2) / |grad C| into the outer layer's true depth below the body's boundary, dx / 2 (0.83 for the
    quintic at h = dx in 2D and 3D: the estimate reads 0.60 dx).  Computed from the lattice, as S is."""
    R = kernel.support * h
    n = int(np.ceil(R / dx)) + 1
    g = np.arange(-n, n + 1) * dx
    axes = np.meshgrid(*([g] * (dim - 1) + [-(np.arange(2 * n + 2) + 0.5) * dx]), indexing="ij")
    L = np.stack([a.ravel() for a in axes], axis=1)
    rel = L.copy()
    rel[:, :-1] = -L[:, :-1]
    rel[:, -1] = -0.5 * dx - L[:, -1]
    r = np.linalg.norm(rel, axis=1)
    C = float(np.sum(kernel.norm(dim, h) * np.array([kernel.shape(dim, q) for q in r / h])) * dx ** dim)
    gradC = flat_surface_normals(kernel, dim, h, dx)[0]                   # |grad C| of the outer layer, 1/m
    return float((0.5 * dx) / ((C - 0.5) / gradC))


def delta_calibration(kernel, dim: int, h: float, dx: float) -> float:
    """S = sum over a column of a flat free surface of the scene's lattice of |n| dx, every layer:
    what the sampled delta function integrates to across the surface (0.487 for the quintic at
    h = dx; the continuum's 1/2).  Summed over every layer it does not depend on the layers' spacing
    (a disc at 20 per diameter: 0.486 / 0.487 / 0.487 / 0.486 at 1.25 / 1 / 0.83 / 0.625 x the
    spacing across its surface), where the filtered outer layer alone does (0.481 / 0.452 / 0.404 /
    0.322)."""
    nz = flat_surface_normals(kernel, dim, h, dx)
    return float(np.sum(nz) * dx)


#: where the curvature is read: at the particle (Morris's kappa = -div n^ there) or on the surface itself
CURVATURE_AT = Param("curvature_at", "particle", "1", "where the curvature is taken: 'particle' (Morris's -div n^ at the "
                     "reliable particle, the level set through it, a depth d ~ dx/2 inside: k / (1 - k d), 5 % high "
                     "for a drop of 20 particles across) or 'surface' (corrected to the surface: k / (1 + k d) per principal "
                     "curvature, d = c (C - 1/2) / |grad C| with c from the scene's lattice, so that a flat surface's outer "
                     "layer reads dx/2; in 3D the two principal curvatures taken equal) or 'half_force_depth' (on the "
                     "level set half the capillary force's depth d_F below the surface, d_F its force-weighted mean "
                     "depth on a flat surface of the scene's lattice: the static curvature is then high by d_F / 2R "
                     "instead of d / R, and a mode-2 oscillation's curvature bias cancels the force's depth to first "
                     "order, as the particle reading's roughly does; balanced_csf's default: it passes T1 and T2 in "
                     "2D, (r, z) and 3D, where the particle reading fails T1 by 5.3 % in (r, z) and 3D).  Off the "
                     "particle the meridional curvature is kept within 2 k and the ring's radius above r / 2",
                     choices=("particle", "surface", "half_force_depth"))


@register("surface_tension", "csf", params=[
    Param("normal_threshold", 0.2, "1", "Morris's reliable-normal filter, made continuous: a normal counts fully where "
          "|grad C| h exceeds 1.5 times it, not at all below half of it (a smoothstep between). A flat free surface of "
          "the quintic lattice at h = dx has |grad C| h = 0.46 in its outer layer and 0.04 in the next; Morris (2000) "
          "switches at 0.01 for a colour jump between two fluids. A hard switch pumped energy into the surface: at 0.1 "
          "(T2, 20 per diameter) 3.4 % of the oscillation energy in 3 periods and growing, and at 0.25 the static "
          "drop's pressure missed Laplace's by 54 %",
          low=0.0, low_open=True, high=0.6,
          why="0 would take every bulk particle's noise for a surface; above 0.6 a flat surface's outer layer (0.46) "
              "no longer counts fully"),
    CURVATURE_AT,
])
class CSF(SurfaceTension):
    """Continuum surface force for a free surface, with Morris's (2000) reliable-normal filter."""

    active = True
    name = "csf"

    #: derived at allocation from the particles' spacing then (the scene's lattice); a restart's
    #: allocation sees a compressed drop, so they come back with the checkpoint
    carried = ("dx", "S", "dscale", "dread")

    def __init__(self, normal_threshold=0.2, curvature_at="particle"):
        self.threshold = float(normal_threshold)
        self.curvature_at = str(curvature_at)
        self.S = None

    def setup(self, mech, materials):
        self.sigma = material_sigma(materials)

    def allocate(self, p, mech):
        self.dx = lattice_spacing(p, mech)
        self.S = delta_calibration(mech.kernel, mech.dim, mech.h, self.dx)
        self.w0 = mech.kernel.norm(mech.dim, mech.h) * mech.kernel.shape(mech.dim, 0.0)     # W(0)
        p.add("a_st", (3,))
        p.add("st_n", (3,))
        p.add("kappa")
        p.add("st_Z")
        self.dscale, self.dread = 1.0, 0.0
        if self.reads_concentration:
            p.add("st_C")
            self.dscale = flat_surface_depth_scale(mech.kernel, mech.dim, mech.h, self.dx)
        if self.curvature_at == "half_force_depth":
            self.dread = 0.5 * self.flat_force_depth(mech.kernel, mech.dim, mech.h, self.dx)

    @property
    def reads_concentration(self) -> bool:
        """Whether the curvature is moved off the particle (it needs the particle's depth, from C)."""
        return self.curvature_at in ("surface", "half_force_depth")

    def flat_force_depth(self, kernel, dim, h, dx) -> float:
        """d_F of this model's force on a flat surface of the lattice: the delta function V |n| shared onto
        the reliable layers, weighted here by their reliability (exact where only the outer layer is
        reliable, as for the quintic at h = dx: d_F = dx / 2)."""
        nz = flat_surface_normals(kernel, dim, h, dx)
        return force_depth(np.array([reliability(a, h, self.threshold) for a in nz]) * nz, dx)

    def curvature(self, p, nl, mech, coef, liquid):
        """The passes both CSF models share: the concentration's normal (st_n), the reliable weight Z
        (st_Z; both synced to the mirror ghosts) and Morris's curvature (kappa) on the reliable
        particles, with a_st = N coef kappa n / rho where coef > 0.  Only where the melt's force reads
        them (``liquid``: int8 over all particles): kappa and Z on the melt and its neighbours, the
        normals one support further (:func:`sphv.surface_tension.melt_halo`); zero elsewhere, so a
        conduction-dominated scene with a small drop on a large block pays for the drop only.
        Returns (the pair density, the melt rows, the melt-and-neighbour rows)."""
        nr = p.n_real
        kern = mech.kernel
        rho_s = mech.geometry.pair_density(p) if mech.axisymmetric else p.rho
        ghosts = p.ghosts is not None and p.ghosts.n
        src = p.ghosts.src if ghosts else np.zeros(0, np.int64)
        rows0, rows1, rows2 = melt_halo(liquid, nr, nl.off, nl.nbr, src)
        for f in ("st_n", "st_Z", "kappa", "a_st") + (("st_C",) if self.reads_concentration else ()):
            p[f][:] = 0.0
        conc = p["st_C"] if self.reads_concentration else None
        normal_sweep(mech.box, p.x, p.m, rho_s, nr, nl.off, nl.nbr, kern.kid, mech.h, mech.s, p["st_n"], self.w0, conc,
                     rows2)
        if ghosts:
            sync_mirrors(p, ("st_n",))
        # Z_b = sum N V W over b's reliable neighbours: Morris's renormalisation of the curvature, and the
        # denominator of the delta function's share
        reliable_weight_sweep(mech.box, p.x, p.m, rho_s, nr, nl.off, nl.nbr, kern.kid, mech.h, mech.s,
                              p["st_n"], self.threshold, p["st_Z"], rows1)
        if ghosts:
            sync_mirrors(p, ("st_Z",))
        axis_r = np.abs(p.x[:, 0]) if mech.axisymmetric else np.empty(0)
        curvature_sweep(mech.box, p.x, p.m, rho_s, p.rho, nr, nl.off, nl.nbr, kern.kid, mech.h, mech.s, self.w0,
                        p["st_n"], self.threshold, coef, axis_r, p["st_Z"], p["kappa"], p["a_st"], conc, self.dscale,
                        rows1, self.dread)
        return rho_s, rows0, rows1

    def apply(self, p, nl, mech, liquid):
        nr = p.n_real
        kern = mech.kernel
        rho_s, rows0, _ = self.curvature(p, nl, mech, np.where(liquid != 0, self.sigma[p.mat], 0.0) / self.S, liquid)
        # the delta function's share: a_st above is N sigma kappa n / (S rho); it becomes
        # N sigma kappa n^ H / (S rho) (N V H: every layer's sum V |n| shared out among the reliable
        # particles in proportion to N V W)
        H = np.zeros(nr)
        delta_share_sweep(mech.box, p.x, p.m, rho_s, nr, nl.off, nl.nbr, kern.kid, mech.h, mech.s,
                          p["st_n"], self.threshold, p["st_Z"], H, rows0)
        nn = np.linalg.norm(p["st_n"][:nr], axis=1)
        scale = np.divide(H, nn, out=np.zeros(nr), where=nn > 0)     # a reliable particle's share is N V W / Z
        p["a_st"][:nr] *= scale[:, None]
        p["dvdt"][:nr] += p["a_st"][:nr]

    def describe(self) -> dict:
        return {"model": "csf", "delta_calibration_S": self.S, "normal_threshold": self.threshold,
                "curvature_at": self.curvature_at}
