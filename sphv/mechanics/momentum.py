"""The seed's symmetrised momentum equation (eq. 11) and the matching velocity gradient.

    dv_a/dt  = sum_b m_b / (rho_a rho_b) (sigma_a + sigma_b) . grad_a W_ab  -  sum_b m_b Pi_ab grad_a W_ab
    L_a      = sum_b V_b (v_b - v_a) (x) grad_a W_ab                (velocity gradient, dv_i/dx_j)
    de_a/dt  = (1/rho_a) sigma_a : L_a  +  1/2 sum_b m_b Pi_ab (v_a - v_b) . grad_a W_ab

Stress is stored symmetric as (xx, yy, zz, xy, xz, yz), positive in tension (sigma = -P I + s).
Pairs exchange equal and opposite momentum, so linear momentum is conserved to round-off, and with
this L the stress power balances the kinetic energy exactly:
sum_a m_a v_a . a_a = -sum_a V_a sigma_a : L_a  (the seed's eq. 13, in this sign convention).
Angular momentum is exact for isotropic stress (pressure) and the artificial viscosity (central
pair forces); an anisotropic deviatoric stress makes the pair force non-central and breaks it
(Bonet & Lok 1999 restore it with a corrected kernel gradient).

Artificial viscosity (Monaghan 1992, docs/references.md §5d): Pi_ab = (-alpha cbar mu + beta mu^2)/rhobar
for approaching pairs, mu = h v_ab . x_ab / (r^2 + 0.01 h^2).

Corrected gradient (``gradient: corrected``; Randles & Libersky 1996, Bonet & Lok 1999): with the
discrete moment matrix A_a = sum_b V_b (x_b - x_a) (x) grad_a W_ab (symmetric, since grad W is
parallel to x_ab; the lattice first moment times I in a full neighbourhood, less at a free
surface) and B_a = A_a^-1, the kernel gradient of a's sums is B_a grad_a W_ab.  Then

    L_a     = (sum_b V_b (v_b - v_a) (x) grad_a W_ab) B_a          (exact for a linear velocity)
    dv_a/dt = sum_b m_b / (rho_a rho_b) (sigma_a B_a + sigma_b B_b) . grad_a W_ab  - AV

The pair force stays equal and opposite (linear momentum exact), the variational pairing keeps
sum m v.a = -sum V sigma : L (eq. 13, energy exact), and because sum_b V_b (x_b - x_a) (x) B_a grad W
= I, the torque sum_a V_a eps : (sigma_a) vanishes for symmetric stress: angular momentum is
exact too, deviatoric stress included (M1).  The artificial viscosity and stress keep the plain
(central) gradient.  A particle whose moment matrix has an eigenvalue below LAMBDA_MIN = 0.2 (of the
full neighbourhood's 1) keeps B = I: a sparse neighbourhood (a spray particle, the tip of a
filament) would otherwise get a large B, and with it forces that the acoustic time step does not
cover (a drop impact blew up so).  A lattice's face, edge and corner particles (smallest
eigenvalues 0.50, 0.29, 0.22 for the quintic spline at h = dx) keep their correction.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit, prange

from ..dissipation import pair_continuity, pair_dissipation
from ..kernels import kernel_fac, kernel_w
from ..pairs import separation
from ..thermal.pairwise import heat_pair
from ..jit import INLINE

#: smallest eigenvalue of the moment matrix for which the corrected gradient is used (else B = I)
LAMBDA_MIN = 0.2


@njit(cache=True, inline=INLINE)
def _smallest_eigenvalue(a00, a11, a22, a01, a02, a12, dim):
    """Smallest eigenvalue of a symmetric matrix (the dim x dim block; closed forms)."""
    if dim == 1:
        return a00
    if dim == 2:
        m = 0.5 * (a00 + a11)
        d = 0.5 * (a00 - a11)
        return m - np.sqrt(d * d + a01 * a01)
    q = (a00 + a11 + a22) / 3.0
    p1 = a01 * a01 + a02 * a02 + a12 * a12
    p2 = (a00 - q) ** 2 + (a11 - q) ** 2 + (a22 - q) ** 2 + 2.0 * p1
    if p2 <= 1e-30 * q * q:
        return q
    pp = np.sqrt(p2 / 6.0)
    b00, b11, b22 = (a00 - q) / pp, (a11 - q) / pp, (a22 - q) / pp
    b01, b02, b12 = a01 / pp, a02 / pp, a12 / pp
    r = 0.5 * (b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02))
    r = min(1.0, max(-1.0, r))
    phi = np.arccos(r) / 3.0
    return q + 2.0 * pp * np.cos(phi + 2.0 * np.pi / 3.0)


@njit(cache=True, inline=INLINE)
def _tension(w, eps, rho):
    return -eps * w / (rho * rho) if w > 0.0 else 0.0


@njit(parallel=True, cache=True)
def artificial_stress_tensor(sig, rho, eps, n_real, R):
    """Monaghan (2000) / Gray et al. (2001): in the principal frame of each particle's stress,
    R'_aa = -eps sigma'_aa / rho^2 where sigma'_aa is tensile (> 0), else 0; rotated back.
    In-plane stress (xz = yz = 0: every 1D/2D state) takes the closed-form 2x2 rotation, zz being
    principal; a general 3D stress the symmetric eigen-decomposition."""
    for i in prange(n_real):
        if sig[i, 4] == 0.0 and sig[i, 5] == 0.0:
            a, b, c = sig[i, 0], sig[i, 1], sig[i, 3]
            th = 0.5 * np.arctan2(2.0 * c, a - b)
            cs, sn = np.cos(th), np.sin(th)
            s1 = a * cs * cs + 2.0 * c * sn * cs + b * sn * sn
            s2 = a * sn * sn - 2.0 * c * sn * cs + b * cs * cs
            r1 = _tension(s1, eps, rho[i])
            r2 = _tension(s2, eps, rho[i])
            R[i, 0] = r1 * cs * cs + r2 * sn * sn
            R[i, 1] = r1 * sn * sn + r2 * cs * cs
            R[i, 2] = _tension(sig[i, 2], eps, rho[i])
            R[i, 3] = (r1 - r2) * sn * cs
            R[i, 4] = 0.0
            R[i, 5] = 0.0
            continue
        A = np.empty((3, 3))
        A[0, 0] = sig[i, 0]
        A[1, 1] = sig[i, 1]
        A[2, 2] = sig[i, 2]
        A[0, 1] = A[1, 0] = sig[i, 3]
        A[0, 2] = A[2, 0] = sig[i, 4]
        A[1, 2] = A[2, 1] = sig[i, 5]
        w, Q = np.linalg.eigh(A)
        r = np.zeros(3)
        for k in range(3):
            r[k] = _tension(w[k], eps, rho[i])
        B = Q @ np.diag(r) @ Q.T
        R[i, 0] = B[0, 0]
        R[i, 1] = B[1, 1]
        R[i, 2] = B[2, 2]
        R[i, 3] = B[0, 1]
        R[i, 4] = B[0, 2]
        R[i, 5] = B[1, 2]


@njit(parallel=True, cache=True)
def corrected_gradient_matrix(x, m, rho, n_real, off, nbr, box, kid, h, s, B):
    """B_a = A_a^-1 (symmetric, stored xx yy zz xy xz yz) for the real particles; the unused
    dimensions of 1D and 2D keep 1 on the diagonal."""
    ih = 1.0 / h
    for i in prange(n_real):
        a00 = 0.0
        a11 = 0.0
        a22 = 0.0
        a01 = 0.0
        a02 = 0.0
        a12 = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            c = -m[j] / rho[j] * s * kernel_fac(kid, len(box), np.sqrt(r2) * ih)     # (x_b - x_a) (x) grad W = -f x_ab x_ab
            a00 += c * d0 * d0
            if len(box) >= 2:
                a11 += c * d1 * d1
                a01 += c * d0 * d1
            if len(box) == 3:
                a22 += c * d2 * d2
                a02 += c * d0 * d2
                a12 += c * d1 * d2
        dim = len(box)
        if dim < 3:
            a22, a02, a12 = 1.0, 0.0, 0.0
        if dim < 2:
            a11, a01 = 1.0, 0.0
        c00 = a11 * a22 - a12 * a12
        c01 = a02 * a12 - a01 * a22
        c02 = a01 * a12 - a02 * a11
        det = a00 * c00 + a01 * c01 + a02 * c02
        if not (_smallest_eigenvalue(a00, a11, a22, a01, a02, a12, dim) >= LAMBDA_MIN and det > 0.0):
            B[i, 0] = 1.0
            B[i, 1] = 1.0
            B[i, 2] = 1.0
            B[i, 3] = 0.0
            B[i, 4] = 0.0
            B[i, 5] = 0.0
            continue
        idet = 1.0 / det
        B[i, 0] = c00 * idet
        B[i, 1] = (a00 * a22 - a02 * a02) * idet
        B[i, 2] = (a00 * a11 - a01 * a01) * idet
        B[i, 3] = c01 * idet
        B[i, 4] = c02 * idet
        B[i, 5] = (a01 * a02 - a00 * a12) * idet


#: Monaghan's artificial stress as a pair term: the particles' tensors R, exponent n, w(dp)
ArtificialStress = namedtuple("ArtificialStress", "R n w_dp")
#: XSPH (Monaghan 1989) as a pair term, epsilon and the kernel normalisation sigma_d / h^d:
#: xdot_a = v_a + eps sum_b 2 m_b / (rho_a + rho_b) (v_b - v_a) W_ab, pairwise antisymmetric in m_a m_b,
#: so the centre of mass moves at the mean velocity (sum m xdot = sum m v)
XSPH = namedtuple("XSPH", "eps norm")


@njit(cache=True, inline=INLINE)
def _stress_pair(sig, B, i, j, c, w0, w1, w2, box):
    """c (sigma_a + sigma_b) . grad W, or with the corrected gradient c (sigma_a B_a + sigma_b B_b) . grad W.
    Every row (the three components of the force: a 1D or 2D body may shear out of its plane), only
    the gradient's columns within the dimension."""
    if B is None:
        sxx = sig[i, 0] + sig[j, 0]
        sxy = sig[i, 3] + sig[j, 3]
        sxz = sig[i, 4] + sig[j, 4]
        if len(box) == 1:
            return c * (sxx * w0), c * (sxy * w0), c * (sxz * w0)
        syy = sig[i, 1] + sig[j, 1]
        syz = sig[i, 5] + sig[j, 5]
        if len(box) == 2:
            return c * (sxx * w0 + sxy * w1), c * (sxy * w0 + syy * w1), c * (sxz * w0 + syz * w1)
        szz = sig[i, 2] + sig[j, 2]
        return (c * (sxx * w0 + sxy * w1 + sxz * w2), c * (sxy * w0 + syy * w1 + syz * w2),
                c * (sxz * w0 + syz * w1 + szz * w2))
    t0 = B[i, 0] * w0 + B[i, 3] * w1 + B[i, 4] * w2
    t1 = B[i, 3] * w0 + B[i, 1] * w1 + B[i, 5] * w2
    t2 = B[i, 4] * w0 + B[i, 5] * w1 + B[i, 2] * w2
    b0 = B[j, 0] * w0 + B[j, 3] * w1 + B[j, 4] * w2
    b1 = B[j, 3] * w0 + B[j, 1] * w1 + B[j, 5] * w2
    b2 = B[j, 4] * w0 + B[j, 5] * w1 + B[j, 2] * w2
    return (c * (sig[i, 0] * t0 + sig[i, 3] * t1 + sig[i, 4] * t2 + sig[j, 0] * b0 + sig[j, 3] * b1 + sig[j, 4] * b2),
            c * (sig[i, 3] * t0 + sig[i, 1] * t1 + sig[i, 5] * t2 + sig[j, 3] * b0 + sig[j, 1] * b1 + sig[j, 5] * b2),
            c * (sig[i, 4] * t0 + sig[i, 5] * t1 + sig[i, 2] * t2 + sig[j, 4] * b0 + sig[j, 5] * b1 + sig[j, 2] * b2))


@njit(cache=True, inline=INLINE)
def _artificial_stress_pair(art, i, j, wq, mj, w0, w1, w2, box):
    """m_b (R_a + R_b) f^n . grad W with f = w(q) / w(dp) (Monaghan 2000): every row, the columns
    within the dimension."""
    R = art.R
    fn = (wq / art.w_dp) ** art.n * mj
    rxx = (R[i, 0] + R[j, 0]) * fn
    rxy = (R[i, 3] + R[j, 3]) * fn
    rxz = (R[i, 4] + R[j, 4]) * fn
    if len(box) == 1:
        return rxx * w0, rxy * w0, rxz * w0
    ryy = (R[i, 1] + R[j, 1]) * fn
    ryz = (R[i, 5] + R[j, 5]) * fn
    if len(box) == 2:
        return rxx * w0 + rxy * w1, rxy * w0 + ryy * w1, rxz * w0 + ryz * w1
    rzz = (R[i, 2] + R[j, 2]) * fn
    return rxx * w0 + rxy * w1 + rxz * w2, rxy * w0 + ryy * w1 + ryz * w2, rxz * w0 + ryz * w1 + rzz * w2


#: the pairwise Newtonian viscosity's data (sphv.mechanics.kinds.PairwiseNewtonian): each particle's
#: dynamic viscosity (0 where it is not melt), Pa s
PairViscosity = namedtuple("PairViscosity", "mu")


@njit(cache=True, inline=INLINE)
def _viscous_pair(visc, i, j, d0, d1, d2, r2, f, u0, u1, u2, m, rho):
    """One pair's viscous acceleration of i and heating (per unit mass of i): the Laplacian part
    (1/rho) div(mu grad v) of a Newtonian melt's (1/rho) div(2 mu dev D) (Morris, Fox & Zhu 1997),

        a_ab = m_b (mu_a + mu_b) / (rho_a rho_b) G u,   u = v_b - v_a, G = -W'(r)/r >= 0,

    2 sum V_b u G ~ lap v over a full neighbourhood (the kernel's second moment, which a lattice
    keeps to 1e-3 at h = dx with the quintic spline).  G is finite as r -> 0 (W' ~ r W''(0)), so
    Morris's regularisation r^2 / (r^2 + 0.01 h^2), a fixed -0.5 % of the operator at h = dx that does
    not converge away, is left out.  The rest of the operator, (mu/3) grad div v
    for uniform mu, is an isotropic stress (mu/3) tr(D) I in sigma (assemble_stress's ``mu_iso``).
    (A line-of-centres form, Espanol & Revenga 2003, would carry it in the pair term, but it rests on
    the fourth moment, which a square lattice at h = dx misses by 17 % (xxyy 0.208 against 1/4),
    a 2 % error of the decay rate that does not converge.)  The force is antisymmetric (momentum
    exact; not along x_ab, so angular momentum is not); the heating e = 1/2 a_ab . u >= 0 is the
    pair's work."""
    g = -f * m[j] * (visc.mu[i] + visc.mu[j]) / (rho[i] * rho[j])
    if g == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    a0 = g * u0
    a1 = g * u1
    a2 = g * u2
    return a0, a1, a2, 0.5 * (a0 * u0 + a1 * u1 + a2 * u2)


@njit(cache=True, inline=INLINE)
def _stress_row0_j(sig, B, j, c, w0, w1, w2, box):
    """c (sigma_b . grad W)_0, or c (sigma_b B_b . grad W)_0: the r-row of b's share of the stress term."""
    if B is None:
        if len(box) == 1:
            return c * sig[j, 0] * w0
        return c * (sig[j, 0] * w0 + sig[j, 3] * w1 + sig[j, 4] * w2)
    b0 = B[j, 0] * w0 + B[j, 3] * w1 + B[j, 4] * w2
    b1 = B[j, 3] * w0 + B[j, 1] * w1 + B[j, 5] * w2
    b2 = B[j, 4] * w0 + B[j, 5] * w1 + B[j, 2] * w2
    return c * (sig[j, 0] * b0 + sig[j, 3] * b1 + sig[j, 4] * b2)


@njit(cache=True, inline=INLINE)
def _row_times_b(L, B, i, k, r0, r1, r2):
    """Row (r0, r1, r2) of the velocity gradient times the symmetric B_a, into L[i, k:k + 3]."""
    L[i, k] = r0 * B[i, 0] + r1 * B[i, 3] + r2 * B[i, 4]
    L[i, k + 1] = r0 * B[i, 3] + r1 * B[i, 1] + r2 * B[i, 5]
    L[i, k + 2] = r0 * B[i, 4] + r1 * B[i, 5] + r2 * B[i, 2]


@njit(cache=True, inline=INLINE)
def _axis_times_b(axis_q, B, i, q0, q1):
    """The (r, z) axis term's (Q_0, Q_1) into axis_q[i]: as L, the gradient columns times B_a when corrected."""
    if B is not None:
        axis_q[i, 0] = q0 * B[i, 0] + q1 * B[i, 3]
        axis_q[i, 1] = q0 * B[i, 3] + q1 * B[i, 1]
    else:
        axis_q[i, 0] = q0
        axis_q[i, 1] = q1


def momentum_sweep(box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat, xsph, dvdt, L, de_av,
                   dedt_th, xdot, cont=None, drho_d=None, axis_q=None, rows=None, visc=None, de_visc=None,
                   mech=None):
    """The pair sweep (:func:`_momentum_sweep`, whose docstring says what each argument does), every
    argument passed to it explicitly: numba types an omitted argument (``omitted(default=None)``) apart
    from a ``None`` passed, so callers that leave the tail out and callers that spell it out would
    compile (and cache) the same sweep twice; each compile of this sweep takes 20-30 s."""
    return _momentum_sweep(box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat, xsph, dvdt, L,
                           de_av, dedt_th, xdot, cont, drho_d, axis_q,
                           np.arange(n_real, dtype=np.int64) if rows is None else rows, visc, de_visc, mech)


@njit(parallel=True, cache=True)
def _momentum_sweep(box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat, xsph, dvdt, L, de_av,
                    dedt_th, xdot, cont, drho_d, axis_q, rows, visc, de_visc, mech):
    """One pass over the pairs for the whole thermo-mechanical right-hand side (sphv.pairs):

    * always: the stress term (``B``: None for the kernel gradient, else the corrected-gradient
      matrices of corrected_gradient_matrix) into ``dvdt``, and the velocity gradient into ``L``
      (times B_a when corrected);
    * ``diss``: a dissipation model's named tuple (sphv.dissipation; None: no dissipation), its
      acceleration into ``dvdt`` and heating into ``de_av``;
    * ``art``: an :data:`ArtificialStress` (None: off), its acceleration and work (into ``de_av``,
      so eq. (13) still balances);
    * ``heat``: a conduction pair term (sphv.thermal.pairwise.PairHeat; None: off), its rate into
      ``dedt_th``: one pair loop for a thermo-mechanical evaluation;
    * ``xsph``: an :data:`XSPH` (None: off), the smoothed velocity into ``xdot``;
    * ``visc``: a :data:`PairViscosity` (None: the melt's viscosity, if any, is in ``sig``), its
      acceleration into ``dvdt`` and its heating into ``de_visc``;
    * ``cont``: a dissipation model's continuity term (sphv.dissipation.pair_continuity; None: off),
      its d rho / dt into ``drho_d``;
    * ``axis_q``: axisymmetric (r, z) (None: Cartesian).  The caller passes the ring-weighted fields
      (m the ring masses, rho the areal density eta = 2 pi r rho, sig the ring stress 2 pi r sigma;
      sphv.mechanics.solid.Mechanics.compute).  A neighbour behind the axis (x_b[0] < 0, a mirror
      ghost) enters the r-row of the stress term with the opposite sign: the ring weight of the
      r-row is then the signed radius, linear through the axis, so a uniform pressure exerts no
      force on the particles beside the axis (with |r| its kink left ~1 P / (rho dx) there); the
      z-row keeps |r|, which keeps the z-momentum exact.  The r-row's ghost velocities that this
      pairs with are accumulated per particle into ``axis_q`` (n, 2): Q_k = sum over those ghosts
      of V_b v_b,r dW/dx_k (times B_a, as L), and the caller adds -2 (sigma_rr Q_0 + sigma_rz Q_1) / rho to de/dt,
      which keeps eq. (13), the total energy, exact.

    A term's outputs are arguments of their own, not fields of its named tuple: numba 0.68 loses
    writes made through a named tuple's array attribute inside ``prange`` (reads are fine).

    ``rows``: the real particles to compute (int64 indices; None in :func:`momentum_sweep`: all ``n_real``),
    the others' outputs left as they are (the dormant clamped substrate: sphv.mechanics.solid,
    :func:`dormant_rows`).

    ``mech``: per particle (ghosts included), whether it takes part in the mechanics (None: all).  A
    neighbour that does not (the thermal-only substrate below an absorbing interface) adds its
    conduction and nothing else: to the mechanical particles it is not there, a free surface.

    ``rows`` is always an index array (the wrapper passes every real particle for None), not a
    None-or-array type as the terms are: it belongs to the scene's dormant zone, not to its physics, and
    it doubled the compiled sweeps (one compile 20-30 s).  Measured in one process, the old and the new
    sweep alternating (1 thread, 60 calls each, the median of the pairs' ratios): 1.005-1.019 x the old
    sweep's time in 2D and 3D, within the machine's noise.  Runtime switches for ``mech`` as well cost
    1.01-1.03, with ``axis_q`` too 1.04-1.07 in 2D, with ``B`` too about 1.09 (an uncorrected scene then
    carries the corrected path): not kept (2026-12-17).

    ``box``: the periods, one per dimension (sphv.pairs.box_of).  Each combination of terms and
    dimension compiles (and caches) its own sweep; a term that is None costs nothing."""
    ih = 1.0 / h
    for ii in prange(rows.shape[0]):
        i = np.int64(rows[ii])
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        g0 = g1 = g2 = g3 = g4 = g5 = g6 = g7 = g8 = 0.0     # the velocity gradient (scalars: registers)
        eav = 0.0
        q = 0.0
        x0 = 0.0
        x1 = 0.0
        x2 = 0.0
        rd = 0.0
        qa0 = 0.0
        qa1 = 0.0
        ev = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            qr = np.sqrt(r2) * ih
            f = s * kernel_fac(kid, len(box), qr)
            if mech is not None and not mech[j]:
                if heat is not None:
                    q += heat_pair(heat, i, j, m, rho, f, r2)
                continue
            w0 = f * d0
            w1 = f * d1
            w2 = f * d2
            c = m[j] / (rho[i] * rho[j])
            t0, t1, t2 = _stress_pair(sig, B, i, j, c, w0, w1, w2, box)
            vj = m[j] / rho[j]
            if axis_q is not None:
                if x[j, 0] < 0.0:           # behind the axis: the r-row with the signed ring weight
                    t0 -= 2.0 * _stress_row0_j(sig, B, j, c, w0, w1, w2, box)
                    qa0 += vj * v[j, 0] * w0
                    qa1 += vj * v[j, 0] * w1
            a0 += t0
            a1 += t1
            a2 += t2
            u0 = v[j, 0] - v[i, 0]
            u1 = v[j, 1] - v[i, 1]
            u2 = v[j, 2] - v[i, 2]
            g0 += vj * u0 * w0
            g3 += vj * u1 * w0
            g6 += vj * u2 * w0
            if len(box) >= 2:
                g1 += vj * u0 * w1
                g4 += vj * u1 * w1
                g7 += vj * u2 * w1
            if len(box) == 3:
                g2 += vj * u0 * w2
                g5 += vj * u1 * w2
                g8 += vj * u2 * w2
            if heat is not None:
                q += heat_pair(heat, i, j, m, rho, f, r2)
            if art is not None or xsph is not None:
                wq = kernel_w(kid, len(box), qr)
                if art is not None:
                    b0, b1, b2 = _artificial_stress_pair(art, i, j, wq, m[j], w0, w1, w2, box)
                    a0 += b0
                    a1 += b1
                    a2 += b2
                    eav += 0.5 * (u0 * b0 + u1 * b1 + u2 * b2)
                if xsph is not None:
                    cx = 2.0 * m[j] * (xsph.norm * wq) / (rho[i] + rho[j])
                    x0 += cx * u0
                    x1 += cx * u1
                    x2 += cx * u2
            if diss is not None:
                e0, e1, e2, ee = pair_dissipation(diss, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho)
                a0 += e0
                a1 += e1
                a2 += e2
                eav += ee
            if visc is not None:
                c0, c1, c2, ce = _viscous_pair(visc, i, j, d0, d1, d2, r2, f, u0, u1, u2, m, rho)
                a0 += c0
                a1 += c1
                a2 += c2
                ev += ce
            if cont is not None:
                rd += pair_continuity(cont, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho)
        dvdt[i, 0] = a0
        dvdt[i, 1] = a1
        dvdt[i, 2] = a2
        if B is not None:   # L = g B_a (row r of g times B)
            _row_times_b(L, B, i, 0, g0, g1, g2)
            _row_times_b(L, B, i, 3, g3, g4, g5)
            _row_times_b(L, B, i, 6, g6, g7, g8)
        else:
            L[i, 0] = g0
            L[i, 1] = g1
            L[i, 2] = g2
            L[i, 3] = g3
            L[i, 4] = g4
            L[i, 5] = g5
            L[i, 6] = g6
            L[i, 7] = g7
            L[i, 8] = g8
        de_av[i] = eav
        if heat is not None:
            dedt_th[i] = q / rho[i]
        if xsph is not None:
            xdot[i, 0] = v[i, 0] + xsph.eps * x0
            xdot[i, 1] = v[i, 1] + xsph.eps * x1
            xdot[i, 2] = v[i, 2] + xsph.eps * x2
        if cont is not None:
            drho_d[i] = rd
        if visc is not None:
            de_visc[i] = ev
        if axis_q is not None:
            _axis_times_b(axis_q, B, i, qa0, qa1)


@njit(parallel=True, cache=True)
def dormant_rows(fixed, n_real, off, nbr):
    """(active, dormant): the real particles to sweep, and the clamped ones with only clamped neighbours
    (``fixed`` over every particle, ghosts included).  A dormant particle is at rest among particles at
    rest: its velocity gradient, dissipation, XSPH and Riemann continuity terms are exact zeros and its
    acceleration is held at zero, so skipping it changes nothing but its conduction, which
    :func:`heat_rows` supplies."""
    dorm = np.zeros(n_real, np.bool_)
    for i in prange(n_real):
        if fixed[i]:
            ok = True
            for p in range(off[i], off[i + 1]):
                if not fixed[nbr[p]]:
                    ok = False
                    break
            dorm[i] = ok
    return np.flatnonzero(~dorm), np.flatnonzero(dorm)


@njit(parallel=True, cache=True)
def heat_rows(box, x, m, rho, rows, off, nbr, kid, h, s, heat, dedt_th):
    """The fused conduction term of :func:`momentum_sweep` alone, for ``rows`` (the same arithmetic,
    so the same bits as the sweep would give them)."""
    ih = 1.0 / h
    for ii in prange(rows.shape[0]):
        i = np.int64(rows[ii])
        q = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            f = s * kernel_fac(kid, len(box), np.sqrt(r2) * ih)
            q += heat_pair(heat, i, j, m, rho, f, r2)
        dedt_th[i] = q / rho[i]


@njit(parallel=True, cache=True)
def stress_power(sig, L, rho, n_real, out):
    """(1/rho) sigma : L per particle, W/kg."""
    for i in prange(n_real):
        out[i] = (sig[i, 0] * L[i, 0] + sig[i, 1] * L[i, 4] + sig[i, 2] * L[i, 8]
                  + sig[i, 3] * (L[i, 1] + L[i, 3]) + sig[i, 4] * (L[i, 2] + L[i, 6])
                  + sig[i, 5] * (L[i, 5] + L[i, 7])) / rho[i]


@njit(parallel=True, cache=True)
def summation_density(x, m, n_real, off, nbr, box, kid, h, norm, rho):
    """rho_a = m_a W(0) + sum_b m_b W_ab (the neighbour lists exclude the particle itself)."""
    ih = 1.0 / h
    w0 = norm * kernel_w(kid, len(box), 0.0)
    for i in prange(n_real):
        acc = m[i] * w0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            acc += m[j] * norm * kernel_w(kid, len(box), np.sqrt(r2) * ih)
        rho[i] = acc
