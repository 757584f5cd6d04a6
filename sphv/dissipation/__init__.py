"""Dissipation (registry kind ``dissipation``): the pair term that turns the kinetic energy of
approaching particles into heat, so shocks are captured and the particle motion stays ordered.

A model is two pieces, in one file:

* a plug-in class (subclass of :class:`Dissipation`), registered with its options, that allocates
  its fields, does its per-particle work before the sweep (``prepare``: a switch, a limiter) and
  returns the data of its pair term as a named tuple (``term``; None when it does nothing);
* an overload of :func:`pair_dissipation` for that named tuple's type: the contribution of one
  pair to the acceleration of particle i and to its heating,

      (a0, a1, a2, e) = pair_dissipation(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho)

  with x_ij = (d0, d1, d2), r^2, grad_i W_ij = (w0, w1, w2) and v_j - v_i = (u0, u1, u2).  The
  pair force must be antisymmetric (momentum is then exact) and e must be half the pair's work,
  e = -1/2 (v_i - v_j) . a_ij / (its share), so the energy budget still closes
  (sum m e = the kinetic energy the term removes).

The momentum sweep calls ``pair_dissipation`` for whatever model it is given and prunes the call
when the model is None (sphv.pairs): a new model needs no edit of the sweep.

A model may also act on the continuity equation (a Riemann solver's interface velocity U*, which
diffuses the pressure): its ``continuity_term`` returns a second named tuple, and an overload of
:func:`pair_continuity` (decorator :func:`continuity_model`) gives one pair's contribution to
d rho_i / dt,

    drho = pair_continuity(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho)

added to the continuity equation's -rho_i tr L (not used with summation density).
"""
from __future__ import annotations

from ..registry import register
from ..jit import INLINE


def pair_dissipation(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
    """One pair's dissipative acceleration and heating; jitted code uses the model's overload."""
    raise NotImplementedError(f"no pair_dissipation overload for {type(model).__name__}")


def pair_model(cls):
    """Decorator: the function it wraps (same arguments as :func:`pair_dissipation`, written for numba)
    becomes ``pair_dissipation`` for models of the named-tuple class ``cls``::

        @pair_model(MyModel)
        def _my_pair(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
            ...
            return a0, a1, a2, e
    """
    return _overload_for(pair_dissipation, cls)


def pair_continuity(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
    """One pair's contribution to d rho_i / dt; jitted code uses the model's overload."""
    raise NotImplementedError(f"no pair_continuity overload for {type(model).__name__}")


def _overload_for(generic, cls):
    from numba import types
    from numba.extending import overload

    def deco(impl):
        @overload(generic, inline=INLINE)
        def _ov(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
            if isinstance(model, types.BaseNamedTuple) and model.instance_class is cls:
                return impl
        return impl
    return deco


def continuity_model(cls):
    """Decorator: the function it wraps (the arguments of :func:`pair_continuity`) becomes
    ``pair_continuity`` for models of the named-tuple class ``cls``."""
    return _overload_for(pair_continuity, cls)


class Dissipation:
    """The dissipation protocol (all hooks present).  ``budget_key``: the energy budget entry its
    heating accumulates in (J)."""

    budget_key = "artificial_viscosity_J"

    def allocate(self, p) -> None:
        pass

    def prepare(self, p, h: float) -> None:
        """Per-particle work before the sweep (after the stress is assembled: ``cs``, ``L`` are there)."""

    def term(self, p, h: float, ring=None):
        """The named tuple of the pair term, or None (no dissipation).  ``ring``: in axisymmetric (r, z)
        coordinates the particles' ring radii |r| (the sweep then takes the areal density
        eta = 2 pi r rho for rho, sphv.geometry.Axisymmetric), else None."""
        return None

    def continuity_term(self, p, h: float):
        """The named tuple of the pair term in the continuity equation, or None (none: the default)."""
        return None


@register("dissipation", "none")
class NoDissipation(Dissipation):
    """No dissipation: the pair term is pruned from the sweep (energy is then exchanged only by the stress)."""


from . import monaghan, riemann  # noqa: E402,F401  (registers sphv's own models)
