"""Time integrators (registry kind ``integrator``).

An integrator advances the evolved fields (``pairs`` of (field, rate field), e.g. ("e", "dedt"))
of the real particles by one step dt.  ``evaluate(p)`` refreshes the derived state (T from e,
ghosts) and recomputes every rate; it has been called on the current state before ``step``.
"""
from __future__ import annotations

from .registry import register


@register("integrator", "euler")
class Euler:
    """Forward Euler, first order (the seed's scheme): y += dt * f(y). One evaluation a step."""

    evaluations = 1

    def step(self, p, pairs, dt, evaluate):
        nr = p.n_real
        for y, r in pairs:
            p[y][:nr] += dt * p[r][:nr]
        evaluate(p)


@register("integrator", "heun")
class Heun:
    """Heun's method (explicit trapezoid, SSP-RK2), second order. Two evaluations a step."""

    evaluations = 2

    def step(self, p, pairs, dt, evaluate):
        nr = p.n_real
        y0 = {y: p[y][:nr].copy() for y, _ in pairs}
        k1 = {y: p[r][:nr].copy() for y, r in pairs}
        for y, r in pairs:
            p[y][:nr] += dt * p[r][:nr]
        evaluate(p)
        for y, r in pairs:
            p[y][:nr] = y0[y] + 0.5 * dt * (k1[y] + p[r][:nr])
        evaluate(p)
