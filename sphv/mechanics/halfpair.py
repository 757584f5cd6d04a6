"""The momentum sweep with each pair evaluated once (``pair_loop: half``; issue 14).

:func:`sphv.mechanics.momentum.momentum_sweep` gathers: particle i visits every neighbour j and
writes only to itself, so every pair is evaluated twice.  Here a real-real pair is evaluated once
and its contribution written to both particles, using the pair terms' symmetry:

* stress, dissipation (``pair_dissipation``: its Pi_ab must be symmetric in a and b, which a test
  checks for each model), artificial stress and XSPH: the force on b is -(m_a / m_b) times the
  force on a, the heating (m_a / m_b) times a's;
* the velocity gradient: a gets V_b (v_b - v_a) (x) grad_a W, b gets V_a times the same product;
* the fused conduction: m_a de_a = -m_b de_b, so b's rho de/dt is -(m_a rho_b) / (m_b rho_a) a's.

A pair with a ghost (a mirror image) is a's alone, as in the gather sweep.

**Thread-count independence.**  Writes to another particle would race, so the real particles are
grouped in slabs along the longest axis, each at least as wide as any listed pair is long.  A pair
belongs to the particle in the lower slab (in one slab: the lower index), so processing slab k
writes only to slabs k and k + 1.  The even slabs run in parallel, then the odd ones; inside a slab
the particles go in index order.  Every particle's sums therefore arrive in an order fixed by the
positions alone, whatever the thread count.  The result equals the gather sweep's to round-off (a
different summation order), not bit for bit.

In (r, z) the caller passes the ring-weighted fields as to the gather sweep; every pair factor is
symmetric, and the axis terms belong to ghosts, so they are a's alone as there.

Not covered (the gather sweep runs instead): the Riemann continuity term, dormant rows.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..dissipation import pair_dissipation
from ..kernels import kernel_fac, kernel_w
from ..neighbours import counting_sort
from ..pairs import separation
from ..thermal.pairwise import heat_pair
from .momentum import _artificial_stress_pair, _axis_times_b, _row_times_b, _stress_pair, _stress_row0_j, _viscous_pair
from ..jit import INLINE


@njit(cache=True)
def slabs(x, n_real, width, dim):
    """(slab of each real particle, the real particles sorted by slab then index, slab offsets): slabs along
    the longest axis holding equal numbers of particles (quantiles), as many as keep every inner slab at
    least ``width`` wide, a multiple of four where possible (two colours of equal load on two or four
    threads).  The decomposition depends on the positions alone."""
    axis = 0
    ext = -1.0
    for a in range(dim):
        lo = np.inf
        hi = -np.inf
        for i in range(n_real):
            lo = min(lo, x[i, a])
            hi = max(hi, x[i, a])
        if hi - lo > ext:
            ext = hi - lo
            axis = a
    xs = np.sort(x[:n_real, axis])
    kmax = max(1, int(ext / width)) if n_real else 1
    K = kmax - kmax % 4 if kmax >= 4 else kmax
    while K > 1:
        ok = True
        for k in range(1, K - 1):
            if xs[((k + 1) * n_real) // K] - xs[(k * n_real) // K] < width:
                ok = False
                break
        if ok:
            break
        K -= 1
    bounds = np.empty(max(K - 1, 0))
    for k in range(1, K):
        bounds[k - 1] = xs[(k * n_real) // K]
    slab = np.searchsorted(bounds, x[:n_real, axis], side="right").astype(np.int64)
    start, order = counting_sort(slab, K)
    return slab, order, start


#: the columns of the sweep's accumulator: acceleration (3), dissipation heating, conduction, pairwise
#: viscosity's heating, XSPH (3), velocity gradient (9)
NBUF = 18


@njit(cache=True, inline=INLINE)
def _slab_pass(k, box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat, xsph, slab, order,
               start, buf, bad, aq, axis_q, visc):
    ih = 1.0 / h
    for t in range(start[k], start[k + 1]):
        i = order[t]
        a0 = 0.0
        a1 = 0.0
        a2 = 0.0
        g0 = g1 = g2 = g3 = g4 = g5 = g6 = g7 = g8 = 0.0
        ea = 0.0
        qa = 0.0
        x0 = 0.0
        x1 = 0.0
        x2 = 0.0
        qa0 = 0.0
        qa1 = 0.0
        ev = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            real = j < n_real
            if real:
                sj = slab[j]
                if sj < k or (sj == k and j < i):
                    continue
                if sj > k + 1:
                    bad[0] = 1
            d0, d1, d2, r2 = separation(x, i, j, box)
            qr = np.sqrt(r2) * ih
            f = s * kernel_fac(kid, len(box), qr)
            w0 = f * d0
            w1 = f * d1
            w2 = f * d2
            c = m[j] / (rho[i] * rho[j])
            t0, t1, t2 = _stress_pair(sig, B, i, j, c, w0, w1, w2, box)
            if axis_q is not None and not real:
                if x[j, 0] < 0.0:           # (r, z): a ghost behind the axis, as in the gather sweep
                    t0 -= 2.0 * _stress_row0_j(sig, B, j, c, w0, w1, w2, box)
                    qa0 += m[j] / rho[j] * v[j, 0] * w0
                    qa1 += m[j] / rho[j] * v[j, 0] * w1
            e = 0.0
            u0 = v[j, 0] - v[i, 0]
            u1 = v[j, 1] - v[i, 1]
            u2 = v[j, 2] - v[i, 2]
            p0 = u0 * w0
            p3 = u1 * w0
            p6 = u2 * w0
            p1 = p4 = p7 = p2 = p5 = p8 = 0.0
            if len(box) >= 2:
                p1 = u0 * w1
                p4 = u1 * w1
                p7 = u2 * w1
            if len(box) == 3:
                p2 = u0 * w2
                p5 = u1 * w2
                p8 = u2 * w2
            hq = 0.0
            if heat is not None:
                hq = heat_pair(heat, i, j, m, rho, f, r2)
            y0 = 0.0
            y1 = 0.0
            y2 = 0.0
            if art is not None or xsph is not None:
                wq = kernel_w(kid, len(box), qr)
                if art is not None:
                    b0, b1, b2 = _artificial_stress_pair(art, i, j, wq, m[j], w0, w1, w2, box)
                    t0 += b0
                    t1 += b1
                    t2 += b2
                    e += 0.5 * (u0 * b0 + u1 * b1 + u2 * b2)
                if xsph is not None:
                    cx = 2.0 * m[j] * (xsph.norm * wq) / (rho[i] + rho[j])
                    y0 = cx * u0
                    y1 = cx * u1
                    y2 = cx * u2
            if diss is not None:
                e0, e1, e2, ee = pair_dissipation(diss, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho)
                t0 += e0
                t1 += e1
                t2 += e2
                e += ee
            cv = 0.0
            if visc is not None:
                c0, c1, c2, cv = _viscous_pair(visc, i, j, d0, d1, d2, r2, f, u0, u1, u2, m, rho)
                t0 += c0
                t1 += c1
                t2 += c2
            vj = m[j] / rho[j]
            a0 += t0
            a1 += t1
            a2 += t2
            ea += e
            ev += cv
            qa += hq
            x0 += y0
            x1 += y1
            x2 += y2
            g0 += vj * p0
            g1 += vj * p1
            g2 += vj * p2
            g3 += vj * p3
            g4 += vj * p4
            g5 += vj * p5
            g6 += vj * p6
            g7 += vj * p7
            g8 += vj * p8
            if real:            # b's share, by the pair terms' symmetry
                r = m[i] / m[j]
                vi = m[i] / rho[i]
                buf[j, 0] -= r * t0
                buf[j, 1] -= r * t1
                buf[j, 2] -= r * t2
                buf[j, 3] += r * e
                if heat is not None:
                    buf[j, 4] -= hq * (m[i] * rho[j]) / (m[j] * rho[i])
                if visc is not None:
                    buf[j, 5] += r * cv
                if xsph is not None:
                    buf[j, 6] -= r * y0
                    buf[j, 7] -= r * y1
                    buf[j, 8] -= r * y2
                # the gradient's columns within the dimension only (beyond it p is a signed zero, and
                # +0.0 plus a signed zero is +0.0: the same bits as adding it)
                buf[j, 9] += vi * p0
                buf[j, 12] += vi * p3
                buf[j, 15] += vi * p6
                if len(box) >= 2:
                    buf[j, 10] += vi * p1
                    buf[j, 13] += vi * p4
                    buf[j, 16] += vi * p7
                if len(box) == 3:
                    buf[j, 11] += vi * p2
                    buf[j, 14] += vi * p5
                    buf[j, 17] += vi * p8
        buf[i, 0] += a0
        buf[i, 1] += a1
        buf[i, 2] += a2
        buf[i, 3] += ea
        buf[i, 4] += qa
        if visc is not None:
            buf[i, 5] += ev
        buf[i, 6] += x0
        buf[i, 7] += x1
        buf[i, 8] += x2
        buf[i, 9] += g0
        buf[i, 10] += g1
        buf[i, 11] += g2
        buf[i, 12] += g3
        buf[i, 13] += g4
        buf[i, 14] += g5
        buf[i, 15] += g6
        buf[i, 16] += g7
        buf[i, 17] += g8
        if axis_q is not None:
            aq[i, 0] = qa0
            aq[i, 1] = qa1


def momentum_sweep_half(box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat, xsph, dvdt, L,
                        de_av, dedt_th, xdot, slab, order, start, axis_q=None, visc=None, de_visc=None):
    """:func:`_momentum_sweep_half` with every argument passed explicitly (one compiled sweep for an
    omitted and a passed None: sphv.mechanics.momentum.momentum_sweep)."""
    return _momentum_sweep_half(box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat, xsph, dvdt,
                                L, de_av, dedt_th, xdot, slab, order, start, axis_q, visc, de_visc)


@njit(parallel=True, cache=True)
def _momentum_sweep_half(box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat, xsph, dvdt, L,
                         de_av, dedt_th, xdot, slab, order, start, axis_q, visc, de_visc):
    """The outputs of :func:`sphv.mechanics.momentum.momentum_sweep` (without its continuity and rows
    arguments; ``axis_q``: the (r, z) axis term, ``visc``, ``de_visc``: the pairwise viscosity, as there), each pair evaluated once; ``slab``, ``order``, ``start`` from :func:`slabs`.  Returns False
    (and the outputs are not to be used) when a listed pair spans more than adjacent slabs."""
    # every sum a pair adds to, one row per particle (acceleration 0-2, dissipation heating 3, conduction 4,
    # pairwise viscosity's heating 5, XSPH 6-8, velocity gradient 9-17): b's share of a pair then lands in
    # three cache lines, not in one line of each of five arrays
    buf = np.zeros((n_real, NBUF))
    bad = np.zeros(1, np.int64)
    aq = np.zeros((n_real if axis_q is not None else 0, 2))
    ns = len(start) - 1
    for parity in range(2):
        for kk in prange((ns - parity + 1) // 2):
            _slab_pass(2 * kk + parity, box, x, v, m, rho, sig, B, n_real, off, nbr, kid, h, s, diss, art, heat,
                       xsph, slab, order, start, buf, bad, aq, axis_q, visc)
    for i in prange(n_real):
        dvdt[i, 0] = buf[i, 0]
        dvdt[i, 1] = buf[i, 1]
        dvdt[i, 2] = buf[i, 2]
        de_av[i] = buf[i, 3]
        if B is not None:
            _row_times_b(L, B, i, 0, buf[i, 9], buf[i, 10], buf[i, 11])
            _row_times_b(L, B, i, 3, buf[i, 12], buf[i, 13], buf[i, 14])
            _row_times_b(L, B, i, 6, buf[i, 15], buf[i, 16], buf[i, 17])
        else:
            for k in range(9):
                L[i, k] = buf[i, 9 + k]
        if axis_q is not None:
            _axis_times_b(axis_q, B, i, aq[i, 0], aq[i, 1])
        if heat is not None:
            dedt_th[i] = buf[i, 4] / rho[i]
        if visc is not None:
            de_visc[i] = buf[i, 5]
        if xsph is not None:
            xdot[i, 0] = v[i, 0] + xsph.eps * buf[i, 6]
            xdot[i, 1] = v[i, 1] + xsph.eps * buf[i, 7]
            xdot[i, 2] = v[i, 2] + xsph.eps * buf[i, 8]
    return bad[0] == 0
