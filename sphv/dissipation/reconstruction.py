"""Limited linear reconstruction of a pair's velocity jump, for the pair dissipation (MUSCL-type, as in
Godunov SPH: Inutsuka 2002, J. Comput. Phys. 179; in an artificial viscosity: Frontiere, Raskin & Owen
2017, J. Comput. Phys. 332 (CRKSPH), Rosswog 2020, ApJ 898 (MAGMA2); docs/references.md §10b).

A dissipation term acts on the normal velocity jump of a pair, J = (v_a - v_b) . e_ab with
e_ab = (x_b - x_a) / r.  In a smooth flow most of J is the linear part of the velocity field, which a
second-order scheme should not dissipate: a Taylor-Green vortex or a spreading splat is compressed
along many lines of centres without any shock.  Each particle's velocity gradient L predicts the
jump of a linear field,

    s_a = -(x_ab . L_a . x_ab) / r,     s_b = -(x_ab . L_b . x_ab) / r     (x_ab = x_a - x_b),

and the dissipation sees only what the linear field does not explain,

    J_rec = J - clamp(sbar, 0, J),      sbar = 2 s_a s_b / (s_a + s_b)  if s_a s_b > 0, else 0,

sbar the harmonic mean of the two slopes (the van Leer limiter phi(q) = 4 q / (1 + q)^2 of their ratio
q = s_a / s_b, times their mean): where the two particles' gradients disagree (a shock's foot, a
jump between materials, particle noise) sbar falls to zero and the full jump is dissipated.  The clamp
keeps J_rec between 0 and J, so the reconstructed term never dissipates more than the plain one
and never feeds energy in (its heating keeps the sign of J J_rec >= 0).  Everything is symmetric in a
and b, so the pair force stays antisymmetric and eq. (13)'s identity exact.

L is the previous evaluation's velocity gradient (copied before the sweep, which rewrites L: a lag
of one evaluation, as the melt's viscous stress has), B-corrected with ``gradient: corrected``.  At
the first evaluation L = 0 and the jump is dissipated in full.
"""
from __future__ import annotations

from numba import types
from numba.extending import overload

from ..registry import Param
from ..jit import INLINE

#: the option both dissipation models take (sphv.dissipation.monaghan, .riemann)
RECONSTRUCTION = Param("reconstruction", "none", "1", "none: the pair term sees the pair's whole normal velocity "
                       "jump; linear: only what a limited linear reconstruction from the two particles' velocity "
                       "gradients leaves (sphv.dissipation.reconstruction), so a smooth flow is not dissipated",
                       choices=("none", "linear"))


def reconstructed_jump(Lr, i, j, d0, d1, d2, jump):
    """r J_rec from ``jump`` = r J = (v_a - v_b) . (x_b - x_a) (everything above is homogeneous in r, so
    no square root is taken); ``Lr`` None: ``jump`` itself."""
    raise NotImplementedError


@overload(reconstructed_jump, inline=INLINE)
def _reconstructed_jump(Lr, i, j, d0, d1, d2, jump):
    if isinstance(Lr, types.NoneType):
        return lambda Lr, i, j, d0, d1, d2, jump: jump

    def impl(Lr, i, j, d0, d1, d2, jump):
        qa = (d0 * (Lr[i, 0] * d0 + Lr[i, 1] * d1 + Lr[i, 2] * d2)
              + d1 * (Lr[i, 3] * d0 + Lr[i, 4] * d1 + Lr[i, 5] * d2)
              + d2 * (Lr[i, 6] * d0 + Lr[i, 7] * d1 + Lr[i, 8] * d2))
        qb = (d0 * (Lr[j, 0] * d0 + Lr[j, 1] * d1 + Lr[j, 2] * d2)
              + d1 * (Lr[j, 3] * d0 + Lr[j, 4] * d1 + Lr[j, 5] * d2)
              + d2 * (Lr[j, 6] * d0 + Lr[j, 7] * d1 + Lr[j, 8] * d2))
        sa = -qa
        sb = -qb
        if sa * sb <= 0.0:
            return jump
        sbar = 2.0 * sa * sb / (sa + sb)
        if jump > 0.0:
            return jump - min(max(sbar, 0.0), jump)
        return jump - max(min(sbar, 0.0), jump)
    return impl


def allocate(p, mode: str) -> None:
    """The reconstruction's field ``L_rec`` (n, 9), where ``mode`` is "linear"."""
    if mode == "linear":
        p.add("L_rec", (9,))


def rate_copy(p, mode: str):
    """The reconstruction's gradient for this evaluation (None where ``mode`` is "none"): a copy of the
    previous evaluation's L (all particles, ghosts included: they carry their sources' reflected L),
    in the field ``L_rec``, since the sweep rewrites L."""
    if mode != "linear":
        return None
    Lr = p.add("L_rec", (9,))
    Lr[:p.n] = p["L"][:p.n]
    return Lr
