"""Time integrators (registry kind ``integrator``).

An integrator advances the evolved fields of the real particles by one step dt.  ``pairs`` lists
(field, rate field); a field may appear with several rates, which add (e with its conduction and
its mechanical rate).  On entry the rates belong to the current state; ``evaluate(p)`` recomputes
every rate from the state.  On return the state is advanced and the rates are stale: the solver
applies its post-step corrections (the plastic return) and evaluates again.
"""
from __future__ import annotations

from numba import njit, prange

from .registry import register


@njit(parallel=True, cache=True)
def _axpy(y, a, x):
    for i in prange(y.size):
        y[i] += a * x[i]


@njit(parallel=True, cache=True)
def _trapezoid(y, y0, a, k, r):
    for i in prange(y.size):
        y[i] = y0[i] + a * (k[i] + r[i])


def axpy(y, a, x) -> None:
    """y += a x in place, elementwise (the same bits as NumPy's y += a * x, whatever the thread count),
    without NumPy's temporary: the integrators' updates of every evolved field cost 4 % of a 3D step."""
    if y.flags.c_contiguous and x.flags.c_contiguous:
        _axpy(y.reshape(-1), a, x.reshape(-1))
    else:
        y += a * x


def trapezoid(y, y0, a, k, r) -> None:
    """y = y0 + a (k + r) in place (Heun's corrector; the same bits as NumPy's)."""
    if all(z.flags.c_contiguous for z in (y, y0, k, r)):
        _trapezoid(y.reshape(-1), y0.reshape(-1), a, k.reshape(-1), r.reshape(-1))
    else:
        y[...] = y0
        y += a * (k + r)


@register("integrator", "euler")
class Euler:
    """Symplectic (semi-implicit) Euler, first order, the seed's scheme: each field in ``pairs`` order,
    so x moves with the velocity just updated. One evaluation a step."""

    evaluations = 1

    def step(self, p, pairs, dt, evaluate):
        nr = p.n_real
        for y, r in pairs:
            axpy(p[y][:nr], dt, p[r][:nr])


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
            axpy(p[y][:nr], dt, p[r][:nr])
        evaluate(p)
        done = set()
        for (y, r), k in zip(pairs, k1):    # a field with several rates: y0 once, then each rate's trapezoid
            if y not in done:
                done.add(y)
                trapezoid(p[y][:nr], y0[y], 0.5 * dt, k, p[r][:nr])
            else:
                p[y][:nr] += 0.5 * dt * (k + p[r][:nr])


@register("integrator", "rk3")
class SSPRK3:
    """The three-stage, third-order strong-stability-preserving Runge-Kutta scheme (Shu & Osher 1988,
    J. Comput. Phys. 77, 439-471; Gottlieb & Shu 1998, Math. Comp. 67, 73-85):

        y1 = y + dt f(y),   y2 = 3/4 y + 1/4 (y1 + dt f(y1)),   y3 = 1/3 y + 2/3 (y2 + dt f(y2)).

    Three evaluations a step.  Its amplification factor R(z) = 1 + z + z^2/2 + z^3/6 has |R(iy)| <= 1
    for |y| <= sqrt(3): an undamped oscillation (an acoustic mode, an elastic wave) whose frequency
    times dt stays below sqrt(3) does not grow, where Heun's |R(iy)|^2 = 1 + y^4/4 grows for every y
    (``tests/test_integrators.py``).  A scheme whose dissipation vanishes faster than quadratically for
    small jumps (the limited Riemann solver) needs it over long runs: with Heun at the default step
    the noise grows until the dissipation balances it and the total energy creeps up (docs/journal,
    "Stability")."""

    evaluations = 3

    def step(self, p, pairs, dt, evaluate):
        nr = p.n_real
        y0 = {y: p[y][:nr].copy() for y, _ in pairs}
        for y, r in pairs:                              # y1 = y0 + dt f(y0)
            axpy(p[y][:nr], dt, p[r][:nr])
        evaluate(p)
        for y, r in pairs:                              # y1 + dt f(y1)
            axpy(p[y][:nr], dt, p[r][:nr])
        for y, a in y0.items():                         # y2 = 3/4 y0 + 1/4 (y1 + dt f(y1))
            p[y][:nr] = 0.75 * a + 0.25 * p[y][:nr]
        evaluate(p)
        for y, r in pairs:                              # y2 + dt f(y2)
            axpy(p[y][:nr], dt, p[r][:nr])
        for y, a in y0.items():                         # y3 = 1/3 y0 + 2/3 (y2 + dt f(y2))
            p[y][:nr] = a / 3.0 + (2.0 / 3.0) * p[y][:nr]
