"""R3: no spurious motion. A drop at rest on the substrate, and a drop in uniform translation, for
each pair-dissipation kind (sphv.dissipation) and with the particle regularisation.

Both are exact equilibria of the continuum equations and of the discrete ones: at rest every
particle has P = 0 and zero stress, so every pair term vanishes; in uniform translation every
pair's relative velocity is zero, so the continuity, dissipation and stress-rate terms vanish and
the drop moves as a rigid body (Galilean invariance).  A term that used an absolute velocity, a
pressure offset, an unbalanced interface state (melt on solid, two materials) or a
frame-dependent regularisation would move particles; the check is the issue's bound, max |v - v0|
<= 1e-6 of the sound speed after 1000 steps, and the shape: max |x - x0 - v0 t| <= 1e-6 dx.

The scene is the drop study's (36NHTU at 1380 K on iron at 300 K, Mie-Gruneisen, J2 strength,
Newtonian melt viscosity, quintic spline at h = dx, Heun) with conduction off, so that the test is
mechanical: with conduction on, the hot drop's thermal expansion on the cold block is real motion;
and without surface tension (pinned, for when the scene's default gets it), whose pull on the lattice sphere's
staircase corners is real motion too (its own equilibrium is T1's, on a smooth drop).
The summation density is included to show that the check bites: it underestimates the density of
the surface particles (a truncated kernel sum), which the EOS turns into tension.
"""
from __future__ import annotations

import numpy as np

from sphv.particles import make_particles
from sphv.scene import build, scene_from_dict
from sphv.registry import register
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer

STEPS = 1000
V_TRANSLATE = 150.0       # m/s, the study's middle speed
VARIANTS = {              # label: physics entries of the scene
    "monaghan": {"dissipation": "monaghan"},
    "riemann": {"dissipation": "riemann"},
    "riemann+shifting": {"dissipation": "riemann", "regularisation": "shifting"},
    "monaghan/summation-density": {"dissipation": "monaghan", "density": "summation"},
}


def equilibrium(physics, ppd, geometry, moving):
    """(errors, solver, wall s) after STEPS steps: at rest on the substrate (``moving`` False) or the
    drop alone translating along the axis at V_TRANSLATE."""
    sc = scene_from_dict({"geometry": geometry, "drop": {"particles_per_diameter": ppd},
                          "physics": {"thermal": None, "surface_tension": None, **physics}})
    p, modules, kw, mats = build(sc)
    dim = sc.dim
    if moving:                                          # the drop alone, in free flight
        drop = p.mat[:p.n] == 0
        p = make_particles(p.x[drop, :dim], sc.dx ** dim, list(mats), 0, sc.drop.temperature, dim)
    v0 = np.zeros(3)
    v0[dim - 1] = -V_TRANSLATE if moving else 0.0
    p["v"] = np.tile(v0, (p.n, 1))
    x0 = p.real("x").copy()
    c = max(m.sound_speed for m in mats)                 # the Hugoniot intercepts c0 (m/s)
    with Timer() as tm:
        s = Solver(p, modules, **kw)
        s.run(np.inf, callback=lambda sv: sv.stats.steps >= STEPS)
    t = s.stats.t
    dv = np.abs(s.p.real("v") - v0).max() / c
    dx_shape = np.abs(s.p.real("x") - x0 - v0 * t).max() / sc.dx
    err = {"velocity": float(dv), "shape": float(dx_shape), "P_max": float(np.abs(s.p.real("P")).max())}
    return err, s, tm.s, sc


def _checks(fin):
    checks = [
        Check("max |v - v0| / c over the levels", fin["velocity"], "<=", 1e-6,
              "the issue's bound: both states are exact discrete equilibria (every pair term vanishes), so "
              "anything above round-off (~1e-13 here) is a defect; 1e-6 c is a thousandth of a m/s"),
        Check("max |x - x0 - v0 t| / dx over the levels", fin["shape"], "<=", 1e-6,
              "a rigid translation (or rest) keeps every particle on its path; a regularisation that acts "
              "on a flow without relative motion would move them"),
    ]
    return checks


@register("case", "R3", doc="A drop at rest on the substrate and a drop in uniform translation: no spurious motion")
def case_r3(quick=False):
    out = []
    ppds = (12, 16) if quick else (12, 16, 24)         # a round-off check: no order to measure
    geometries = ("2d",) if quick else ("2d", "quarter")
    for geometry in geometries:
        for label, physics in VARIANTS.items():
            for moving in (False, True):
                if quick and (label in ("monaghan", "riemann") or (label.endswith("density") and moving)):
                    continue       # the quick set: riemann + shifting (its pair terms and the shift) and the control
                state = f"translating at {V_TRANSLATE:g} m/s" if moving else "at rest on the substrate"
                r = Result("R3", f"{geometry}/{label}/{'translation' if moving else 'rest'}",
                           f"36NHTU drop {state} ({geometry}, conduction off, {STEPS} steps)",
                           "exact equilibrium: v = v0, x = x0 + v0 t (Galilean invariance)")
                levels = ppds if geometry == "2d" else (12,)
                for ppd in levels:
                    err, s, wall, sc = equilibrium(physics, ppd, geometry, moving)
                    r.levels.append(Level(ppd, sc.dx, err, wall, s.p.n_real, s.stats.steps))
                fin = {k: max(lv.errors[k] for lv in r.levels) for k in ("velocity", "shape")}
                r.metrics.update({"max_velocity_over_c": fin["velocity"], "max_shape_over_dx": fin["shape"],
                                  "max_abs_P_Pa": max(lv.errors["P_max"] for lv in r.levels)})
                r.checks = _checks(fin)
                if label.endswith("summation-density"):
                    # the control: one check (the displacement that follows is reported as a metric)
                    r.checks = r.checks[:1]
                    r.expect_fail(r.checks[0].name,
                                  "the summation density of a surface particle misses the kernel's outer part "
                                  "(no correction for the truncated support), and the EOS turns the deficit into "
                                  "tens of GPa of tension: the drop's surface is pulled in, at rest or in flight")
                out.append(r)
    return out
