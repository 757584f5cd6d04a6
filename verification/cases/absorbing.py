"""B1: the absorbing boundary (``substrate.bottom: absorbing``; sphv.boundaries.absorbing_layer).

A plane wave at normal incidence on the viscous boundary of Lysmer & Kuhlemeyer (1969, J. Eng.
Mech. Div. ASCE 95:859), whose tractions t_n = -rho c_p v_n, t_t = -rho c_s v_t match the
impedance of the body, leaves the body without reflection: the continuum's reflection coefficient
is zero for normally incident P and S waves.  A clamped bottom reflects all of it.

The set-up: a 2D column of iron 8 um deep, 8 spacings wide and periodic across, free at the top,
linear EOS with the J2 solid far below yield, no artificial viscosity, Heun.  At t = 0 a Gaussian
velocity pulse (v along the axis for P, across it for S; 1/e half-width H/20) sits at mid-depth; it
splits into an upward and a downward half.  At t = 2.2 H / c both halves have met the bottom once
(the upward one after its reflection at the free top) and nothing reflected from the bottom has come
back: the mechanical energy left, (KE + sum m (e - e0)) / KE0, is the energy reflection
coefficient R_E (0 for the continuum's dashpot, 1 for the clamped bottom).  The energy carried out
is booked (``radiated_J``), so the total-energy balance is also checked.
"""
from __future__ import annotations

import numpy as np

from sphv.boundaries import absorbing_layer, elastic_wave_speeds, spring_layer
from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY, register
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer, observed_order
from .common import seed_material

H = 8e-6


#: the 1/e half-width of the pulse, m
WIDTH = H / 20


def reflected(N, wave, bottom, spring=0.0):
    """(R_E, energy error, solver, wall s) for N rows over the depth H.  ``bottom``: 'fixed' (clamped
    rows), 'absorbing' (the dashpot layer over the lowest rows), or, with H / 2 more iron below the
    interface at -H, 'interface' (that iron thermal only: ``substrate.mechanical_interface:
    absorbing``) and 'clamped-zone' (that iron clamped, the dashpot layer above it: the interface
    kind that reflects, the control of B2).  ``spring`` (Pa/m, with 'absorbing'): springs of that
    stiffness per unit area on the dashpots' rows (the viscous-spring boundary, case B3); the energy
    they hold is counted as left in the body."""
    _, iron = seed_material()
    dx = H / N
    W = 8 * dx
    below = H / 2 if bottom in ("interface", "clamped-zone") else 0.0
    x = lattice([0.0, -H - below], [W, 0.0], dx)
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    cp, cs = elastic_wave_speeds(iron, REGISTRY.plugin("eos", "linear").obj())   # the run's linear EOS
    p = make_particles(x, dx ** 2, [iron], 0, 300.0, 2)
    v = np.zeros((p.n, 3))
    v[:, 1 if wave == "P" else 0] = -1.0 * np.exp(-((x[:, 1] + H / 2) / WIDTH) ** 2)
    p["v"] = v
    if bottom == "fixed":
        p["fixed"] = x[:, 1] < -H + kern.support * h
    else:
        g = absorbing_layer(x, -H, dx, 1, cp, cs)
        if below:
            deep = x[:, 1] < -H
            g[deep] = 0.0
            p["fixed"] = deep
            if bottom == "interface":
                p["thermal_only"] = deep
        p["absorb"] = g
        if spring:
            p["anchor"] = spring_layer(x, -H, dx, 1, spring, spring, iron.density)
            p["x_anchor"] = np.c_[x, np.zeros(len(x))]
    dom = Domain.box([0.0, -3 * H], [W, H], [True, False])
    mech = REGISTRY.plugin("mechanics", "seed")
    m = mech.obj(kern, h, 2, dom, [iron], **mech.options({"eos": "linear", "alpha": 0.0, "beta": 0.0}))
    with Timer() as tm:
        s = Solver(p, [m], kernel=kern, h=h, domain=dom, integrator="heun")
        ke0 = s._mech.kinetic_energy(s.p)
        e0 = float(np.sum(s.p.real("m") * s.p.real("e")))
        s.run(2.2 * H / (cp if wave == "P" else cs))
    left = (s._mech.kinetic_energy(s.p) + float(np.sum(s.p.real("m") * s.p.real("e"))) - e0
            + s._mech.spring_energy(s.p))
    return left / ke0, s.energy_error(), s, tm.s


@register("case", "B1", doc="The absorbing substrate bottom: a plane P (S) wave at normal incidence leaves without reflection")
def case_b1(quick=False):
    out = []
    Ns = (40, 80, 160)
    for wave in (("P",) if quick else ("P", "S")):
        r = Result("B1", f"{wave} wave", f"plane {wave} wave at normal incidence on the absorbing bottom (iron column, "
                   "linear elastic, Heun)", "Lysmer & Kuhlemeyer (1969): no reflection at normal incidence (R_E = 0); "
                   "a clamped bottom reflects all (R_E = 1)")
        for N in Ns:
            R, de, s, wall = reflected(N, wave, "absorbing")
            r.levels.append(Level(N, H / N, {"L2": R, "energy_error": de}, wall, s.p.n_real, s.stats.steps))
        Rf, _, s, wall = reflected(Ns[0], wave, "fixed")
        Rs = [lv.errors["L2"] for lv in r.levels]
        order = observed_order([lv.dx for lv in r.levels], Rs)
        r.metrics.update({"energy_reflected": Rs, "energy_reflected_fixed_bottom": Rf, "order": order})
        r.checks = [
            Check("energy reflected at 160 rows", Rs[-1], "<=", 0.01,
                  "the dashpot is exact for normal incidence in the continuum; what reflects is the pulse's "
                  "discretisation (8 spacings wide at 160 rows) and the 4-row layer's own impedance step, "
                  "which vanish with dx (measured 12 / 1.8 / 0.6 %)"),
            Check("observed order of the reflected energy", order, ">=", 1.5,
                  "the reflection is a discretisation error of a smooth pulse: it must fall with dx (measured "
                  "~2; 1.5 leaves room for the coarsest level, where the pulse is 2 spacings wide)"),
            Check("energy reflected by the clamped bottom (control)", Rf, ">=", 0.95,
                  "the control: a clamped bottom reflects the wave, so the check above can fail"),
            Check("|energy balance| at 160 rows (radiated energy booked)", abs(r.levels[-1].errors["energy_error"]),
                  "<=", 0.01, "the radiated energy is booked by the trapezoid rule at the step's ends (second "
                  "order, as Heun); without artificial viscosity the elastic run keeps its energy to ~1e-3"),
        ]
        out.append(r)
    return out


@register("case", "B2", doc="The absorbing interface over a thermal-only substrate: the plane wave leaves as through B1's bottom")
def case_b2(quick=False):
    """B2: ``substrate.mechanical_interface: absorbing``.  Below the interface the substrate is thermal only
    (at rest, conducting), and the mechanics leaves it out: to the mechanical part the interface is the
    free bottom of B1 with its dashpot layer, so B1's plane waves must leave through it as through B1's
    bottom (the same reflected energy, to round-off: the sums over the mechanical particles are B1's
    sums), while a clamped zone under the same dashpot layer (``mechanical_interface: clamped``) is a
    rigid wall behind it and reflects."""
    out = []
    Ns = (40, 80) if quick else (40, 80, 160)
    for wave in (("P",) if quick else ("P", "S")):
        r = Result("B2", f"{wave} wave", f"plane {wave} wave at normal incidence on the absorbing interface over "
                   "H / 2 of thermal-only iron (linear elastic, Heun)", "Lysmer & Kuhlemeyer (1969): no reflection "
                   "at normal incidence; B1's bottom at the same resolution")
        b1 = []
        for N in Ns:
            R, de, s, wall = reflected(N, wave, "interface")
            r.levels.append(Level(N, H / N, {"L2": R, "energy_error": de}, wall, s.p.n_real, s.stats.steps))
            b1.append(reflected(N, wave, "absorbing")[0])
        Rc, _, _, _ = reflected(Ns[0], wave, "clamped-zone")
        Rs = [lv.errors["L2"] for lv in r.levels]
        gap = max(abs(a - b) for a, b in zip(Rs, b1))
        r.metrics.update({"energy_reflected": Rs, "energy_reflected_b1_bottom": b1,
                          "energy_reflected_clamped_zone": Rc, "largest_difference_from_b1": gap})
        r.checks = [
            Check("|R_E - R_E of B1's bottom|, every level", gap, "<=", 1e-6,
                  "the mechanical particles' sums leave the thermal-only ones out, so they are B1's sums in "
                  "another order (the cell list sees more particles): the first rates agree to 2e-14 relative "
                  "(measured), and the round-off grows over the ~10^3 steps to 4e-9 in R_E (measured, 40 rows); "
                  "a stress term that reached the thermal-only iron would move R_E by 0.1-0.4 (the control)"),
            Check(f"energy reflected at {Ns[-1]} rows", Rs[-1], "<=", 0.01 if not quick else 0.03,
                  "as B1 (measured 12 / 1.8 / 0.6 % at 40 / 80 / 160 rows; the quick set stops at 80)"),
            Check("energy reflected by the dashpot layer over a clamped zone (control)", Rc, ">=", 0.3,
                  "the control: with the iron below clamped instead (mechanical_interface: clamped) the "
                  "interface is a rigid wall behind the dashpots (measured 41 % at 40 rows, 54 % at 80)"),
        ]
        out.append(r)
    return out


#: B3's spring in units of the pulse: a = K w / (2 rho c^2), where the continuum reflects 30 % of the energy
SPRING_A = 0.3


def spring_reflection(a: float) -> float:
    """The energy reflection coefficient of a Gaussian pulse, v ~ exp(-(z / w)^2), at normal incidence
    on a viscous-spring boundary (springs K per unit area beside the Lysmer-Kuhlemeyer dashpot rho c),
    in the continuum.  Harmonic waves reflect with r = -K / (K + 2 i omega rho c), so with s = k w and
    a = K w / (2 rho c^2) the pulse's spectrum |v(k)|^2 ~ exp(-s^2 / 2) gives

        R_E = int_0^inf a^2 / (a^2 + s^2) exp(-s^2 / 2) ds / int_0^inf exp(-s^2 / 2) ds
            = a sqrt(pi / 2) erfcx(a / sqrt 2)

    (0 for the dashpot alone, 1 for a clamp)."""
    from scipy.special import erfcx
    return float(a * np.sqrt(np.pi / 2.0) * erfcx(a / np.sqrt(2.0)))


@register("case", "B3", doc="The viscous-spring boundary: a plane P (S) wave reflects off its springs as the continuum's "
          "r = -K / (K + 2 i omega rho c) predicts")
def case_b3(quick=False):
    """B3: ``substrate.bottom: viscous-spring``.  Its springs give the boundary the static stiffness
    of the iron it replaces (sphv.boundaries.boussinesq_stiffness); here their stiffness K itself is
    verified, through the one wave observable it sets: a pulse reflects off a spring-dashpot boundary
    with the energy fraction spring_reflection(a), a = K w / (2 rho c^2), exact in the continuum.  K
    is chosen so that a = 0.3 (30 % reflected; 10 % more K reflects ~2.5 % more of the energy), B1's
    column, pulse and layer otherwise."""
    _, iron = seed_material()
    cp, cs = elastic_wave_speeds(iron, REGISTRY.plugin("eos", "linear").obj())
    out = []
    Ns = (80, 160, 320)             # three levels for the order in the quick set too (the quick set: P only)
    for wave in (("P",) if quick else ("P", "S")):
        c = cp if wave == "P" else cs
        K = SPRING_A * 2.0 * iron.density * c ** 2 / WIDTH
        ref = spring_reflection(SPRING_A)
        r = Result("B3", f"{wave} wave", f"plane {wave} wave at normal incidence on a viscous-spring bottom, K = "
                   f"{K:.3g} Pa/m (a = {SPRING_A}; iron column, linear elastic, Heun)",
                   f"the continuum's reflection off springs and dashpots: R_E = a sqrt(pi/2) erfcx(a/sqrt 2) = {ref:.4f}")
        Rs = []
        for N in Ns:
            R, de, s, wall = reflected(N, wave, "absorbing", spring=K)
            Rs.append(R)
            r.levels.append(Level(N, H / N, {"L2": abs(R - ref), "energy_error": de}, wall, s.p.n_real, s.stats.steps))
        R0, _, _, _ = reflected(Ns[-1], wave, "absorbing")
        errs = [lv.errors["L2"] for lv in r.levels]
        order = observed_order([lv.dx for lv in r.levels], errs)
        extrapolated = 2.0 * Rs[-1] - Rs[-2]          # Richardson at first order, halving dx
        r.metrics.update({"energy_reflected": Rs, "energy_reflected_reference": ref, "energy_reflected_error": errs,
                          "order": order, "richardson_first_order": extrapolated,
                          "energy_reflected_without_springs": R0, "stiffness_Pa_per_m": K})
        r.checks = [
            Check(f"|R_E - R_E of the continuum| at {Ns[-1]} rows", errs[-1], "<=", 0.02,
                  "the springs sit on the dashpots' 4-row layer, so the boundary they make lies ~1.5 dx above "
                  "the plane: a first-order error, measured 0.043 / 0.025 / 0.013 (P) and 0.039 / 0.025 / 0.013 "
                  "(S) at 80 / 160 / 320 rows; the bound leaves half of the finest level's again"),
            Check("observed order of the error", order, ">=", 0.6,
                  "first order expected (the layer's thickness is 4 dx); measured 0.77 and 0.92 between "
                  "consecutive levels"),
            Check("|first-order Richardson R_E (160, 320 rows) - continuum|", abs(extrapolated - ref), "<=", 0.005,
                  "if the error is the layer's first-order one, the extrapolation removes it: measured 0.0014 "
                  "(P), 0.0019 (S), against 0.013 at 320 rows; 10 % more K would move R_E by 0.008"),
            Check(f"energy reflected without the springs (control, {Ns[-1]} rows)", R0, "<=", 0.05,
                  "the control: B1's dashpots alone reflect 0.2 % at 320 rows (measured), so what B3 measures is the "
                  "springs' stiffness"),
            Check(f"|energy balance| at {Ns[-1]} rows (radiated and spring energy booked)",
                  abs(r.levels[-1].errors["energy_error"]), "<=", 0.01, "as B1 (measured 2e-4)"),
        ]
        out.append(r)
    return out
