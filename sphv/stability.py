"""Where sphv's schemes were mapped stable and accurate (`sphv stress`, verification/stress.py), and
the warnings `sphv explain` gives for a scene outside that region.  The numbers are measurements;
rerun `sphv stress` after a change of the numerics and update them here (the journal's Stability
section has the full map)."""
from __future__ import annotations

import numpy as np

#: the drop impact, (r, z), 8/D, 15 ns, fixed dt = f x the solver's step (cfl 0.3): the largest f at which
#: the energy error stayed within 4 % and no guard tripped, by (integrator, dissipation) (`sphv stress
#: --sweep time_step`, 2026-12-15; the forward-Euler scheme is unstable for undamped waves, so its
#: factor is below 1: the seed's first-order scheme needs a smaller step than the default)
IMPACT_STABLE_FACTOR = {("heun", "monaghan"): 3.52, ("heun", "riemann"): 2.03,
                        ("euler", "monaghan"): 0.78, ("euler", "riemann"): 0.198,
                        ("rk3", "monaghan"): 6.08, ("rk3", "riemann"): 6.08}
#: integrators whose |R(i y)| > 1 for every y (an undamped oscillation grows: tests/test_integrators.py)
UNDAMPED_UNSTABLE = ("heun", "euler")
#: pair dissipations that do not damp a small oscillation at a linear rate, with what was measured
#: (`sphv stress`, 2026-12-15)
WEAK_DISSIPATION = {"riemann": "the (r, z) drop at 25 m/s gained 48 % of its impact energy over 300 ns with heun, "
                               "1.1e-4 with rk3",
                    "none": "a ringing elastic block gains several times its noise's energy in 2 000 heun steps"}
#: impact speeds the energy criterion was checked at ((r, z), `sphv stress --sweep impact_speed`)
SPEED_RANGE_M_S = (25.0, 2000.0)
#: resolutions of the converged-study sweeps (sphv sweep, docs/sweeps/): the spread factor still moved
#: by 4-15 % between the two finest, so below the smallest the answer is coarse
STUDY_RESOLUTIONS = (16, 48)
#: the (r, z) drop at 150 m/s (`sphv stress --sweep resolution`, 2026-12-15): the spread factor against
#: its value at RESOLUTION_REFERENCE per diameter, by particles per diameter (the scene refuses fewer than
#: 8; 48/D gives 2.01, +4 % on 32/D's)
RESOLUTION_REFERENCE = 32
RESOLUTION_SPREAD_DEFICIT = {8: -0.282, 10: -0.230, 12: -0.206, 16: -0.165, 24: -0.155}


def _deficit(n) -> str:
    """The measured spread-factor deficit of the (r, z) 150 m/s drop at the nearest mapped resolution at or
    below n, in words."""
    at = max([k for k in RESOLUTION_SPREAD_DEFICIT if k <= n] or [min(RESOLUTION_SPREAD_DEFICIT)])
    return (f"{-100 * RESOLUTION_SPREAD_DEFICIT[at]:.0f} % below its {RESOLUTION_REFERENCE}/D value at {at}/D in "
            "(r, z), 150 m/s")


#: (r, z) with free sides: the substrate's side ring reflects the impact's surface wave back onto the axis
#: (a cylinder focuses what it reflects), and a free block is converged in width only once that reflection
#: returns late.  Measured (150 m/s, 9 um of iron on the absorbing bottom, 32/D; 2026-12-18, docs/journal "(r, z):
#: the side ring"): the rms spread at D0/V on 32 / 64 / 128 um free blocks reads -0.9 / -0.4 / -0.0 %
#: against 256 um, their reflections returning after 2 r / c_R = 0.20 / 0.41 / 0.81 D0/V.
SIDE_RETURN_CONVERGED = 0.8       # D0/V


def rayleigh_speed(c_s: float, nu: float) -> float:
    """c_R, m/s: the Rayleigh wave speed, the root of Rayleigh's equation (2 - x)^2 = 4 sqrt((1 - a x)(1 - x))
    in x = (c_R / c_s)^2, a = (c_s / c_p)^2 = (1 - 2 nu) / (2 (1 - nu)), for Poisson's ratio 0 <= nu < 0.5."""
    from scipy.optimize import brentq
    a = (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
    x = brentq(lambda x: (2.0 - x) ** 2 - 4.0 * np.sqrt((1.0 - a * x) * (1.0 - x)), 0.5, 1.0 - 1e-15, xtol=1e-15)
    return c_s * float(np.sqrt(x))


def side_return_time(sc) -> float:
    """2 r_side / c_R, s: when the surface wave of the impact, reflected by the block's side at its half
    width, is back on the axis."""
    from .boundaries import elastic_wave_speeds, poisson_ratio
    from .scene import _half_width, resolve_material, scene_eos
    sub, eos = resolve_material(sc, "substrate"), scene_eos(sc)
    c_s = elastic_wave_speeds(sub, eos)[1]
    if c_s <= 0.0:                  # no shear modulus: no surface wave
        return float("inf")
    return 2.0 * _half_width(sc) / rayleigh_speed(c_s, poisson_ratio(sub, eos))


def scene_warnings(sc) -> list[str]:
    """Warnings for a scene outside the mapped region (it may still run: these are not errors)."""
    out = []
    V = sc.drop.velocity
    if not SPEED_RANGE_M_S[0] <= V <= SPEED_RANGE_M_S[1]:
        out.append(f"drop.velocity {V:g} m/s is outside the speeds whose energy balance was mapped "
                   f"({SPEED_RANGE_M_S[0]:g}-{SPEED_RANGE_M_S[1]:g} m/s, sphv stress)")
    n = sc.drop.particles_per_diameter
    if n < STUDY_RESOLUTIONS[0]:
        out.append(f"{n} particles per diameter is below the study's resolutions ({STUDY_RESOLUTIONS[0]}-"
                   f"{STUDY_RESOLUTIONS[1]}/D): the spread factor and the crystallized fraction are coarse "
                   f"({_deficit(n)})")
    elif n < RESOLUTION_REFERENCE:
        out.append(f"{n} particles per diameter: the spread factor is still {_deficit(n)} (sphv stress --sweep "
                   f"resolution); {RESOLUTION_REFERENCE}/D or more gives it within 5 % of the 48/D value")
    cfl = float(sc.physics.mechanics.get("cfl", 0.3))
    d = sc.physics.dissipation
    diss = (d.get("model") if isinstance(d, dict) else d) or "monaghan"
    f = IMPACT_STABLE_FACTOR.get((sc.physics.integrator, diss))
    if f is not None and cfl > 0.3 * f:
        out.append(f"physics.mechanics.cfl {cfl:g} is above the largest stable step mapped for "
                   f"{sc.physics.integrator} with {diss} (cfl {0.3 * f:.2g}; sphv stress)")
    elif f is None and cfl > 0.3:
        out.append(f"physics.mechanics.cfl {cfl:g} with {sc.physics.integrator} and {diss}: no stable step "
                   "was mapped above the default 0.3 (sphv stress)")
    if sc.physics.integrator in UNDAMPED_UNSTABLE and diss in WEAK_DISSIPATION:
        out.append(f"physics.integrator {sc.physics.integrator} with dissipation {diss}: the integrator amplifies "
                   f"undamped oscillations and {diss} does not damp small ones, so the energy creeps up on long or "
                   f"slow runs ({WEAK_DISSIPATION[diss]}); physics.integrator: rk3 is stable for them (sphv stress "
                   "--sweep long_run)")
    sub = sc.substrate
    if sub.mechanical_interface == "absorbing":
        out.append(f"substrate.mechanical_interface: absorbing below {sub.mechanical_depth * 1e6:g} um: a dashpot has "
                   "no static stiffness, and the drop's load is quasi-static for the layer above it; measured on the "
                   "preview drop (thermal only below 4 / 3 um of a 9 um substrate) the rms spread at D0/V moved by "
                   "+7.8 / +12 % and the crystallized fraction at D0/V fell from 0.105 to 0.061 / 0.035 (docs/journal, the "
                   "drop-impact study): for wave problems, not for the drop's answer")
    if sc.geometry == "axisymmetric" and sub.sides == "free":
        from .scene import _half_width
        tau = sc.drop.diameter / sc.drop.velocity
        t = side_return_time(sc)
        if t < SIDE_RETURN_CONVERGED * tau:
            out.append(f"substrate.sides: free in (r, z): the side ring at r = {_half_width(sc) * 1e6:.3g} um reflects "
                       f"the impact's surface wave back onto the axis after {t * 1e9:.3g} ns ({t / tau:.2g} D0/V, before "
                       f"the measures at contact + D0/V); measured at 32/D, 150 m/s, a 32 um free block read the rms "
                       f"spread at D0/V 0.9 % low and the crystallized fraction 3.8 % low against a 128 um one (its "
                       f"reflection back after 0.82 D0/V; this warning below {SIDE_RETURN_CONVERGED:g}); substrate.sides: absorbing on 32 um "
                       "gives the wide block's spread within 0.4 % (docs/journal, \"(r, z): the side ring\")")
    return out
