"""M4: the oscillating elastic cantilever plate of Gray, Monaghan & Swift (2001), docs/references.md §5b, 10e.

A plate L = 0.2 m by H = 0.02 m (rho = 1000 kg/m^3, E = 2 MPa, nu = 0.3975, plane strain) continues
L/4 into a clamp (the plate there plus three layers of particles above and below it, all held
fixed).  Particles sit at cell centres (j + 1/2) dx, so the moving plate fills [0, L] x [-H/2, H/2]
and the clamp everything at x < 0.  The plate starts straight, with the transverse velocity of the
thin plate's first bending mode, v_y(x) = V_f c0 [M (cos kx - cosh kx) - N (sin kx - sinh kx)] / Q,
kL = 1.875 (the reference set-up's rounded root).  The period is read from the tip's transverse
velocity (the mean over the moving particles within dx of the tip and of the mid-plane): its first
zero crossing is the first extreme of the tip deflection, at T/4 of a free vibration in the first
mode, so T = 4 t_1; the run stops there.  Linear EOS with K = E / (3 (1 - 2 nu)),
c0 = sqrt(K / rho) = 57.03 m/s, as in the reference set-up.

Reference: the same clamped plate in plane-strain linear elasticity, a scikit-fem modal analysis
(verification/fem_modal.py: biquadratic quadrilaterals on 4, 8, 16 elements across, u = 0 on the
clamp face x = 0, the first bending mode picked by its shape, Richardson-extrapolated with the
observed order): T_FE = 2 pi / omega_FE, computed here, never stored.  Thin-plate
(Euler-Bernoulli) theory, omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)) with the exact root
kL = 1.87510, is kept as a metric: it ignores the finite thickness (H/L = 0.1) and the clamp's
2D constraint.  Two things the comparison cannot remove are reported beside it: where the SPH clamp
acts is ambiguous by +-dx/2 (the last held row at -dx/2, the first moving one at +dx/2), which the FE
puts at -+1.0 % of the period at 10 across (``clamp_band_*``); and the thin plate's initial velocity
is not an elastic mode of the thick plate, so it also excites higher modes whose ripple on the tip
velocity makes the first-zero reading itself uncertain by about 1 %: in an undamped FE transient
from the same start (all modes of the 4-across mesh, the tip probe of each level) the tip velocity
crosses zero three times, at 4 t = 0.995, 1.001 and 1.010 T_FE, and the first crossing reads the
period 0.3-0.5 % short (not mesh-converged; kept out of the reference, and SPH's artificial
viscosity may damp the ripple).

Tensile-instability clumping shows as particle pairs closing up: the smallest distance between
particles, over the run (every 20 steps and at the end), is reported against the spacing.

The mechanics options of each variant are a dict (``PlateVariant.mechanics``) over the common
``BASE_MECHANICS``; a variant is one entry of ``VARIANTS``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from scipy.spatial import cKDTree

from sphv.kernels import KERNELS
from sphv.materials import material_from_dict
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY, register
from sphv.solver import Solver

from ..fem_modal import CANTILEVER_KL1, free_length_band, plate_reference, thin_plate_omega
from ..harness import Check, Level, Result, Timer

L, H, RHO, E, NU = 0.2, 0.02, 1000.0, 2e6, 0.3975
KL = 1.875                          # of the initial velocity (the reference set-up's value)
VF = 0.01                           # initial tip velocity / c0: the plate's linear regime
LEVELS, QUICK_LEVELS = (6, 10, 14), (6, 10)
GOAL_NY = 10                        # the goal: within 5 % of the FE period at 10 across
FE_MESHES = (4, 8, 16)              # FE elements across the thickness

#: The mechanics module and the options every variant shares (Gray et al. 2001: AV alpha = beta = 1).
MECHANICS = "seed"
BASE_MECHANICS = {"eos": "linear", "alpha": 1.0, "beta": 1.0}

CHECK_PERIOD = f"|T / T_FE - 1| at {GOAL_NY} across"
CHECK_CLUMP = "smallest particle distance / dx (every level, over the run)"
CHECK_REF = "FE error estimate / |T / T_FE - 1| (every level)"


@dataclass(frozen=True)
class PlateVariant:
    """One M4 variant: a label, the mechanics options over BASE_MECHANICS (keyword arguments of the
    registered mechanics module MECHANICS), the kernel, and at most one declared expected failure
    (check name, mechanism)."""
    label: str
    mechanics: dict = field(default_factory=dict)
    kernel: str = "cubic"
    expected: tuple | None = None
    period: bool = True         # False: the variant asks only whether particles pair up (its period is a metric)


XF_PERIOD = ("a first-order error in dx/H at the plate's free surfaces, which carry the largest bending stress: the "
             "period converges at order ~0.85 (1.3 with the corrected gradient), the same for the cubic and the "
             "quintic kernel and for V_f = 0.001 and 0.01, so it is neither kernel bias nor amplitude, and the FE "
             "plate of the same geometry rules out thickness and clamp; the symmetric (conservative) stress "
             "divergence is not first-order consistent where the kernel is truncated, and the corrected gradient, "
             "which keeps that form, halves the error (+17.6 % -> +9.1 % at 10 across); 5 % needs about 17 "
             "particles across with it, 45 without")
XF_CLUMP = ("the tensile instability (Swegle et al. 1995; Gray et al. 2001): without artificial stress the bending "
            "plate's tensile side has no repulsion against the kernel's negative stiffness in tension, and particles "
            "pair up (the corrected gradient does not change that)")
VARIANTS = [
    PlateVariant("heun/cubic/artificial-stress", {"artificial_stress": 0.3}, expected=(CHECK_PERIOD, XF_PERIOD)),
    PlateVariant("heun/cubic/artificial-stress/corrected-gradient",
                 {"artificial_stress": 0.3, "gradient": "corrected"}, expected=(CHECK_PERIOD, XF_PERIOD)),
    # the drop study's setting (no artificial stress): does the plate's tension make particles pair up?
    PlateVariant("heun/cubic/no-artificial-stress", {"artificial_stress": 0.0}, expected=(CHECK_CLUMP, XF_CLUMP),
                 period=False),
    PlateVariant("heun/cubic/no-artificial-stress/corrected-gradient",
                 {"artificial_stress": 0.0, "gradient": "corrected"}, expected=(CHECK_CLUMP, XF_CLUMP), period=False),
]


def plate_material():
    return material_from_dict({
        "name": "Gray et al. (2001) plate", "density": "1000 kg/m^3", "heat_capacity": "1 J/(kg*K)",
        "conductivity": "1 W/(m*K)", "youngs_modulus": f"{E} Pa", "shear_modulus": f"{E / (2 * (1 + NU))} Pa",
        "bulk_modulus": f"{E / (3 * (1 - 2 * NU))} Pa"}, source="Gray, Monaghan & Swift (2001)")


def theory_period():
    """Thin-plate (Euler-Bernoulli, plane strain) period (s), exact kL = 1.87510: 0.25403 s."""
    return 2 * np.pi / thin_plate_omega(L, H, E, NU, RHO, CANTILEVER_KL1)


@lru_cache(maxsize=None)
def fe_reference():
    """The FE modal reference of the clamped plate (fem_modal.PlateReference), once per process."""
    return plate_reference(L, H, E, NU, RHO, FE_MESHES)


@lru_cache(maxsize=None)
def clamp_band(dx):
    """T(L_free = L -+ dx/2) / T_FE - 1 from the FE (period ratios): the clamp's +-dx/2 ambiguity."""
    lo, hi = free_length_band(L, H, E, NU, RHO, dx / 2, ne=8)
    return 1 / (1 + lo) - 1, 1 / (1 + hi) - 1


def root_strain(tip_amplitude):
    """The continuum's largest bending strain for a first-mode tip deflection (m): (H/2) k^2 w_tip
    (phi''(0) / phi(L) = k^2 for the cantilever mode)."""
    return H / 2 * (CANTILEVER_KL1 / L) ** 2 * tip_amplitude


def mode_velocity(x, vf):
    k = KL / L
    c0 = np.sqrt(E / (3 * (1 - 2 * NU) * RHO))
    M = np.sin(KL) + np.sinh(KL)
    N = np.cos(KL) + np.cosh(KL)
    Q = 2 * (np.cos(KL) * np.sinh(KL) - np.sin(KL) * np.cosh(KL))
    return vf * c0 * (M * (np.cos(k * x) - np.cosh(k * x)) - N * (np.sin(k * x) - np.sinh(k * x))) / Q


def _min_spacing(x):
    return float(cKDTree(x).query(x, k=2)[0][:, 1].min())


def oscillating_plate(ny, mechanics=None, vf=VF, kernel="cubic", t_frac=0.6, spacing_every=20):
    """Run the plate with ``ny`` particles across its thickness; ``mechanics``: options of the
    mechanics module over BASE_MECHANICS.  Returns (measures, solver, wall time in s)."""
    mat = plate_material()
    dx = H / ny
    x = lattice([-L / 4, -H / 2 - 3 * dx], [L, H / 2 + 3 * dx], dx)
    in_plate = np.abs(x[:, 1]) < H / 2
    x = x[in_plate | (x[:, 0] < 0)]
    fixed = x[:, 0] < 0
    p = make_particles(x, dx * dx, [mat], 0, 300.0, 2)
    p["fixed"] = fixed
    p["v"] = np.zeros((p.n, 3))
    p["v"][~fixed, 1] = mode_velocity(x[~fixed, 0], vf)
    kern = KERNELS[kernel]
    h = kern.h_factor * dx
    opts = {**BASE_MECHANICS, **(mechanics or {})}
    mech = REGISTRY.get("mechanics", MECHANICS)(kern, h, 2, Domain.open(), [mat], **opts)
    tip = np.flatnonzero(~fixed & (x[:, 0] > L - dx) & (np.abs(x[:, 1]) < dx))
    hist = []
    dmin = [np.inf]
    T_th = theory_period()
    with Timer() as tm:
        s = Solver(p, [mech], kernel=kern, h=h, integrator="heun")

        def record(sv):
            hist.append((sv.stats.t, float(np.mean(sv.p["v"][tip, 1])), float(np.mean(sv.p.x[tip, 1]))))
            if sv.stats.steps % spacing_every == 0:
                dmin[0] = min(dmin[0], _min_spacing(sv.p.real("x")[:, :2]))
            return hist[-1][1] < 0.0                  # stop at the first zero crossing
        s.run(t_frac * T_th, callback=record)
    a = np.array(hist)
    vt = a[:, 1]
    cross = np.flatnonzero(np.sign(vt[1:]) != np.sign(vt[:-1]))
    times = [a[i, 0] - vt[i] * (a[i + 1, 0] - a[i, 0]) / (vt[i + 1] - vt[i]) for i in cross]
    T = 4 * times[0] if times else np.nan
    dmin = min(dmin[0], _min_spacing(s.p.real("x")[:, :2]))
    amp = float(np.abs(a[:, 2]).max())
    return {"T": T, "T_theory": T_th, "amplitude": amp, "root_strain": root_strain(amp), "min_spacing": dmin / dx,
            "energy_err": s.energy_error(), "history": a, "mechanics": opts}, s, tm.s


def plate_result(variant: PlateVariant, quick=False) -> Result:
    """One variant of M4: the SPH period per level against the FE reference (and thin-plate theory)."""
    fe = fe_reference()
    T_fe, T_th = fe.period, theory_period()
    r = Result("M4", variant.label,
               f"2D cantilever plate 0.2 m x 0.02 m, V_f = {VF}, clamp L/4 with 3 layers, {variant.kernel}, "
               f"mechanics {MECHANICS} {dict(BASE_MECHANICS, **variant.mechanics)}",
               f"scikit-fem plane-strain modal analysis of the clamped plate (Q2, {'/'.join(map(str, FE_MESHES))} "
               f"across, Richardson): T_FE = {T_fe:.5f} s (error estimate {fe.rel_err:.1e}); thin-plate theory "
               f"T = {T_th:.5f} s")
    hist = None
    for ny in (QUICK_LEVELS if quick else LEVELS):
        m, s, w = oscillating_plate(ny, variant.mechanics, kernel=variant.kernel)
        dx = H / ny
        lo, hi = clamp_band(dx)
        r.levels.append(Level(ny, dx, {
            "L2": abs(m["T"] / T_fe - 1), "period_err": m["T"] / T_fe - 1, "period_err_thin": m["T"] / T_th - 1,
            "T_s": m["T"], "clamp_band_lo": lo, "clamp_band_hi": hi, "min_spacing_dx": m["min_spacing"],
            "tip_amplitude_m": m["amplitude"], "root_strain": m["root_strain"], "energy_err": m["energy_err"]},
            w, s.p.n_real, s.stats.steps))
        hist = m["history"]
    r.metrics.update({
        "T_FE_s": T_fe, "T_FE_rel_error_estimate": fe.rel_err, "T_thin_s": T_th, "T_FE_over_T_thin": T_fe / T_th,
        "fem_elements_across": fe.ne, "fem_omega_rad_s": fe.omega, "fem_dofs": fe.dofs,
        "fem_omega_extrapolated": fe.omega_ref, "fem_omega_error_estimate": fe.omega_err,
        "fem_observed_order": fe.order, "fem_wall_s": fe.wall_s,
        "fem_finest_modes": [(md.omega, md.tip_uy, md.sign_changes) for md in fe.modes_finest],
        "tip_history": {"t": hist[::20, 0].tolist(), "v": hist[::20, 1].tolist()}})
    goal = next(lv for lv in r.levels if lv.n == GOAL_NY)
    sph_err = min(lv.errors["L2"] for lv in r.levels)
    period = [
        Check(CHECK_PERIOD, goal.errors["L2"], "<=", 0.05,
              "the issue's goal (issue 9): the period within 5 % of the same-geometry FE reference at 10 particles "
              "across; V_f = 0.01 keeps the plate linear (root strain ~2 %), and the clamp's +-dx/2 ambiguity "
              "(+-1.0 % at 10 across) and the first-zero reading (-0.4 %, FE transient) stay well inside 5 %"),
        Check(CHECK_REF, fe.rel_err / sph_err if sph_err > 0 else np.inf, "<=", 0.1,
              "the reference's error estimate (|extrapolated - finest FE mesh|, relative) must be at most a "
              "tenth of the smallest SPH error it judges"),
    ]
    r.checks = (period if variant.period else []) + [
        Check("max |E - E0| / KE0 (every level)", max(abs(lv.errors["energy_err"]) for lv in r.levels),
              "<=", 1e-4, "an undamped elastic plate with second-order (Heun) time integration at CFL 0.3: a drift of "
              "order (omega dt)^2 per step, as M3's bar; a pairing instability that pumps energy would show here"),
        Check(CHECK_CLUMP, min(lv.errors["min_spacing_dx"] for lv in r.levels), ">=", 0.9,
              "no tensile-instability pairing: the continuum's largest strain at this amplitude is the root's "
              "bending strain (H/2) k^2 w_tip ~ 2 % (root_strain), so lattice neighbours stay within a few per cent "
              "of dx; the artificial-stress plate keeps >= 0.92 dx (its free-surface particles at the tip relax a "
              "little; measured 0.920-0.926), as does the plate without it at 6 across; pairs close to 0.58-0.63 dx.  "
              "0.9 dx, a strain five times the continuum's, separates them"),
    ]
    if variant.expected is not None:
        r.expect_fail(*variant.expected)
    return r


@register("case", "M4", doc="Oscillating elastic cantilever plate (Gray et al. 2001): period against a clamped-plate "
                            "FE modal analysis (and thin-plate theory)")
def case_m4(quick=False):
    return [plate_result(v, quick) for v in VARIANTS]
