"""Particle regularisation (registry kind ``regularisation``): a correction of the particle
arrangement after each step, so that a flow keeps an ordered, isotropic particle distribution
(plain weakly compressible SPH lets it degrade into strings and clumps, and the flow loses its
energy to that noise: docs/references.md §10f, the Taylor-Green vortex).

A model is a plug-in class (subclass of :class:`Regularisation`) whose ``apply(p, nl, mech, dt)``
moves the real particles it acts on after a step (after the plastic return, before the neighbour
check), reading the neighbour lists of the step's last evaluation.  It returns the energy its
correction added, J, which the mechanics' budget keeps (``regularisation_J``), so its effect on the
energy balance is stated, not hidden.

* ``none``: nothing (the seed's).
* ``shifting``: particle shifting along the gradient of the particle concentration, with
  free-surface detection (sphv.regularisation.shifting).
"""
from __future__ import annotations

from ..registry import register


class Regularisation:
    """The regularisation protocol.  ``active``: whether ``apply`` does anything (a scene without one
    pays nothing)."""

    active = False

    def allocate(self, p) -> None:
        pass

    def apply(self, p, nl, mech, dt: float) -> float:
        """Move the particles; return the energy the correction added (J)."""
        return 0.0


@register("regularisation", "none")
class NoRegularisation(Regularisation):
    """No regularisation: particles move with their velocity (the seed's)."""


from . import shifting  # noqa: E402,F401  (registers sphv's own models)
