"""Axisymmetric (r, z) cases (sphv.geometry.Axisymmetric).

A1, conduction: an infinite cylinder (periodic in z) and a sphere (a half-disc in the (r, z) plane)
with the surface held at Ts, against their series solutions (docs/references.md §10c, Carslaw & Jaeger).
Two starts:

* ``mode``: the slowest eigenmode, T - Ts = (T0 - Ts) J0(j_1 r / R) (cylinder) or
  (T0 - Ts) sin(pi s / R) / (pi s / R) (sphere, s the distance from the centre), which decays as
  exp(-alpha j_1^2 t / R^2) or exp(-alpha pi^2 t / R^2): smooth data, the operator's order;
* ``uniform``: T = T0 everywhere, the surface at Ts from t = 0, against the full series (200 / 400 terms)

      cylinder  T - Ts = 2 (T0 - Ts) sum_n J0(j_n r / R) / (j_n J1(j_n)) exp(-alpha j_n^2 t / R^2)
      sphere    T - Ts = 2 (T0 - Ts) sum_n (-1)^(n+1) R / (n pi s) sin(n pi s / R) exp(-alpha n^2 pi^2 t / R^2)

  (second order as well, measured: the antisymmetric reservoir starts at 2 Ts - T0, the series'
  own odd continuation).

The surface is a shell of reservoir particles beyond R (three spacings, the quintic's support) whose
heat capacity is 1e12 times the body's, so that conduction does not change their temperature, which
is set after every step to the antisymmetric value 2 Ts - T(mirror point across the surface): a
Dirichlet condition at r = R, half-way between the last body particle and the first reservoir one.

A1 also runs a Gaussian pulse in an infinite medium (no boundary at all: the operator and the axis
alone), T - Ts = (T0 - Ts) (t0 / (t0 + t))^(k/2) exp(-d^2 / (4 alpha (t0 + t))), k = 2 (cylinder),
3 (sphere).  The 36NHTU solid's
constant k, rho, c; quintic spline at h = dx; pairwise conduction (renormalised), forward Euler at
half the Gershgorin bound; stopped at alpha t / R^2 = 0.05 (the uniform start's centre then at
0.62 (cylinder), 0.42 (sphere) of T0 - Ts).  The error is the ring-volume-weighted L2 of
(T - T_exact) / (T0 - Ts) over the body.

An insulated sphere with a non-uniform temperature conserves its energy sum m e (ring masses) to
round-off: each pair exchanges m_a de_a = -m_b de_b.
"""
from __future__ import annotations

import numpy as np
from scipy.special import j0, j1, jn_zeros

from sphv.geometry import Axisymmetric
from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY, register
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer
from .common import norms, seed_material

R_BODY = 10e-6          # m
T0, TS = 1200.0, 300.0  # K
FO = 0.05               # alpha t / R^2 at the end
SHELL = 3               # reservoir layers (the quintic's support at h = dx)
RESERVOIR = 1e12        # reservoir heat capacity / the body's


def cylinder_exact(r, t, alpha, R=R_BODY, terms=200):
    j = jn_zeros(0, terms)
    s = np.zeros_like(r)
    for jn in j:
        s += j0(jn * r / R) / (jn * j1(jn)) * np.exp(-alpha * jn * jn * t / R ** 2)
    return TS + 2.0 * (T0 - TS) * s


def sphere_exact(d, t, alpha, R=R_BODY, terms=400):
    d = np.maximum(d, 1e-12 * R)
    s = np.zeros_like(d)
    for n in range(1, terms + 1):
        s += (-1) ** (n + 1) * R / (n * np.pi * d) * np.sin(n * np.pi * d / R) * np.exp(-alpha * (n * np.pi) ** 2 * t / R ** 2)
    return TS + 2.0 * (T0 - TS) * s


def _solver(x, dx, body, T, domain, kernel="quintic"):
    steel, _ = seed_material()
    geom = Axisymmetric(domain)
    p = make_particles(x, geom.ring_volume(x, dx * dx), [steel], 0, T, 2)
    p["c"][~body] *= RESERVOIR
    kern = KERNELS[kernel]
    h = kern.h_factor * dx
    mod = REGISTRY.get("thermal", "pairwise")(kern, h, 2, domain)
    return Solver(p, [mod], kernel=kern, h=h, domain=domain, integrator="euler", geometry=geom), steel


def mode_exact(shape, d, t, alpha, R=R_BODY):
    """The slowest eigenmode at time t (``d``: r for the cylinder, the distance from the centre for the sphere)."""
    if shape == "cylinder":
        j = jn_zeros(0, 1)[0]
        return TS + (T0 - TS) * j0(j * d / R) * np.exp(-alpha * j * j * t / R ** 2)
    q = np.pi * np.maximum(d, 1e-12 * R) / R
    return TS + (T0 - TS) * np.sin(q) / q * np.exp(-alpha * np.pi ** 2 * t / R ** 2)


def _reservoir_mirrors(x, d, body, dx, shape):
    """For each reservoir particle, its mirror point across the surface (r -> 2R - r for the cylinder,
    s -> 2R - s along the ray from the centre for the sphere) and the bilinear-interpolation corners
    and weights of the lattice there (index -1 in r is the axis mirror of index 0: T is even)."""
    res = np.flatnonzero(~body)
    lo = np.array([0.0, x[:, 1].min() - 0.5 * dx])
    ij = np.rint((x - lo) / dx - 0.5).astype(int)
    index = {(a, b): k for k, (a, b) in enumerate(ij)}
    xr = x[res]
    if shape == "cylinder":
        xm = np.c_[2 * R_BODY - xr[:, 0], xr[:, 1]]
    else:
        xm = xr * ((2 * R_BODY - d[res]) / d[res])[:, None]
    f = (xm - lo) / dx - 0.5
    i0 = np.floor(f).astype(int)
    w = f - i0
    corners, weights = [], []
    for di, dj in ((0, 0), (1, 0), (0, 1), (1, 1)):
        ci, cj = i0[:, 0] + di, i0[:, 1] + dj
        ci = np.where(ci < 0, -ci - 1, ci)
        wk = (w[:, 0] if di else 1 - w[:, 0]) * (w[:, 1] if dj else 1 - w[:, 1])
        ck = np.array([index.get((a, b), -1) for a, b in zip(ci, cj)])
        if np.any(wk[ck < 0] > 1e-12):                 # only a corner of zero weight may lie off the lattice
            raise RuntimeError("a reservoir mirror point needs a lattice point that does not exist")
        corners.append(np.where(ck < 0, 0, ck))
        weights.append(np.where(ck < 0, 0.0, wk))
    return res, np.array(corners).T, np.array(weights).T


def conduction(shape, n, start="mode"):
    """(errors, solver, wall s, d, T, T_exact) with ``n`` spacings across R.

    The reservoir is antisymmetric about the surface, T_res = 2 Ts - T(mirror point), the mirror
    value interpolated bilinearly on the lattice (exact for the cylinder, whose lattice is symmetric
    about r = R), set by the callback after every step (a lag of one step, O(dt) = O(dx^2)).  (A
    reservoir held at Ts instead is first order: the kernel sees a kink at the surface; measured
    L2 0.025 / 0.014 / 0.0071 / 0.0036 for the cylinder's mode at n = 10-80.)"""
    dx = R_BODY / n
    if shape == "cylinder":
        Lz = 8 * dx
        x = lattice([0.0, 0.0], [R_BODY + SHELL * dx, Lz], dx)
        d = x[:, 0]
        dom = Domain.box([0.0, 0.0], [R_BODY + SHELL * dx, Lz], [False, True])
    else:
        x = lattice([0.0, -R_BODY - SHELL * dx], [R_BODY + SHELL * dx, R_BODY + SHELL * dx], dx)
        d = np.hypot(x[:, 0], x[:, 1])
        x = x[d < R_BODY + SHELL * dx]
        d = d[d < R_BODY + SHELL * dx]
        dom = Domain.open()
    body = d < R_BODY
    steel, _ = seed_material()
    alpha = steel.diffusivity
    T_init = mode_exact(shape, d, 0.0, alpha) if start == "mode" else np.full(d.shape, T0)
    T_init = np.where(body, T_init, TS)
    res, corners, weights = _reservoir_mirrors(x, d, body, dx, shape)
    for _ in range(2 * SHELL):                       # a reservoir mirror may need another reservoir value
        T_init[res] = 2 * TS - np.sum(weights * T_init[corners], axis=1)

    def callback(sv):
        sv.p.e[res] = sv.p.c[res] * (2 * TS - np.sum(weights * sv.p.T[corners], axis=1))
    s, _ = _solver(x, dx, body, T_init, dom)
    t = FO * R_BODY ** 2 / alpha
    with Timer() as tm:
        s.run(t, callback=callback)
    T = s.p.real("T")[body]
    if start == "mode":
        ref = mode_exact(shape, d[body], t, alpha)
    else:
        ref = (cylinder_exact if shape == "cylinder" else sphere_exact)(d[body], t, alpha)
    err = norms(T, ref, s.p.real("m")[body] / s.p.real("rho")[body], T0 - TS)
    return err, s, tm.s, d[body], T, ref


def gaussian(shape, n):
    """A Gaussian pulse in an infinite medium, T = Ts + (T0 - Ts) (t0 / (t0 + t))^(k/2)
    exp(-d^2 / (4 alpha (t0 + t))), k = 2 for the cylinder (d = r, periodic in z), 3 for the sphere
    (d the distance from a centre on the axis); initial width sigma0 = R / 3 (4 alpha t0 = 2 sigma0^2),
    run to t = t0; the body reaches 7.5 sigma0, where T - Ts < 1e-5 (T0 - Ts) at the end.  ``n``
    spacings across R.  No boundary condition enters: the axis treatment and the operator alone."""
    dx = R_BODY / n
    steel, _ = seed_material()
    alpha = steel.diffusivity
    sig0 = R_BODY / 3
    t0 = sig0 ** 2 / (2 * alpha)
    Rd = 7.5 * sig0
    k = 2 if shape == "cylinder" else 3
    if shape == "cylinder":
        Lz = 8 * dx
        x = lattice([0.0, 0.0], [Rd, Lz], dx)
        d = x[:, 0]
        dom = Domain.box([0.0, 0.0], [Rd, Lz], [False, True])
    else:
        x = lattice([0.0, -Rd], [Rd, Rd], dx)
        d = np.hypot(x[:, 0], x[:, 1])
        x, d = x[d < Rd], d[d < Rd]
        dom = Domain.open()

    def exact(t):
        return TS + (T0 - TS) * (t0 / (t0 + t)) ** (k / 2) * np.exp(-d * d / (4 * alpha * (t0 + t)))
    s, _ = _solver(x, dx, np.ones(len(x), bool), exact(0.0), dom)
    with Timer() as tm:
        s.run(t0)
    T = s.p.real("T")
    ref = exact(t0)
    err = norms(T, ref, s.p.real("m") / s.p.real("rho"), T0 - TS)
    return err, s, tm.s, d, T, ref


def insulated_energy(n=10):
    """Relative change of sum m e of an insulated sphere with T = T0 + 300 K (z / R) (1 - s / R)."""
    dx = R_BODY / n
    x = lattice([0.0, -R_BODY], [R_BODY, R_BODY], dx)
    d = np.hypot(x[:, 0], x[:, 1])
    x = x[d < R_BODY]
    T = T0 + 300.0 * (x[:, 1] / R_BODY) * (1.0 - d[d < R_BODY] / R_BODY) + 100.0 * (x[:, 0] / R_BODY) ** 2
    s, steel = _solver(x, dx, np.ones(len(x), bool), T, Domain.open())
    E0 = s.energy()
    s.run(FO * R_BODY ** 2 / steel.diffusivity)
    return abs(s.energy() - E0) / E0, float(np.ptp(s.p.real("T")) / np.ptp(T))


@register("case", "A1", doc="Axisymmetric conduction: a cylinder and a sphere with a fixed surface temperature, "
                            "vs their series; insulated energy to round-off")
def case_a1(quick=False):
    out = []
    sizes = (10, 20, 40) if quick else (10, 20, 40, 80)
    for start in ("gaussian", "mode", "uniform"):
        for shape in ("cylinder", "sphere"):
            title = {"gaussian": "Gaussian pulse in an infinite medium", "mode": "surface at Ts, eigenmode start",
                     "uniform": "surface at Ts, uniform start"}[start]
            ref_name = {"gaussian": "the heat kernel (exact)", "mode": "eigenmode decay (exact)",
                        "uniform": "Fourier-Bessel (cylinder) / Fourier (sphere) series, Carslaw & Jaeger"}[start]
            r = Result("A1", f"{shape}-{start}/pairwise/quintic", f"(r, z) {shape}: {title}", ref_name)
            for n in (sizes if start != "gaussian" else sizes[:3]):
                if start == "gaussian":
                    err, s, wall, d, T, ref = gaussian(shape, n)
                else:
                    err, s, wall, d, T, ref = conduction(shape, n, start)
                r.levels.append(Level(n, R_BODY / n, err, wall, s.p.n_real, s.stats.steps))
            r.profile = {"x": d, "sph": T, "ref": ref, "xlabel": "distance from the axis / centre (m)",
                         "ylabel": "T (K)"}
            fin = r.levels[-1].errors
            r.checks = [
                Check("L2 / (T0 - Ts) (finest)", fin["L2"], "<=", 1e-2,
                      "the issue's bound; the renormalised pairwise operator is second order away from the axis "
                      "(the two columns beside it carry a fixed few-per-cent error from the kink of |r| in the ring "
                      "weight, in a layer whose ring volume falls as dx^2), and the antisymmetric reservoir puts "
                      "the surface at R to O(dx^2)"),
                Check("order L2", r.order("L2"), ">=", 1.8,
                      "the issue's bound: a second-order operator in the ring-volume-weighted norm (the uniform "
                      "start's jump at t = 0 is taken by the antisymmetric reservoir as the series takes it)"),
            ]
            out.append(r)
    dE, spread = insulated_energy(10 if quick else 20)
    r = Result("A1", "insulated-sphere/pairwise/quintic", "(r, z) insulated sphere, non-uniform T",
               "energy conservation: each pair exchanges m_a de_a = -m_b de_b (ring masses)")
    n_e = 10 if quick else 20
    r.levels.append(Level(n_e, R_BODY / n_e, {"energy": dE}, 0.0, 0, 0))
    r.metrics.update({"energy_change": dE, "T_range_final_over_initial": spread})
    r.checks = [Check("|sum m e - E0| / E0", dE, "<=", 1e-12,
                      "pairwise antisymmetric exchange: only round-off (~1e-16 a step, over a few thousand steps)"),
                Check("T range final / initial", spread, "<=", 0.9, "the conduction did act (the test is not vacuous)")]
    out.append(r)
    return out


# ---------------------------------------------------------------------------------------------------
# A3: the breathing mode of a free elastic sphere

def lamb_breathing(steel):
    """(omega, k, c_L, c_T) of the fundamental radial mode of a free sphere of radius R_BODY:
    u = A j1(k s), sigma_ss(R) = 0 gives x cot x = 1 - x^2 c_L^2 / (4 c_T^2), x = k R = omega R / c_L
    (Lamb 1882; docs/references.md §10c), its first root by brentq."""
    from scipy.optimize import brentq
    G = steel.shear_modulus
    K = steel.youngs_modulus * G / (3 * (3 * G - steel.youngs_modulus))
    cL = np.sqrt((K + 4 * G / 3) / steel.density)
    cT = np.sqrt(G / steel.density)
    g = (cL / cT) ** 2 / 4

    def f(x):
        return x * np.cos(x) - np.sin(x) * (1 - g * x * x)
    xs = np.linspace(0.05, 2 * np.pi, 2000)
    fs = f(xs)
    i = np.flatnonzero(np.sign(fs[:-1]) != np.sign(fs[1:]))[0]
    x = brentq(f, xs[i], xs[i + 1])
    return x * cL / R_BODY, x / R_BODY, cL, cT


def breathing(n, V0=0.1, kernel="quintic", dissipation="none"):
    """(period error, energy drift, solver, wall s): a 36NHTU sphere (linear EOS, elastic, no
    dissipation) with the mode's velocity v = V0 j1(k s) s_hat / j1max, ``n`` spacings across R;
    the quarter period is the first zero of the mode's amplitude sum m v . s_hat j1(k s)."""
    from scipy.special import spherical_jn
    steel, _ = seed_material()
    omega, k, cL, cT = lamb_breathing(steel)
    dx = R_BODY / n
    x = lattice([0.0, -R_BODY], [R_BODY, R_BODY], dx)
    d = np.hypot(x[:, 0], x[:, 1])
    x, d = x[d < R_BODY], d[d < R_BODY]
    geom = Axisymmetric()
    p = make_particles(x, geom.ring_volume(x, dx * dx), [steel], 0, 1380.0, 2)
    shape = spherical_jn(1, k * d)
    shat = x / d[:, None]
    v = np.zeros((len(x), 3))
    v[:, :2] = V0 * shape[:, None] * shat / shape.max()
    p["v"] = v
    kern = KERNELS[kernel]
    h = kern.h_factor * dx
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 2, Domain.open(), [steel], eos="linear", strength=True,
                                              dissipation=REGISTRY.from_spec("dissipation", dissipation),
                                              viscosity=REGISTRY.get("viscosity", "none")())
    amp = []
    with Timer() as tm:
        s = Solver(p, [mech], kernel=kern, h=h, geometry=geom, integrator="heun")
        E0 = s.total_energy()
        KE0 = mech.kinetic_energy(s.p)

        def record(sv):
            xr = sv.p.real("x")[:, :2]
            dd = np.hypot(xr[:, 0], xr[:, 1])
            proj = np.sum(sv.p.real("v")[:, :2] * xr / dd[:, None], axis=1)
            amp.append((sv.stats.t, float(np.sum(sv.p.real("m") * proj * spherical_jn(1, k * dd)))))
        record(s)
        s.run(0.4 * 2 * np.pi / omega, callback=record)
    a = np.array(amp)
    i = np.flatnonzero(a[:, 1] < 0)[0]
    t0 = a[i - 1, 0] + (0 - a[i - 1, 1]) / (a[i, 1] - a[i - 1, 1]) * (a[i, 0] - a[i - 1, 0])
    period = 4 * t0
    drift = (s.total_energy() - E0) / KE0
    return period * omega / (2 * np.pi) - 1.0, drift, s, tm.s


@register("case", "A3", doc="Axisymmetric elasticity: the breathing mode of a free elastic sphere vs Lamb's (1882) "
                            "frequency equation")
def case_a3(quick=False):
    steel, _ = seed_material()
    omega, k, cL, cT = lamb_breathing(steel)
    r = Result("A3", "quintic/heun/none", "(r, z) free 36NHTU sphere, breathing mode (linear EOS, elastic)",
               "Lamb (1882): x cot x = 1 - x^2 cL^2 / (4 cT^2), x = omega R / cL")
    for n in ((8, 16, 32) if quick else (8, 16, 32, 64)):
        err, drift, s, wall = breathing(n)
        r.levels.append(Level(n, R_BODY / n, {"period": abs(err), "period_signed": err, "energy": abs(drift)},
                              wall, s.p.n_real, s.stats.steps))
    fin = r.levels[-1].errors
    r.metrics.update({"period_exact_s": 2 * np.pi / omega, "x_root": k * R_BODY, "c_L": cL, "c_T": cT})
    r.checks = [
        Check("|period / T_Lamb - 1| (finest)", fin["period"], "<=", 1e-2, "the issue's bound (1 % at the finest level)"),
        Check("order of the period error", r.order("period"), ">=", 1.0,
              "a free surface (a particle deficit within h of it) gives the wave speed there an O(h) error: "
              "first order at least"),
        Check("energy drift |dE| / KE0 (finest)", fin["energy"], "<=", 1e-3,
              "the pair, hoop and axis terms book their work exactly; Heun's time error is what is left"),
    ]
    return [r]


# ---------------------------------------------------------------------------------------------------
# A2: the axis and the symmetry

def _block_solver(n_r, n_z, dx, rho_factor, v, gradient="standard", dissipation="riemann", strength=True):
    steel, _ = seed_material()
    x = lattice([0.0, -0.5 * n_z * dx], [n_r * dx, 0.5 * n_z * dx], dx)
    geom = Axisymmetric()
    p = make_particles(x, geom.ring_volume(x, dx * dx), [steel], 0, 1380.0, 2)
    p["rho"] = p.rho * rho_factor
    p["m"] = p.m * rho_factor                   # compressed at its lattice: each ring keeps its area
    p["v"] = v(x)
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 2, Domain.open(), [steel], eos="mie-gruneisen",
                                              strength=strength, gradient=gradient,
                                              dissipation=REGISTRY.from_spec("dissipation", dissipation))
    return Solver(p, [mech], kernel=kern, h=h, geometry=geom, integrator="heun"), x, dx


def _interior(x, n_r, n_z, dx, margin=4):
    return (x[:, 0] < (n_r - margin) * dx) & (np.abs(x[:, 1]) < (0.5 * n_z - margin) * dx)


@register("case", "A2", doc="Axisymmetric axis and symmetry: uniform pressure, uniform expansion, a drop at rest "
                            "and in translation along the axis")
def case_a2(quick=False):
    out = []
    sizes = (8, 16, 32)
    # uniform pressure: the pair term and the hoop term cancel beside the axis
    r = Result("A2", "uniform-pressure/quintic", "(r, z) block compressed by 3 % at rest (P ~ 5 GPa)",
               "equilibrium: no force away from the free surface, the axis included")
    for n in sizes:
        s, x, dx = _block_solver(n, 2 * n, 1e-5 / n, 1.03, lambda x: np.zeros((len(x), 3)))
        nr = s.p.n_real
        inside = _interior(x, n, 2 * n, dx)
        P = s.p["P"][:nr]
        scale = P.mean() / (s.p.rho[:nr].mean() * dx)
        err = float(np.abs(s.p["dvdt"][:nr][inside, :2]).max() / scale)
        r.levels.append(Level(n, dx, {"force": err}, 0.0, nr, 0))
    r.checks = [Check("max |a| / (P / (rho dx)) inside (every level)", max(lv.errors["force"] for lv in r.levels),
                      "<=", 5e-3, "the quintic lattice's first moment at h = dx differs from 1 by ~1e-3 and the "
                      "hoop term divides it by r (1.6e-3 at r = dx / 2); with |r| as the r-row weight it was 1.07")]
    out.append(r)
    # uniform expansion: div v = 2a + b exactly with the corrected gradient
    r = Result("A2", "uniform-expansion/quintic/corrected", "(r, z) block, v_r = a r, v_z = b z",
               "div v = 2a + b, L_tt = a")
    a, b = 1e6, -3e5
    for n in sizes:
        def v(x):
            u = np.zeros((len(x), 3))
            u[:, 0] = a * x[:, 0]
            u[:, 1] = b * x[:, 1]
            return u
        s, x, dx = _block_solver(n, 2 * n, 1e-5 / n, 1.0, v, "corrected", "none", False)
        nr = s.p.n_real
        inside = _interior(x, n, 2 * n, dx)
        L = s.p["L"][:nr]
        div = L[:, 0] + L[:, 4] + L[:, 8]
        r.levels.append(Level(n, dx, {"div": float(np.abs(div[inside] - (2 * a + b)).max() / abs(2 * a + b)),
                                      "hoop": float(np.abs(L[inside, 8] - a).max() / a)}, 0.0, nr, 0))
    r.checks = [Check("max |div v - (2a + b)| / |2a + b| inside (every level)",
                      max(lv.errors["div"] for lv in r.levels), "<=", 1e-10,
                      "the corrected gradient is exact for a linear field, and v_r is odd across the axis mirror "
                      "(a linear field through it): round-off"),
                Check("max |L_tt - a| / a inside", max(lv.errors["hoop"] for lv in r.levels), "<=", 1e-12,
                      "L_tt = v_r / r, exact for v_r = a r")]
    out.append(r)
    # a drop at rest on nothing and a drop translating along the axis: no spurious motion
    for V in (0.0, 150.0):
        r = Result("A2", f"drop-{'rest' if V == 0 else 'translation'}/riemann", f"(r, z) 36NHTU drop, v_z = -{V:g} m/s",
                   "exact equilibrium (Galilean invariance)")
        for n in (8, 12, 16):
            steel, _ = seed_material()
            dx = 8e-6 / n
            x = lattice([0.0, -4e-6], [4e-6, 4e-6], dx)
            x = x[np.hypot(x[:, 0], x[:, 1]) < 4e-6]
            geom = Axisymmetric()
            p = make_particles(x, geom.ring_volume(x, dx * dx), [steel], 0, 1380.0, 2)
            v0 = np.array([0.0, -V, 0.0])
            p["v"] = np.tile(v0, (len(x), 1))
            kern = KERNELS["quintic"]
            h = kern.h_factor * dx
            mech = REGISTRY.get("mechanics", "seed")(kern, h, 2, Domain.open(), [steel], eos="mie-gruneisen",
                                                      dissipation=REGISTRY.from_spec("dissipation", "riemann"))
            s = Solver(p, [mech], kernel=kern, h=h, geometry=geom, integrator="heun")
            s.run(np.inf, callback=lambda sv: sv.stats.steps >= 1000)
            dv = float(np.abs(s.p.real("v") - v0).max() / steel.sound_speed)
            dxs = float(np.abs(s.p.real("x")[:, :2] - x - v0[:2] * s.stats.t).max() / dx)
            r.levels.append(Level(n, dx, {"velocity": dv, "shape": dxs}, 0.0, s.p.n_real, s.stats.steps))
        r.checks = [Check("max |v - v0| / c over 1000 steps (every level)", max(lv.errors["velocity"] for lv in r.levels),
                          "<=", 1e-6, "the issue's bound; every pair term and the hoop terms vanish (P = 0, no "
                          "relative motion, v_r = 0)"),
                    Check("max |x - x0 - v0 t| / dx", max(lv.errors["shape"] for lv in r.levels), "<=", 1e-6,
                          "the drop stays spherical: it moves as a rigid body")]
        out.append(r)
    return out


# ---------------------------------------------------------------------------------------------------
# A6: the drop in (r, z) against the quarter-3D drop

def drop_pair(ppd, dissipation="monaghan"):
    """Summaries of the seed's 150 m/s drop (impact stage) in quarter 3D and in (r, z) at ``ppd``, each
    with its impact-stage history (``"history"``: the splat measures every 10 steps)."""
    import json
    import tempfile
    from pathlib import Path

    from sphv.impact import run_scene
    from sphv.scene import scene_from_dict
    out = {}
    for geometry in ("quarter", "axisymmetric"):
        # without surface tension, as A6 was measured (its effect on the (r, z) spread: "Surface tension")
        physics = {"surface_tension": None} | ({} if dissipation == "monaghan" else {"dissipation": dissipation})
        sc = scene_from_dict({"geometry": geometry, "drop": {"particles_per_diameter": ppd}, "physics": physics,
                              "thermal_stage": {"enabled": False}})
        with tempfile.TemporaryDirectory() as tmp:
            out[geometry] = run_scene(sc, Path(tmp) / "run", quiet=True)
            out[geometry]["history"] = [h for h in json.loads((Path(tmp) / "run" / "history.json").read_text())
                                        if h["stage"] == "impact"]
    return out


def symmetric_window(q, a):
    """Two runs' equivalent-disc spread histories compared while the 3D splat ``q`` is still axisymmetric
    to ASYMMETRY_BREAK: (largest |D_rz(t) / D_3d(t) - 1| over t <= t_break, the time of that largest
    difference, t_break), the (r, z) history ``a`` interpolated onto the 3D run's measure times.  t_break
    is the end of the shorter history when the 3D splat never breaks the symmetry."""
    from sphv.impact import symmetry_break_time
    hq, ha = q["history"], a["history"]
    tq = np.array([h["t"] for h in hq])
    ta = np.array([h["t"] for h in ha])
    t_end = min(tq[-1], ta[-1])
    tb = symmetry_break_time(hq)
    tb = t_end if tb is None else min(tb, t_end)
    sel = tq <= tb
    Dq = np.array([h["spread_factor_rms"] for h in hq])[sel]
    Da = np.interp(tq[sel], ta, [h["spread_factor_rms"] for h in ha])
    d = np.abs(Da / Dq - 1.0)
    k = int(np.argmax(d))
    return float(d[k]), float(tq[sel][k]), float(tb)


@register("case", "A6", doc="The seed's drop in (r, z) against the quarter-3D drop at equal resolution (12, 16 per "
                            "diameter, 150 m/s): the spread while the 3D splat is axisymmetric, and the end-of-impact "
                            "crystallized fraction")
def case_a6(quick=False):
    """The issue's comparison: 'until the 3D flow breaks symmetry, spread factor within 3 % and end-of-impact
    crystallized fraction within 0.03'.  The 3D run measures its splat's azimuthal asymmetry (sphv.splat:
    the largest harmonic k = 1..4 of the r^2-weighted drop mass; 0 for an axisymmetric splat); its flow
    has broken the symmetry once that passes 3 %, the bound of the comparison itself, and the
    equivalent-disc spreads are compared at every measure until then.  The spreads at the end of the
    impact, when the 3D splat is some 10 % from axisymmetric, are reported beside it, not checked."""
    from sphv.impact import impact_time_scale
    from sphv.scene import scene_from_dict
    tau = impact_time_scale(scene_from_dict({}))[0]
    out = []
    for diss in ("monaghan", "riemann"):
        r = Result("A6", f"{diss}/150m/s", "8 um 36NHTU drop at 150 m/s on iron: (r, z) against quarter 3D",
                   "the quarter-3D run of the same scene at the same particles per diameter")
        for ppd in (12, 16):
            s = drop_pair(ppd, diss)
            q, a = s["quarter"], s["axisymmetric"]
            dmax, t_at, t_break = symmetric_window(q, a)
            err = {"spread_window": dmax, "spread_window_at_t_over_tau": t_at / tau,
                   "symmetry_break_t_over_tau": t_break / tau,
                   "asymmetry_end_of_impact": q.get("azimuthal_asymmetry_end_of_impact"),
                   "crystallized": abs(a["crystallized_fraction_end_of_impact"] - q["crystallized_fraction_end_of_impact"]),
                   "spread": abs(a["spread_factor_max"] / q["spread_factor_max"] - 1),
                   "spread_3d": q["spread_factor_max"], "spread_rz": a["spread_factor_max"],
                   "cryst_3d": q["crystallized_fraction_end_of_impact"],
                   "cryst_rz": a["crystallized_fraction_end_of_impact"],
                   # the equivalent disc (sphv.splat): a mass moment, not the one particle at the lamella's tip
                   "spread_rms": abs(a["spread_factor_rms_max"] / q["spread_factor_rms_max"] - 1),
                   "spread_rms_3d": q["spread_factor_rms_max"], "spread_rms_rz": a["spread_factor_rms_max"]}
            r.levels.append(Level(ppd, 8e-6 / ppd, err, q["wall_s"]["impact"] + a["wall_s"]["impact"],
                                  q["particles"] + a["particles"], q["impact_steps"] + a["impact_steps"]))
        r.checks = [Check("max |D_rz(t) / D_3d(t) - 1| while the 3D splat is axisymmetric (every level)",
                          max(lv.errors["spread_window"] for lv in r.levels), "<=", 0.03,
                          "the issue's bound: the same axisymmetric flow at the same resolution, until the 3D flow "
                          "breaks the symmetry (its azimuthal asymmetry past 3 %, the bound itself); the equivalent "
                          "disc at every measure, since it scatters 0.9 % (s.d.) under a few per cent change of "
                          "the time step where the largest distance scatters 2.6 % (docs/journal, 'The spread measured "
                          "two ways')"),
                    Check("max |crystallized_rz - crystallized_3d|", max(lv.errors["crystallized"] for lv in r.levels),
                          "<=", 0.03, "the issue's bound")]
        out.append(r)
    return out


# ---------------------------------------------------------------------------------------------------
# A4: Stefan in (r, z): a melt sphere solidifying on a cylindrical iron block

@register("case", "A4", doc="Axisymmetric Stefan: a 36NHTU melt sphere solidifying on a cylindrical iron block, "
                            "solid fraction and axis front vs an r-weighted scikit-fem reference, Richardson-extrapolated")
def case_a4(quick=False):
    """S4's problem revolved about its symmetry axis: a sphere of radius R = 4 um (centre 2 um above the
    contact plane, 1380 K) on an iron cylinder of radius 6 um and height 5 um (300 K), insulated.  The
    reference is S4's FEM on the same nested meshes with the r-weighted weak form
    (``stefan_fem(axisymmetric=True)``, itself checked against the sphere's Fourier series in
    tests/test_fem_axisymmetric.py), Richardson-extrapolated in h with S4's error estimate.  The SPH:
    ring masses, pairwise conduction with the ring factor, the axis mirror; the block's sides and base
    are free surfaces (no exchange across them: insulated, as the FEM's natural boundary), since an
    (r, z) scene takes no mirror-ghost walls."""
    from .fem_stefan import H, R, SAMPLE_T, S4_LEVELS, W, YC, _fem_T_at, _half_positions, disc_level, s4_reference
    from .stefan import numerics, stefan_variants
    steel, iron = seed_material()
    ref = s4_reference(steel, iron, axisymmetric=True)
    fin_fem = ref["finest"]
    solid_err_est = float(np.max(ref["solid_err"]))
    front_err_est = float(np.max(ref["front_err"]))
    Ns = (10, 20) if quick else (10, 20, 40)
    out = []
    for label, scheme, sopts, phase, popts in stefan_variants(True, study=True):
        if phase != "enthalpy":
            continue
        num = numerics(label)
        hs = ", ".join(f"{f['hm'] * 1e6:g}" for f in ref["fem"])
        r = Result("A4", label, "(r, z) 36NHTU melt sphere (1380 K) solidifying on an iron cylinder (300 K), t = 0.4 us",
                   f"scikit-fem P1 enthalpy-Kirchhoff FEM, r-weighted weak form, latent heat integrated over each "
                   f"element, BDF2, on {len(S4_LEVELS)} nested meshes (h = {hs} um, up to {fin_fem['nodes']} nodes), "
                   f"Richardson-extrapolated in h")
        for N in Ns:
            dx = R / N
            x, mat = _half_positions(dx)
            geom = Axisymmetric()
            p = make_particles(x, geom.ring_volume(x, dx * dx), [iron, steel], mat, np.where(mat == 1, 1380.0, 300.0), 2)
            s, solid, front, wall = disc_level(p, x, dx, num, scheme, sopts, phase, popts, geometry=geom)
            vol = s.p.real("m") / s.p.real("rho")
            errs = norms(s.p.real("T"), _fem_T_at(fin_fem, x), vol, 1080.0)
            errs["solid_err"] = float(np.max(np.abs(np.subtract(solid, ref["solid"]))))
            errs["front_err_dx"] = float(np.max(np.abs(np.subtract(front, ref["front"]))) / dx)
            errs["energy"] = abs(s.energy() - s.E0) / s.E0
            r.levels.append(Level(N, dx, errs, wall, s.p.n_real, s.stats.steps))
        r.metrics.update({
            "t": list(SAMPLE_T), "solid_fraction_sph": solid, "solid_fraction_fem": list(ref["solid"]),
            "front_sph": front, "front_fem": list(ref["front"]),
            "fem": [{k: v for k, v in f.items() if k not in ("T", "mesh")} for f in ref["fem"]],
            "fem_solid_order_space": ref["solid_order"], "fem_front_order_space": ref["front_order"],
            "fem_solid_order_time": ref["solid_time_order"], "fem_solid_err_estimate": solid_err_est,
            "fem_front_err_estimate": front_err_est,
            "fem_wall_s": float(sum(f["wall_s"] for f in ref["fem"]) + sum(f["wall_s"] for f in ref["time_levels"][1:])),
            "block": {"radius_m": W / 2, "height_m": H}, "centre_height_m": YC,
        })
        axis = np.abs(x[:, 0] - dx / 2) < 1e-3 * dx
        r.profile = {"x": x[axis, 1], "sph": s.p.real("T")[axis], "ref": _fem_T_at(fin_fem, x[axis]),
                     "xlabel": "z beside the axis (m)"}
        fin = r.levels[-1].errors
        r.checks = [
            Check("max |solid fraction - FEM| over time (finest)", fin["solid_err"], "<=", 0.02,
                  "S4's bound: the lattice surface and the front staircase are first-order errors (~dx/R on the "
                  "surface layer, of which the solid fraction sees part)"),
            Check("front on the axis vs FEM (every level, in dx)", max(lv.errors["front_err_dx"] for lv in r.levels),
                  "<=", 1.0, "the enthalpy front moves one particle at a time: within one spacing"),
            Check("FEM solid-fraction error estimate / SPH error", solid_err_est / max(fin["solid_err"], 1e-300),
                  "<=", 0.1, "the reference must be 10x more accurate than the SPH it judges (S4's estimate: the "
                  "move of the Richardson value when the finest level is added, plus the time error)"),
            Check("FEM axis-front error estimate (finest dx)", front_err_est / dx, "<=", 0.1,
                  "the reference's front must be 10x inside the one-spacing tolerance"),
            Check("L2(T) vs FEM (finest)", fin["L2"], "<=", 2e-2,
                  "S4's bound: discontinuous start, staircase surface and a moving front: 2 % of the 1080 K jump"),
            Check("order L2(T)", r.order(), ">=", 0.8, "first order expected; 0.8 for the pre-asymptotic range"),
            Check("|sum m e - E0| / E0 (finest)", fin["energy"], "<=", 1e-12,
                  "pairwise exchange with the ring factor, free surfaces, the axis mirror: energy to round-off"),
        ]
        r.expect_fail("FEM solid-fraction error estimate / SPH error",
                      "the SPH is more accurate here than the reference can show at 10x: its solid fraction is within "
                      "0.21 % of the drop mass at 40 per radius (order 2.3 over 10-40), while the FEM's solid fraction "
                      "converges at first order (1.23 in (r, z), 1.15 in S4's plane, measured on its levels 0-2: not the "
                      "ring weight), leaving an estimate of 0.047 %; a fifth level (h = 25 nm, about 84 000 nodes and "
                      "an hour here) would be needed. The SPH's error plus the estimate is still ten times inside the "
                      "2 % bound")
        out.append(r)
    return out
