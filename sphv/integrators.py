"""Time integrators (registry kind ``integrator``).

An integrator advances the evolved fields of the real particles by one step dt.  ``pairs`` lists
(field, rate field); a field may appear with several rates, which add (e with its conduction and
its mechanical rate).  On entry the rates belong to the current state; ``evaluate(p)`` recomputes
every rate from the state.  On return the state is advanced and the rates are stale: the solver
applies its post-step corrections (the plastic return) and evaluates again.
"""
from __future__ import annotations

from .registry import register


@register("integrator", "euler")
class Euler:
    """Symplectic (semi-implicit) Euler, first order, the seed's scheme: each field in ``pairs`` order,
    so x moves with the velocity just updated. One evaluation a step."""

    evaluations = 1

    def step(self, p, pairs, dt, evaluate):
        nr = p.n_real
        for y, r in pairs:
            p[y][:nr] += dt * p[r][:nr]


@register("integrator", "heun")
class Heun:
    """Heun's method (explicit trapezoid, SSP-RK2 predictor-corrector), second order. Two evaluations
    a step."""

    evaluations = 2

    def step(self, p, pairs, dt, evaluate):
        nr = p.n_real
        y0 = {y: p[y][:nr].copy() for y, _ in pairs}
        k1 = [p[r][:nr].copy() for _, r in pairs]
        for y, r in pairs:
            p[y][:nr] += dt * p[r][:nr]
        evaluate(p)
        for y in y0:
            p[y][:nr] = y0[y]
        for (y, r), k in zip(pairs, k1):
            p[y][:nr] += 0.5 * dt * (k + p[r][:nr])
