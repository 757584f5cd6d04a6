"""Particle shifting with free-surface detection (Lind, Xu, Stansby & Rogers 2012, J. Comput. Phys.
231, 1499-1523; the delta-plus-SPH form of Sun, Colagrossi, Marrone & Zhang 2017, Comput. Methods
Appl. Mech. Engrg. 315, 25-49; docs/references.md §10f).

After each step every particle that the model acts on (the melt; with ``solids: true`` also the
solid) moves by

    dr_a = -A R U dt  sum_b V_b [1 + r (W_ab / W(dx))^n] grad_a W_ab

along minus the gradient of the particle concentration C = sum_b V_b W_ab: towards where particles
are sparse.  R is the kernel's support radius, U the largest speed of a particle of the set the
model acts on relative to that set's mean velocity (Galilean invariant: ``speed_scale``),
A = ``coefficient`` (A = 2 is Sun et al.'s CFL Ma (2h)^2 for a support 2h, the same form as Lind
et al.'s D = A h U dt; the default 8 is R2's measured best with the quintic spline at
h = dx: the diffusion number D / dx^2 = A R U dt / dx^2 is then ~0.7 at Mach 0.1 and Courant 0.3,
and A = 10 (0.8) starts to feed energy in), r = 0.2, n = 4 the anti-clumping term (Monaghan's tensile-instability
factor, as Sun et al. use it).  The shift is at most ``max_shift`` dx a step, and its diffusion
number A R U dt / dx^2 at most ``max_diffusion`` (an explicit diffusion of the concentration: above
order one it is unstable; it binds at high Mach number, a 2000 m/s drop).

**Free surface.**  In a full neighbourhood sum_b V_b grad W = 0, but at a free surface C falls off
outwards and the shift would push the surface particles out of the body.  A particle is on the
surface where the divergence of position, div r = -sum_b V_b x_ab . grad_a W_ab (= dim in the bulk),
is below ``surface_threshold`` dim (Lee et al. 2008: 1.5 of 2 in 2D, 2.4 of 3 in 3D: 0.75, 0.8);
it and every particle within its kernel support shift only tangentially,
dr <- (I - n n) dr with n = -grad C / |grad C|.  A particle with div r below half the threshold (a
spray droplet, a filament's tip) does not shift at all.  Mirror ghosts count as neighbours, so a
symmetry plane is not a surface.

**Fields.**  A shifted particle carries its state to a new place; with ``correct: true`` (default)
its velocity and density are corrected to first order there, phi_a <- phi_a + dr . grad phi_a
(velocity with the velocity gradient L of the last evaluation, density with its SPH gradient
sum_b V_b (rho_b - rho_a) grad W over the particle's own material).  The specific internal energy
is carried, not corrected: a melt next to a 300 K substrate, or a melting front's latent-heat jump,
would otherwise be "corrected" along a gradient that is an interface (the first drop run with an
energy correction lost 77 % of the impact energy so).  The shift itself keeps mass, momentum and
energy exactly (each particle keeps m, v, e); the velocity correction changes the kinetic energy by
what the budget reports as ``regularisation_J``, and the momentum by sum_a m_a L_a dr_a (neither is
zero: the price of a consistent velocity field; ``correct: false`` keeps both exact).
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..boundaries import sync_mirrors
from ..kernels import kernel_fac, kernel_w
from ..pairs import separation
from ..registry import Param, register
from . import Regularisation


@njit(parallel=True, cache=True)
def concentration_sweep(box, x, m, rho, mat, n_real, off, nbr, kid, h, s, R, n, w_dx, divr, gc, sh, grho):
    """Per real particle: div r, grad C and the shift direction sum V_b [1 + R (W/W_dx)^n] grad W over
    every neighbour (another material fills space as well), and the gradient of rho over the
    neighbours of the particle's own material (a density jump between materials is not a gradient
    to correct along) (gather only)."""
    ih = 1.0 / h
    for i in prange(n_real):
        dv = 0.0
        c0 = c1 = c2 = 0.0
        s0 = s1 = s2 = 0.0
        r0 = r1 = r2_ = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            d0, d1, d2, r2 = separation(x, i, j, box)
            qr = np.sqrt(r2) * ih
            f = s * kernel_fac(kid, len(box), qr)
            vj = m[j] / rho[j]
            w0 = vj * f * d0
            w1 = vj * f * d1
            w2 = vj * f * d2
            dv -= vj * f * r2
            c0 += w0
            c1 += w1
            c2 += w2
            g = 1.0 + R * (kernel_w(kid, len(box), qr) / w_dx) ** n
            s0 += g * w0
            s1 += g * w1
            s2 += g * w2
            if mat[j] == mat[i]:
                dr = rho[j] - rho[i]
                r0 += dr * w0
                r1 += dr * w1
                r2_ += dr * w2
        divr[i] = dv
        gc[i, 0] = c0
        gc[i, 1] = c1
        gc[i, 2] = c2
        sh[i, 0] = s0
        sh[i, 1] = s1
        sh[i, 2] = s2
        grho[i, 0] = r0
        grho[i, 1] = r1
        grho[i, 2] = r2_


@njit(parallel=True, cache=True)
def shift_particles(x, v, m, rho, L, n_real, off, nbr, moves, surface, isolated, gc, sh, grho, d, cap, correct, out_de):
    """Move the particles that ``moves`` by -d sh (projected tangentially near a surface, capped at
    ``cap``), correcting v and rho to first order when ``correct``; ``out_de``: the kinetic energy each
    particle's correction added (J).  Reads only i's own data and its neighbours' surface flags."""
    for i in prange(n_real):
        out_de[i] = 0.0
        if not moves[i] or isolated[i]:
            continue
        near = surface[i]
        if not near:
            for p in range(off[i], off[i + 1]):
                if surface[nbr[p]]:
                    near = True
                    break
        t0 = -d * sh[i, 0]
        t1 = -d * sh[i, 1]
        t2 = -d * sh[i, 2]
        if near:
            gn = np.sqrt(gc[i, 0] ** 2 + gc[i, 1] ** 2 + gc[i, 2] ** 2)
            if gn > 0.0:
                n0, n1, n2 = gc[i, 0] / gn, gc[i, 1] / gn, gc[i, 2] / gn
                tn = t0 * n0 + t1 * n1 + t2 * n2
                t0 -= tn * n0
                t1 -= tn * n1
                t2 -= tn * n2
        tl = np.sqrt(t0 * t0 + t1 * t1 + t2 * t2)
        if tl > cap:
            t0 *= cap / tl
            t1 *= cap / tl
            t2 *= cap / tl
        x[i, 0] += t0
        x[i, 1] += t1
        x[i, 2] += t2
        if correct:
            ke0 = 0.5 * (v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2)
            for r in range(3):
                v[i, r] += L[i, 3 * r] * t0 + L[i, 3 * r + 1] * t1 + L[i, 3 * r + 2] * t2
            rho[i] += grho[i, 0] * t0 + grho[i, 1] * t1 + grho[i, 2] * t2
            ke1 = 0.5 * (v[i, 0] ** 2 + v[i, 1] ** 2 + v[i, 2] ** 2)
            out_de[i] = m[i] * (ke1 - ke0)


@register("regularisation", "shifting", params=[
    Param("coefficient", 8.0, "1", "A of the shift -A R U dt grad C (R2's best: 2, 4, 6, 8, 10 give L1 = 5.3, "
          "2.8, 2.4, 2.2, 2.5 % at 50 x 50, and 10 starts to feed energy in)", low=0.0, low_open=True, why="A sets how far a particle moves towards the sparse side per step; a negative one "
          "would pull particles into clumps"),
    Param("anti_clumping", 0.2, "1", "r of the factor 1 + r (W/W(dx))^n (Sun et al. 2017: 0.2)", low=0.0,
          why="a negative r would attract close pairs (the clumping it is there to prevent)"),
    Param("exponent", 4.0, "1", "n of the factor 1 + r (W/W(dx))^n", low=0.0, low_open=True,
          why="the factor must fall off with distance, so n > 0 (4 in Monaghan 2000, Sun et al. 2017)"),
    Param("max_shift", 0.1, "1", "largest shift of one step, in particle spacings dx", low=0.0, low_open=True,
          high=0.5, why="a shift beyond half a spacing in one step reorders particles rather than regularising"),
    Param("max_diffusion", 0.7, "1", "largest diffusion number d / dx^2 of the shift d = A R U dt (the shift is a "
          "diffusion of the particle concentration, explicit in time)", low=0.0, low_open=True, high=1.0,
          why="an explicit diffusion step is unstable beyond a diffusion number of order one; R2 (Mach 0.1, A = 8) runs "
          "at 0.65, A = 10 (0.82) starts to feed energy in, and a 2000 m/s drop (Mach ~0.4: 3.2) blew up without it"),
    Param("surface_threshold", 0.75, "1", "a particle is on the free surface where div r < threshold * dim "
          "(Lee et al. 2008: 0.75 in 2D, 0.8 in 3D)", low=0.0, high=1.0,
          why="div r is dim in a full neighbourhood and falls to about dim / 2 on a flat surface"),
    Param("correct", True, "1", "correct v and rho of a shifted particle to first order (phi += dr . grad phi); "
          "e is carried"),
    Param("solids", False, "1", "shift solid particles too (false: only the melt, and with no phase model every "
          "particle of a body without strength; a solid's stress history is not carried)"),
])
class Shifting(Regularisation):
    """Particle shifting along -grad C with free-surface detection (Lind et al. 2012, Sun et al. 2017)."""

    active = True

    def __init__(self, coefficient=8.0, anti_clumping=0.2, exponent=4.0, max_shift=0.1, max_diffusion=0.7,
                 surface_threshold=0.75, correct=True, solids=False):
        self.max_diffusion = float(max_diffusion)
        self.coefficient, self.r, self.n = float(coefficient), float(anti_clumping), float(exponent)
        self.max_shift, self.threshold = float(max_shift), float(surface_threshold)
        self.correct, self.solids = bool(correct), bool(solids)

    def allocate(self, p) -> None:
        for name, shape in (("divr", ()), ("grad_c", (3,)), ("shift", (3,)), ("grad_rho", (3,))):
            p.add(name, shape)
        p.add("surface", dtype=np.bool_)

    def movable(self, p, mech) -> np.ndarray:
        """The real particles the model acts on: the melt (phase 2), every particle of a body without
        strength, everything with ``solids``; never a clamped one."""
        nr = p.n_real
        if self.solids or not mech.strength:
            mv = np.ones(nr, bool)
        elif mech.has("f"):
            mv = p["phase"][:nr] == 2
        else:
            mv = np.zeros(nr, bool)
        if mech.has("fixed"):
            mv &= ~p["fixed"][:nr]
        return mv

    @staticmethod
    def speed_scale(p, mv, mech) -> float:
        """U: the largest speed of a moved particle relative to the moved set's mass-weighted mean
        velocity, so that the shift is Galilean invariant (a drop in free flight is not shifted;
        R3).  Along the normal of a symmetry plane the mean is zero by symmetry (the mirrored half
        moves the other way), so that component of the mean is not subtracted: a quarter then
        shifts as the full body does."""
        v = p["v"][:p.n_real][mv]
        m = p.m[:p.n_real][mv]
        vbar = (m[:, None] * v).sum(axis=0) / m.sum()
        geometry = getattr(mech, "geometry", None)
        for plane in (geometry.mirrors if geometry is not None else ()):
            vbar[plane.axis] = 0.0
        return float(np.sqrt(np.max(np.sum((v - vbar) ** 2, axis=1))))

    def apply(self, p, nl, mech, dt: float) -> float:
        nr = p.n_real
        mv = self.movable(p, mech)
        if not mv.any():
            return 0.0
        if p.ghosts is not None and p.ghosts.n:          # the ghosts of the stepped state
            sync_mirrors(p, ("x", "rho", "m"))
        k, h, dim = mech.kernel, mech.h, mech.dim
        dx = h / k.h_factor
        w_dx = k.shape(dim, dx / h)
        concentration_sweep(mech.box, p.x, p.m, p.rho, p.mat, nr, nl.off, nl.nbr, k.kid, h, mech.s, self.r, self.n,
                            w_dx, p["divr"], p["grad_c"], p["shift"], p["grad_rho"])
        divr = p["divr"]
        surf = p["surface"]
        surf[:nr] = divr[:nr] < self.threshold * dim
        if p.ghosts is not None and p.ghosts.n:
            surf[nr:] = surf[p.ghosts.src]
        isolated = divr[:nr] < 0.5 * self.threshold * dim
        U = self.speed_scale(p, mv, mech)
        d = min(self.coefficient * k.support * h * U * dt, self.max_diffusion * dx * dx)
        de = np.zeros(nr)
        shift_particles(p.x, p["v"], p.m, p.rho, p["L"], nr, nl.off, nl.nbr, mv, surf, isolated, p["grad_c"],
                        p["shift"], p["grad_rho"], d, self.max_shift * dx, self.correct, de)
        return float(np.sum(de))
