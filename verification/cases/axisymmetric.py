"""Axisymmetric (r, z) cases (sphv.geometry.Axisymmetric).

A1, conduction: an infinite cylinder (periodic in z) and a sphere (a half-disc in the (r, z) plane)
with the surface held at Ts, against their series solutions (REFERENCES.md 10c, Carslaw & Jaeger).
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
                      "the issue's bound; the renormalised pairwise operator is second order, the ring weights "
                      "keep it so up to the axis, and the antisymmetric reservoir puts the surface at R to O(dx^2)"),
                Check("order L2", r.order("L2"), ">=", 1.8,
                      "the issue's bound: a second-order operator (the uniform start's jump at t = 0 is taken "
                      "by the antisymmetric reservoir as the series takes it)"),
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
