"""The time integrators, verified on the linear oscillator y' = i w y, where each one's amplification
factor per step is a known polynomial R(z), z = i w dt: the step reproduces R to round-off, the observed
order of the phase error is the scheme's (over four step sizes), and the stability statement the
drop study relies on holds: SSP-RK3 does not amplify an undamped oscillation for w dt <= sqrt(3),
Heun amplifies every one (|R(iy)|^2 = 1 + y^4/4).  Then the long-run check that found it in a
real run: a periodic elastic block ringing with noise gains energy with Heun when the pair
dissipation is the limited Riemann solver or none, and does not with SSP-RK3."""
import math

import numpy as np
import pytest

from sphv.registry import REGISTRY

#: each integrator's amplification polynomial on y' = lambda y (Euler: the explicit one for a single field)
R = {"euler": lambda z: 1 + z, "heun": lambda z: 1 + z + z * z / 2, "rk3": lambda z: 1 + z + z * z / 2 + z ** 3 / 6}
ORDER = {"euler": 1, "heun": 2, "rk3": 3}


class Oscillator:
    """A minimal particle set: one field q = (Re y, Im y) per particle, its rate dq = w J q."""

    def __init__(self, w, n=3):
        self.n_real = n
        self.w = w
        th = np.linspace(0.0, 2.0, n)
        self.f = {"q": np.stack([np.cos(th), np.sin(th)], axis=1), "dq": np.zeros((n, 2))}
        self.evaluate(self)

    def __getitem__(self, k):
        return self.f[k]

    def evaluate(self, p):
        q = self.f["q"]
        self.f["dq"] = self.w * np.stack([-q[:, 1], q[:, 0]], axis=1)


def advance(name, w, dt, steps):
    osc = Oscillator(w)
    integ = REGISTRY.get("integrator", name)()
    for _ in range(steps):
        integ.step(osc, [("q", "dq")], dt, osc.evaluate)
        osc.evaluate(osc)            # the solver evaluates the new state after every step
    return osc


@pytest.mark.parametrize("name", sorted(R))
def test_amplification_factor_is_the_schemes_polynomial(name):
    q0 = Oscillator(1.0).f["q"]
    for y in (0.1, 0.5, 1.0, 1.5, math.sqrt(3.0)):
        q = advance(name, 1.0, y, 1).f["q"]
        z = (q[:, 0] + 1j * q[:, 1]) / (q0[:, 0] + 1j * q0[:, 1])
        assert np.allclose(z, R[name](1j * y), rtol=0, atol=1e-14), (name, y)


@pytest.mark.parametrize("name", sorted(R))
def test_observed_order(name):
    """Phase-and-amplitude error at t = 1 of y' = i y over dt = 1/8 ... 1/64: the slope is the order."""
    errs, dts = [], [1 / 8, 1 / 16, 1 / 32, 1 / 64]
    for dt in dts:
        osc = advance(name, 1.0, dt, int(round(1 / dt)))
        y = osc.f["q"][0, 0] + 1j * osc.f["q"][0, 1]
        errs.append(abs(y - np.exp(1j)))
    order = np.polyfit(np.log(dts), np.log(errs), 1)[0]
    assert abs(order - ORDER[name]) <= 0.1, (name, order)


def test_imaginary_axis_stability():
    ys = np.linspace(0.05, math.sqrt(3.0), 40)
    assert np.all(np.abs(R["rk3"](1j * ys)) <= 1 + 1e-15)          # SSP-RK3: stable to sqrt(3)
    assert np.abs(R["rk3"](1j * 1.8)) > 1                           # and not beyond
    assert np.all(np.abs(R["heun"](1j * ys)) > 1)                   # Heun: every undamped mode grows
    assert np.allclose(np.abs(R["heun"](1j * ys)) ** 2, 1 + ys ** 4 / 4)
    # measured, not only the polynomial: 200 steps of w dt = 1
    assert np.linalg.norm(advance("heun", 1.0, 1.0, 200).f["q"][0]) > 10.0     # (5/4)^100
    assert np.linalg.norm(advance("rk3", 1.0, 1.0, 200).f["q"][0]) <= 1.0


def test_ringing_block_gains_energy_only_with_heun_and_weak_dissipation():
    """The defect the stress map's 25 m/s row showed (the limited Riemann solver with Heun: +48 % of
    the impact energy over 300 ns in (r, z)), as a general check on every dissipation kind: a periodic
    elastic block ringing with 1 m/s of noise, 2 000 steps at the solver's own step."""
    from verification.stress import ringing_energy_gain
    for diss in ("monaghan", "riemann", "none"):
        # SSP-RK3 is stable for undamped modes: the energy may only fall (its own O(y^4) damping and the
        # pair dissipation), never rise beyond round-off
        assert ringing_energy_gain("rk3", diss) <= 1e-6, diss
    # Monaghan's linear damping keeps Heun's growth in check (measured +0.3 % of KE0); with the limited
    # Riemann solver (dissipation ~ jump^3) or none, Heun multiplies the noise's energy several times
    assert ringing_energy_gain("heun", "monaghan") <= 0.01
    assert ringing_energy_gain("heun", "riemann") > 1.0
    assert ringing_energy_gain("heun", "none") > 1.0


def test_in_place_updates_match_numpy_bit_for_bit():
    """The integrators' in-place kernels (sphv.integrators.axpy, trapezoid) give NumPy's bits for contiguous
    fields of any shape, and fall back to NumPy for a strided view (whose reshape would be a copy)."""
    from sphv.integrators import axpy, trapezoid
    rng = np.random.default_rng(3)
    for shape in ((17,), (17, 3), (17, 6)):
        y, x, y0, k = (rng.normal(size=shape) for _ in range(4))
        a = 0.37e-9
        want = y + a * x
        axpy(y, a, x)
        assert np.array_equal(y, want)
        want = y0 + a * (k + x)
        trapezoid(y, y0, a, k, x)
        assert np.array_equal(y, want)
    big = rng.normal(size=(17, 6))
    view, x = big[:, ::2], rng.normal(size=(17, 3))
    want = view + 0.5 * x
    axpy(view, 0.5, x)
    assert np.array_equal(big[:, ::2], want)
