"""Surface-tension cases (sphv.surface_tension; docs/references.md §10d), for both models (csf, pairwise).

The drop: the seed's 36NHTU melt (rho 7870 kg/m^3, sigma 1.8 N/m, mu 5.4 mPa s), R = 4 um, as
concentric shells of spacing dx = D / N (rings in 2D, Fibonacci-spread shells in 3D, each particle
the drop's volume over their number): a smooth surface, since a lattice cut to a circle has a
staircase whose corners carry a curvature ~ 1 / dx (measured with the CSF on a lattice disc: the
summed capillary force 1.24, 1.44, 1.73 x sigma kappa A at 20, 40, 80 per diameter, against 1.030,
1.016, 1.0065 on rings).  Linear EOS with a stand-in sound speed c = 400 m/s (the real melt's 4569
m/s would need 11x the steps): the capillary flow's Mach number stays below 0.003 and the
compressibility's correction to a Rayleigh frequency, (omega R / c)^2, is 0.2 %.  Quintic spline at
h = dx, Heun.

T1  Laplace pressure of a static drop: released at rest with p = 0, it settles (Monaghan's artificial
    viscosity, 2 us ~ 4 capillary times sqrt(rho R^3 / sigma)); the mean mechanical pressure inside
    r < R - 3h (the EOS pressure, plus the cohesion's virial for the pairwise model) against
    sigma / R (2D), 2 sigma / R (3D); the parasitic current as a capillary number max|v| mu / sigma.
T2  Rayleigh oscillation: released with the mode-2 potential flow of amplitude 5 % of R and the
    Laplace pressure inside, the Riemann solver's low dissipation and the melt's viscosity; the period
    from the zero crossings of the mass quadrupole against
    omega^2 = n (n^2 - 1) sigma / (rho R^3) (2D), n (n - 1)(n + 2) sigma / (rho R^3) (3D).
T3  Conservation over the oscillation (in T2's results): kinetic + internal + surface energy (the
    integrated capillary work), and the net capillary force (zero to round-off for the pair force; the
    CSF's departure reported).  (r, z): the section of a sphere as half rings, ring masses; the CSF
    adds the azimuthal curvature -n_r / r.  The pairwise model refuses (r, z).
T4  Rayleigh-Plateau: one wavelength of a periodic (r, z) melt column, started in Rayleigh's growing
    mode at 2 % of R for five wavenumbers kR around the fastest (0.697); the growth rate of the
    surface's cos kz amplitude against Rayleigh's gamma(kR), and the fastest-growing wavelength (the
    vertex of the parabola through the largest measured rate and its neighbours) against his 9.01 R
    (CSF only: the pairwise model refuses (r, z)).
"""
from __future__ import annotations

import numpy as np

from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import make_particles
from sphv.registry import REGISTRY, register
from sphv.errors import SimulationError
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer
from .common import seed_material

R_DROP = 4e-6             # m
C_STANDIN = 400.0         # m/s
MODELS = ("csf", "balanced_csf", "pairwise")
DEFAULT_MODEL = "csf"


def shells(R, dx, dim):
    """Concentric rings (2D) / shells (3D) at radii (k + 1/2) dx, each with round(perimeter / dx)
    (round(area / dx^2)) points, evenly spread (rings staggered by half a step, shells on a Fibonacci
    spiral).  Returns (points, volumes): each point the volume of its annulus (shell) over its count,
    so the density is uniform ring by ring (rounding the count of an inner ring would otherwise leave it
    20 % dense, a spurious normal at the centre)."""
    pts, vol = [], []
    for k in range(int(round(R / dx))):
        r = (k + 0.5) * dx
        if dim == 2:
            n = max(1, int(round(2 * np.pi * r / dx)))
            th = (np.arange(n) + 0.5 * (k % 2)) * 2 * np.pi / n
            pts.append(np.c_[r * np.cos(th), r * np.sin(th)])
            vol.append(np.full(n, np.pi * ((k + 1) ** 2 - k ** 2) * dx ** 2 / n))
        else:
            n = max(1, int(round(4 * np.pi * r * r / dx ** 2)))
            i = np.arange(n) + 0.5
            phi, th = np.arccos(1 - 2 * i / n), np.pi * (1 + 5 ** 0.5) * i
            pts.append(r * np.c_[np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)])
            vol.append(np.full(n, 4.0 / 3.0 * np.pi * ((k + 1) ** 3 - k ** 3) * dx ** 3 / n))
    return np.concatenate(pts), np.concatenate(vol)


def half_rings(R, dx):
    """The (r, z) section of a sphere: half rings r >= 0 at radii (k + 1/2) dx, round(pi rho / dx) points
    each at the angles -pi/2 + (i + 1/2) pi / n (none on the axis; the axis mirror completes them).
    Returns (points, areas): each point the area of its half annulus over its count."""
    pts, area = [], []
    for k in range(int(round(R / dx))):
        rho = (k + 0.5) * dx
        n = max(1, int(round(np.pi * rho / dx)))
        th = -0.5 * np.pi + (np.arange(n) + 0.5) * np.pi / n
        pts.append(np.c_[rho * np.cos(th), rho * np.sin(th)])
        area.append(np.full(n, 0.5 * np.pi * ((k + 1) ** 2 - k ** 2) * dx ** 2 / n))
    return np.concatenate(pts), np.concatenate(area)


def rayleigh_omega(n, dim, sigma, rho, R=R_DROP):
    k = n * (n * n - 1) if dim == 2 else n * (n - 1) * (n + 2)
    return float(np.sqrt(k * sigma / (rho * R ** 3)))


def lamb_damping(n, dim, nu, R=R_DROP):
    """The amplitude decay rate of mode n of a drop of small kinematic viscosity nu: Lamb's (1932, sec.
    355) (n - 1)(2n + 1) nu / R^2 for a sphere (docs/references.md §10d); for a 2D column 2n(n - 1) nu / R^2,
    from the same dissipation argument (the potential flow phi = A r^n cos n theta dissipates
    mu * closed integral of d|u|^2/dr = 4 pi mu n^2 (n - 1) A^2 R^(2n-2) per unit length against its kinetic
    energy rho pi n A^2 R^(2n) / 2, and the amplitude decays at half the energy's rate)."""
    return float(((n - 1) * (2 * n + 1) if dim == 3 else 2 * n * (n - 1)) * nu / R ** 2)


def decay_rate(t, q, crossings):
    """The decay rate of an oscillation's amplitude: the least-squares slope of -log|q| at its extreme
    between each pair of consecutive zero crossings (full half-cycles only; nan with fewer than three)."""
    peaks = [(t[i0 + 1 + np.argmax(np.abs(q[i0 + 1:i1 + 1]))], np.max(np.abs(q[i0 + 1:i1 + 1])))
             for i0, i1 in zip(crossings[:-1], crossings[1:]) if i1 > i0]
    if len(peaks) < 3:
        return float("nan")
    tp, qp = np.array(peaks).T
    return float(-np.polyfit(tp, np.log(qp), 1)[0])


def capillary_drop(model, ppd, dim, *, laplace_start=False, mode_amplitude=0.0, dissipation="riemann",
                   options=None, geometry="cartesian", integrator="heun", mechanics_options=None, mode=2):
    """(solver, mechanics, melt) for the drop at ``ppd`` per diameter, at rest with p = 0, or with the
    Laplace pressure inside (``laplace_start``) and the mode-n potential flow whose displacement
    amplitude is ``mode_amplitude`` R (n = ``mode``, 2 or 3; 2D: phi ~ x^2 - y^2, x^3 - 3 x y^2; 3D and (r, z):
    axisymmetric about z, phi ~ 2 z^2 - r^2, 2 z^3 - 3 z r^2, i.e. rho^n P_n)."""
    from sphv.geometry import Axisymmetric
    melt, _ = seed_material()
    dx = 2 * R_DROP / ppd
    axi = geometry == "axisymmetric"
    geom = Axisymmetric() if axi else None
    if axi:                              # a sphere as its (r, z) section, ring volumes
        x, area = half_rings(R_DROP, dx)
        p = make_particles(x, geom.ring_volume(x, area), [melt], 0, 1380.0, 2)
    else:
        x, vol = shells(R_DROP, dx, dim)
        p = make_particles(x, vol, [melt], 0, 1380.0, dim)
    sphere = axi or dim == 3
    sig, rho0 = melt.surface_tension, melt.density
    K = rho0 * C_STANDIN ** 2
    v = np.zeros((p.n, 3))
    if mode_amplitude and mode == 3:
        om = rayleigh_omega(3, 3 if sphere else 2, sig, rho0)
        if sphere:                        # phi = A (2 z^3 - 3 z r^2) = 2 A rho^3 P_3: u_rho = 6 A R^2 P_3
            A = mode_amplitude * om / (6 * R_DROP)
            z = x[:, 1] if axi else x[:, 2]
            ra = x[:, :1] if axi else x[:, :2]          # the in-plane components of r
            v[:, :ra.shape[1]] = -6 * A * z[:, None] * ra
            v[:, 1 if axi else 2] = A * (6 * z ** 2 - 3 * np.sum(ra ** 2, axis=1))
        else:                             # phi = A (x^3 - 3 x y^2) = A rho^3 cos 3 theta: u_rho = 3 A R^2 cos 3 theta
            A = mode_amplitude * om / (3 * R_DROP)
            v[:, 0], v[:, 1] = 3 * A * (x[:, 0] ** 2 - x[:, 1] ** 2), -6 * A * x[:, 0] * x[:, 1]
    elif mode_amplitude:
        if mode != 2:
            raise ValueError(f"mode {mode}: 2 or 3")
        A = mode_amplitude * rayleigh_omega(2, 3 if sphere else 2, sig, rho0) / 2
        if axi:                           # phi ~ 2 z^2 - r^2: v_r = -A r / 2, v_z = A z
            v[:, 0], v[:, 1] = -A * x[:, 0] / 2, A * x[:, 1]
        elif dim == 2:
            v[:, 0], v[:, 1] = A * x[:, 0], -A * x[:, 1]
        else:
            v[:, 0], v[:, 1], v[:, 2] = -A * x[:, 0] / 2, -A * x[:, 1] / 2, A * x[:, 2]
    p["v"] = v
    if laplace_start:
        p["rho"] = p.rho * (1 + sig * (2 if sphere else 1) / R_DROP / K)
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    mech = REGISTRY.get("mechanics", "seed")(
        kern, h, dim, Domain.open(), [melt], strength=False,
        eos_model=REGISTRY.plugin("eos", "linear").obj(bulk_modulus=K),
        dissipation=REGISTRY.from_spec("dissipation", dissipation),
        surface_tension=REGISTRY.plugin("surface_tension", model).obj(**(options or {})), **(mechanics_options or {}))
    return Solver(p, [mech], kernel=kern, h=h, integrator=integrator, geometry=geom), mech, melt


def laplace(model, ppd, dim, t_settle=2e-6, geometry="cartesian", options=None, dissipation="monaghan"):
    """T1 at one level: (errors, solver, wall s).  Monaghan's artificial viscosity settles the drop
    (the equilibrium pressure does not depend on the dissipation; the low-dissipation Riemann solver
    leaves the start's acoustic ringing, 4 % of the capillary speed after 2 us)."""
    s, mech, melt = capillary_drop(model, ppd, dim, geometry=geometry, options=options, dissipation=dissipation)
    with Timer() as tm:
        s.run(t_settle)
    x = s.p.real("x")[:, :dim]
    centre = x.mean(0) if geometry == "cartesian" else np.array([0.0, np.average(x[:, 1], weights=s.p.real("m"))])
    r = np.linalg.norm(x - centre, axis=1)
    inner = r < R_DROP - KERNELS["quintic"].support * mech.h
    P = s.p.real("P") + (s.p.real("P_st") if "P_st" in s.p else 0.0)
    exact = melt.surface_tension * (2 if (dim == 3 or geometry == "axisymmetric") else 1) / R_DROP
    vmax = float(np.linalg.norm(s.p.real("v"), axis=1).max())
    u_cap = np.sqrt(melt.surface_tension / (melt.density * R_DROP))
    err = {"pressure": abs(float(np.mean(P[inner])) / exact - 1), "pressure_ratio": float(np.mean(P[inner])) / exact,
           "pressure_scatter": float(np.std(P[inner]) / exact), "capillary_number": vmax * melt.viscosity / melt.surface_tension,
           "vmax_over_capillary_speed": vmax / u_cap}
    return err, s, tm.s


#: (label, dim, geometry, levels in particles per diameter): quick set, then the full set's additions
CONFIGS_QUICK = (("2d", 2, "cartesian", (20, 30, 40)), ("rz", 2, "axisymmetric", (20, 30, 40)))
CONFIGS_FULL = (("2d", 2, "cartesian", (20, 30, 40)), ("rz", 2, "axisymmetric", (20, 40, 80)),
                ("3d", 3, "cartesian", (12, 16, 20)))


#: T2's dissipation by geometry.  The Riemann solver (Zhang et al.'s limiter: no dissipation in
#: expansion, and in compression only in proportion to the jump) lets the capillary forces' noise grow
#: in (r, z) and 3D: the oscillating drop's kinetic energy ran to 10^3-10^4 of the mode's within three
#: periods (csf and balanced_csf at 20 / 40 per diameter in (r, z), 12 / 16 in 3D; the static (r, z)
#: drop under csf too; balanced_csf with the carried curvature still at 40 in (r, z), 2026-12-16), where
#: the 2D drop stays clean.  A weak Monaghan viscosity (alpha = 0.03, beta = 0.06: 3 % of the study's)
#: holds both geometries; its own damping is part of what T2's damping check measures, and the case
#: reports it apart (``dissipation_ratio``: the viscosity's and the pair term's booked heat as a decay
#: rate).  Before the balanced CSF carried its curvature into the body (it faded to zero 2-3 spacings
#: in), a weaker viscosity did not give Lamb's rate at any fixed alpha: the force fed the mode (damping /
#: Lamb in (r, z) at 20 / 30 / 40 / 60 / 80 per diameter: alpha 0.1: 1.48 / 1.47 / 1.52 / - / -; 0.03:
#: 0.52 / 0.65 / 0.79 / 1.01 / -3.1; 0.01: 0.22 / 0.51 / 0.71 / blew up); now 0.03: 1.13 / 1.07 / 1.04
#: at 20 / 30 / 40, 0.01: 0.81 / 0.84 / 0.93, the decay within 0.1 Lamb rates of the booked heat's.
T2_DISSIPATION = {"2d": "riemann", "rz": {"model": "monaghan", "alpha": 0.03, "beta": 0.06},
                  "3d": {"model": "monaghan", "alpha": 0.03, "beta": 0.06}}


def _configs(model, quick):
    out = CONFIGS_QUICK if quick else CONFIGS_FULL
    geoms = REGISTRY.plugin("surface_tension", model).obj.geometries
    return [c for c in out if c[2] in geoms]


@register("case", "T1", doc="Surface tension: the Laplace pressure of a static drop (2D, (r, z), 3D), and its "
                            "parasitic currents as a capillary number")
def case_t1(quick=False):
    out = []
    for model in MODELS:
        for label, dim, geometry, levels in _configs(model, quick):
            sphere = dim == 3 or geometry == "axisymmetric"
            r = Result("T1", f"{model}/{label}", f"static 36NHTU melt drop, R = 4 um, {label}, settled 2 us",
                       "Laplace: sigma / R (2D column), 2 sigma / R (sphere: 3D, (r, z))")
            for n in levels:
                err, s, wall = laplace(model, n, dim, geometry=geometry)
                r.levels.append(Level(n, 2 * R_DROP / n, err, wall, s.p.n_real, s.stats.steps))
            at20 = next((lv for lv in r.levels if lv.n == 20), r.levels[-1])
            r.metrics.update({"pressure_ratio": [lv.errors["pressure_ratio"] for lv in r.levels],
                              "capillary_number": [lv.errors["capillary_number"] for lv in r.levels],
                              "model": s.modules[0].surface_tension.describe(), "sphere": sphere})
            r.checks = [
                Check(f"|dP / (sigma kappa) - 1| at {at20.n} per diameter", at20.errors["pressure"], "<=", 0.05,
                      "the issue's bound; the CSF's summed force on shells is first order in dx / R (3 % at 20 in 2D)"),
                Check("parasitic capillary number max|v| mu / sigma after 2 us (every level)",
                      max(lv.errors["capillary_number"] for lv in r.levels), "<=", 1e-3,
                      "negligible for the study: the seed's impacts have mu V / sigma = 0.3-0.6, a thousand times "
                      "more (SPH CSF results in the literature lie at 1e-4-1e-3)"),
            ]
            out.append(r)
    return out


def mass_centred(x, m, axi):
    """Positions from the drop's mass centre; in (r, z) the centre stays on the axis (only z shifts)."""
    c = np.sum(m[:, None] * x, 0) / m.sum()
    if axi:
        c[0] = 0.0
    return x - c


def force_depth_period_factor(s, axi, dim, n=2, R=R_DROP):
    """The period factor that the capillary force's depth alone predicts for mode n: the force acts on
    the surface layers, a depth inside the surface where the mode's potential flow displaces the melt by
    (r / R)^(n - 1) of the surface's, so the restoring work, and omega^2, are the force-weighted mean of
    that factor times Rayleigh's: period / Rayleigh's = <(r / R)^(n - 1)>_F^(-1/2) (r from the mass
    centre; the radial force of the start as the weight).  A first-order error in dx / R that no curvature
    reading removes (docs/journal, "Where the curvature is read")."""
    m, a = s.p.real("m"), s.p.real("a_st")
    k = 3 if (dim == 3 and not axi) else 2
    d = mass_centred(s.p.real("x"), m, axi)[:, :k]
    r = np.linalg.norm(d, axis=1)
    F = -m * np.sum(a[:, :k] * d, axis=1) / np.maximum(r, 1e-300)      # inward radial force
    return float((np.sum(F * (r / R) ** (n - 1)) / np.sum(F)) ** -0.5) if np.sum(F) > 0 else float("nan")


def oscillation(model, ppd, dim, periods=3.0, dissipation="riemann", options=None, geometry="cartesian",
                integrator="heun", mode=2):
    """T2/T3 at one level: (errors, solver, mechanics, record (t, quadrupole, KE, E, |net force|, dissipated heat J), wall s).
    ``mode``: 2 (T2), or 3 (the mode that tells the force's depth from a mode-independent error: docs/journal)."""
    s, mech, melt = capillary_drop(model, ppd, dim, laplace_start=True, mode_amplitude=0.05, dissipation=dissipation,
                                   options=options, geometry=geometry, integrator=integrator, mode=mode)
    axi = geometry == "axisymmetric"
    omega = rayleigh_omega(mode, 3 if (axi or dim == 3) else 2, melt.surface_tension, melt.density)
    T = 2 * np.pi / omega
    rec = []

    def record(sv):
        m, a = sv.p.real("m"), sv.p.real("a_st")
        xc = mass_centred(sv.p.real("x"), m, axi)
        if axi:                        # the ring masses' quadrupole sum m (2 z^2 - r^2); only F_z is a net force
            r, z = xc[:, 0], xc[:, 1]
            q = np.sum(m * (2 * z ** 2 - r ** 2)) if mode == 2 else np.sum(m * (2 * z ** 3 - 3 * z * r ** 2))
            F = abs(np.sum(m * a[:, 1]))
        else:
            r2 = xc[:, 0] ** 2 + xc[:, 1] ** 2
            if mode == 2:
                q = (np.sum(m * (xc[:, 0] ** 2 - xc[:, 1] ** 2)) if dim == 2
                     else np.sum(m * (2 * xc[:, 2] ** 2 - r2)))
            else:
                q = (np.sum(m * (xc[:, 0] ** 3 - 3 * xc[:, 0] * xc[:, 1] ** 2)) if dim == 2
                     else np.sum(m * (2 * xc[:, 2] ** 3 - 3 * xc[:, 2] * r2)))
            F = np.abs(np.sum(m[:, None] * a, 0)).max()
        b = mech.budget
        rec.append((sv.stats.t, q, mech.kinetic_energy(sv.p), sv.total_energy(), F,
                    b["viscous_J"] + b[mech.dissipation.budget_key]))
    blew_up = None
    with Timer() as tm:
        s.run(1e-30)                 # one evaluation: the capillary forces of the start
        record(s)
        depth_factor = force_depth_period_factor(s, axi, dim, n=mode)
        try:
            s.run(periods * T, callback=record)
        except SimulationError as exc:          # a blow-up is a failed level, not a crashed case
            blew_up = str(exc)
    a = np.array(rec)
    q = a[:, 1] - a[:, 1].mean()
    z = np.flatnonzero(np.sign(q[:-1]) != np.sign(q[1:]))
    tz = np.array([a[i, 0] - q[i] * (a[i + 1, 0] - a[i, 0]) / (q[i + 1] - q[i]) for i in z])
    period = 2 * float(np.mean(np.diff(tz))) if tz.size >= 3 else np.nan
    beta = decay_rate(a[:, 0], q, z)
    nu = melt.viscosity / melt.density
    beta_lamb = lamb_damping(mode, 3 if (axi or dim == 3) else 2, nu)
    KE0 = a[0, 2]
    # the rate at which the dissipation (the melt's viscosity and the pair dissipation, as booked) takes the
    # mode's energy, over whole half-cycles: heat / (2 x mean mode energy x time), the mode's energy twice its
    # mean kinetic energy.  A mode whose amplitude decays more slowly than that is being fed by a force that
    # is not conservative (the unexplained rate below)
    heat_rate = np.nan
    if z.size >= 3:
        i0, i1 = z[0], z[-1]
        heat_rate = float((a[i1, 5] - a[i0, 5]) / (4 * np.mean(a[i0:i1, 2]) * (a[i1, 0] - a[i0, 0])))
    force_scale = np.sum(s.p.real("m") * np.linalg.norm(s.p.real("a_st"), axis=1))
    err = {"period": abs(period / T - 1), "period_ratio": period / T, "depth_period_factor": depth_factor,
           "energy": float(np.max(np.abs(a[:, 3] - a[0, 3])) / KE0),
           "net_force": float(a[:, 4].max() / max(force_scale, 1e-300)),
           "damping_ratio": beta / beta_lamb if beta_lamb > 0 else float("nan"),
           "damping": abs(beta / beta_lamb - 1) if beta_lamb > 0 else float("nan"), "decay_rate": beta,
           "dissipation_ratio": heat_rate / beta_lamb, "unexplained": abs(heat_rate - beta) / beta_lamb}
    if blew_up is not None:
        err = {k: float("nan") for k in err} | {"blew_up_at_periods": float(a[-1, 0] / T)}
    return err, s, mech, a, tm.s


def _pairwise_net_force_check(levels) -> Check:
    """The pairwise model's net capillary force at every level: its pair forces are equal and opposite."""
    return Check("max |sum m a_st| / sum m |a_st| (every level)", max(lv.errors["net_force"] for lv in levels), "<=",
                 1e-10, "equal and opposite pair forces: round-off")


@register("case", "T2", doc="Surface tension: Rayleigh's mode-2 oscillation of a melt drop (2D, (r, z), 3D), its "
                            "period, and the energy and momentum over the oscillation (T3)")
def case_t2(quick=False):
    out = []
    for model in MODELS:
        for label, dim, geometry, levels in _configs(model, quick):
            r = Result("T2", f"{model}/{label}", f"36NHTU melt drop, R = 4 um, mode 2 at 5 % of R, {label}, 3 periods, "
                       f"dissipation {T2_DISSIPATION[label]}",
                       "Rayleigh: omega^2 = n(n^2-1) sigma/(rho R^3) (2D), n(n-1)(n+2) sigma/(rho R^3) (sphere)")
            for n in levels:
                err, s, mech, rec, wall = oscillation(model, n, dim, geometry=geometry,
                                                      dissipation=T2_DISSIPATION[label])
                r.levels.append(Level(n, 2 * R_DROP / n, err, wall, s.p.n_real, s.stats.steps))
            fin = r.levels[-1].errors
            r.metrics.update({"period_ratio": [lv.errors["period_ratio"] for lv in r.levels],
                              "energy_error": [lv.errors["energy"] for lv in r.levels],
                              "net_force": [lv.errors["net_force"] for lv in r.levels],
                              "damping_ratio": [lv.errors["damping_ratio"] for lv in r.levels],
                              # what the force's depth alone predicts for the period (force_depth_period_factor)
                              "depth_period_factor": [lv.errors["depth_period_factor"] for lv in r.levels]})
            r.checks = [
                Check("|period / T_Rayleigh - 1| (finest)", fin["period"], "<=", 0.05, "the issue's bound"),
                Check("max |E - E0| / KE0 over 3 periods (finest)", fin["energy"], "<=", 0.05,
                      "kinetic + internal + surface energy (the integrated capillary work e_st); the dissipation's heat "
                      "stays in the internal energy, so what is left is the CSF's non-conservation and the integrator's "
                      "error; 5 % of the oscillation's energy"),
            ]
            r.metrics["dissipation_ratio"] = [lv.errors["dissipation_ratio"] for lv in r.levels]
            if dim == 3 or geometry == "axisymmetric":
                r.checks.append(Check("|damping rate / Lamb's - 1| (finest)", fin["damping"], "<=", 0.15,
                                      "the issue's bound: the melt's viscosity (Lamb's 5 nu / R^2, 0.25 per period) "
                                      "against it plus the scheme's own dissipation"))
            if model != "pairwise":
                r.checks.append(Check("|decay rate - booked heat's rate| / Lamb's (finest)", fin["unexplained"], "<=",
                                      0.2, "a mode decays at the rate its energy is dissipated; a slower decay is work "
                                      "done on it by a force that is not conservative (balanced_csf in (r, z): 0.4-1.0 "
                                      "Lamb rates when its curvature faded inside the surface, -0.04-0.13 now; 0.2 "
                                      "leaves room for the 3-half-cycle fit's scatter)"))
            if model == "pairwise":
                r.checks.append(_pairwise_net_force_check(r.levels))
            out.append(r)
    return out


#: T3's dissipation in every geometry: the weak Monaghan viscosity of T2 in (r, z) and 3D.  Over 10 periods
#: the low-dissipation Riemann solver lets the capillary noise run away in 2D too (balanced_csf at 20 per
#: diameter: 13 KE0 with the particle reading, 8.2 KE0 and a kinetic energy of 7 750 KE0 with the half-depth
#: reading, 2026-12-17), as it does within 3 periods in (r, z) and 3D: that is the solver's instability with
#: the capillary force, not the force's energy bookkeeping (docs/journal, "T3 with the half-depth reading")
T3_DISSIPATION = {"model": "monaghan", "alpha": 0.03, "beta": 0.06}
T3_PERIODS = 10.0


@register("case", "T3", doc="Surface tension: kinetic + internal + surface energy of an oscillating melt drop over "
                            "10 Rayleigh periods (2D, (r, z)), under a weak viscosity")
def case_t3(quick=False):
    out = []
    for model in MODELS:
        for label, dim, geometry, levels in _configs(model, True):        # 2D and (r, z): 3D's 10 periods, hours
            r = Result("T3", f"{model}/{label}", f"36NHTU melt drop, R = 4 um, mode 2 at 5 % of R, {label}, "
                       f"{T3_PERIODS:g} periods, dissipation {T3_DISSIPATION}",
                       "conservation: E = kinetic + internal + surface energy (the integrated capillary work) is "
                       "constant; the dissipation's heat stays in the internal energy")
            for n in (levels[:1] if quick else levels):
                err, s, mech, rec, wall = oscillation(model, n, dim, periods=T3_PERIODS, geometry=geometry,
                                                      dissipation=T3_DISSIPATION)
                err = dict(err, ke_end=float(rec[-1, 2] / rec[0, 2]))
                r.levels.append(Level(n, 2 * R_DROP / n, err, wall, s.p.n_real, s.stats.steps))
            r.metrics.update({"energy_error": [lv.errors["energy"] for lv in r.levels],
                              "ke_end_over_ke0": [lv.errors["ke_end"] for lv in r.levels],
                              "net_force": [lv.errors["net_force"] for lv in r.levels]})
            r.checks = [
                Check(f"max |E - E0| / KE0 over {T3_PERIODS:g} periods (every level)",
                      max(lv.errors["energy"] for lv in r.levels), "<=", 0.05,
                      "T2's bound over 3 periods, kept over 10: 5 % of the oscillation's energy (balanced_csf: "
                      "4.0e-5 in 2D at 20 per diameter; a force that pumps the mode, or a run-away, reads 1-10^4)"),
            ]
            if model == "pairwise":
                r.checks.append(_pairwise_net_force_check(r.levels))
            out.append(r)
    return out


# --------------------------------------------------------------------------------------------------
# T4: the Rayleigh-Plateau instability of a melt column, in (r, z)

def rayleigh_plateau_rate(x, sigma, rho, R=R_DROP):
    """Rayleigh's (1878) inviscid growth rate of an axisymmetric varicose disturbance of wavenumber k
    on a column of radius R, x = kR < 1 (docs/references.md §10d, 9.02 R; Eggers & Villermaux 2008, Rep. Prog. Phys. 71, 036601):
    gamma^2 = sigma / (rho R^3) x I1(x) / I0(x) (1 - x^2)."""
    from scipy.special import iv
    x = np.asarray(x, float)
    return np.sqrt(np.maximum(sigma / (rho * R ** 3) * x * iv(1, x) / iv(0, x) * (1 - x * x), 0.0))


def fastest_wavelength(sigma, rho, R=R_DROP):
    """(x*, lambda* / R) of the fastest-growing disturbance: x* = 0.6970, lambda* = 9.014 R."""
    from scipy.optimize import minimize_scalar
    xs = minimize_scalar(lambda x: -rayleigh_plateau_rate(x, sigma, rho, R), bounds=(0.1, 0.99),
                         method="bounded", options={"xatol": 1e-10}).x
    return float(xs), float(2 * np.pi / xs)


def melt_column(x, nR, eps=0.02, dissipation="riemann", inviscid=True, model="csf", options=None):
    """(solver, mechanics, melt, k) for one wavelength 2 pi R / x of a periodic (r, z) melt column of
    radius R = 4 um with nR particles across its radius, surface r = R (1 + eps cos kz), started in
    Rayleigh's growing mode: the pressure sigma / R + sigma (x^2 - 1) eps / R I0(kr) / I0(kR) cos kz
    (the Laplace pressure of the perturbed surface, continued inside as the potential flow's) and the
    velocity grad phi, phi ~ I0(kr) cos kz, with the surface moving at gamma eta (a start at rest mixes
    in the decaying mode and an acoustic ringing of 10 times the capillary pressure perturbation,
    measured).  The lattice: rings at (i + 1/2) dx s(z), s = 1 + eps cos kz, each particle the area
    dx s dz (uniform density).  ``inviscid``: the melt's viscosity set to 0, so the reference is
    Rayleigh's (the melt's Ohnesorge number mu / sqrt(rho sigma R) is 0.023, which lengthens the
    fastest wavelength by 2.4 % in Weber's (1931) long-wave form x* = 1 / sqrt(2 + sqrt(18) Oh))."""
    from scipy.special import iv
    from sphv.geometry import Axisymmetric
    melt, _ = seed_material()
    if inviscid:
        melt = melt.with_values(viscosity=0.0)
    sig, rho0 = melt.surface_tension, melt.density
    R = R_DROP
    k = x / R
    L = 2 * np.pi / k
    dx = R / nR
    nz = int(round(L / dx))
    dz = L / nz
    rr, zz = np.meshgrid((np.arange(nR) + 0.5) * dx, (np.arange(nz) + 0.5) * dz, indexing="ij")
    rr, zz = rr.ravel(), zz.ravel()
    s = 1 + eps * np.cos(k * zz)
    pos = np.c_[rr * s, zz]
    dom = Domain.box((0.0, 0.0), (0.0, L), (False, True))
    geom = Axisymmetric(dom)
    p = make_particles(pos, geom.ring_volume(pos, dx * s * dz), [melt], 0, 1380.0, 2)
    K = rho0 * C_STANDIN ** 2
    gam = float(rayleigh_plateau_rate(x, sig, rho0))
    P = sig / R + sig * (x * x - 1) * eps / R * iv(0, k * pos[:, 0]) / iv(0, x) * np.cos(k * pos[:, 1])
    p["rho"] = p.rho * (1 + P / K)
    A = gam * eps * R / (k * iv(1, x))             # phi = A I0(kr) cos kz: v_r(R) = gamma eta
    v = np.zeros((p.n, 3))
    v[:, 0] = A * k * iv(1, k * pos[:, 0]) * np.cos(k * pos[:, 1])
    v[:, 1] = -A * k * iv(0, k * pos[:, 0]) * np.sin(k * pos[:, 1])
    p["v"] = v
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    mech = REGISTRY.get("mechanics", "seed")(
        kern, h, 2, dom, [melt], strength=False,
        eos_model=REGISTRY.plugin("eos", "linear").obj(bulk_modulus=K),
        dissipation=REGISTRY.from_spec("dissipation", dissipation),
        surface_tension=REGISTRY.plugin("surface_tension", model).obj(**(options or {})))
    return Solver(p, [mech], kernel=kern, h=h, integrator="heun", geometry=geom, domain=dom), mech, melt, k


def column_growth(x, nR, eps=0.02, growth_times=2.0, dissipation="riemann", model="csf", options=None):
    """T4 at one wavenumber and level: (growth rate / Rayleigh's, solver, record (t, eta / R), wall s).
    eta = sum m r^2 cos kz / (M R), the amplitude of the surface's cos kz (exact to first order in eta
    for an incompressible column: sum m r^2 cos kz = rho pi R^3 eta L); the rate is the least-squares
    slope of log eta over gamma t in [0.5, growth_times] (the start's first half e-folding left out)."""
    s, mech, melt, k = melt_column(x, nR, eps, dissipation, model=model, options=options)
    gam = float(rayleigh_plateau_rate(x, melt.surface_tension, melt.density))
    M = float(s.p.real("m").sum())
    rec = []

    def record(sv):
        xx, m = sv.p.real("x"), sv.p.real("m")
        rec.append((sv.stats.t, float(np.sum(m * xx[:, 0] ** 2 * np.cos(k * xx[:, 1]))) / (M * R_DROP * R_DROP)))
    with Timer() as tm:
        record(s)
        try:
            s.run(growth_times / gam, callback=record)
        except SimulationError:
            return float("nan"), s, np.array(rec), tm.s
    a = np.array(rec)
    w = (a[:, 0] * gam >= 0.5) & (a[:, 1] > 0)
    rate = np.polyfit(a[w, 0], np.log(a[w, 1]), 1)[0]
    return float(rate / gam), s, a, tm.s


#: T4's wavenumbers kR (bracketing Rayleigh's fastest, 0.697) and levels (particles across the radius)
T4_X = (0.5, 0.6, 0.7, 0.8, 0.9)
T4_LEVELS_QUICK, T4_LEVELS_FULL = (6,), (6, 8, 10)


def parabola_peak(x, y) -> float:
    """The fastest-growing wavenumber: the vertex of the parabola through the largest measured rate
    and its two neighbours (on Rayleigh's own rates at T4_X it gives 9.10 R for 9.01 R, +0.9 %; a
    least-squares parabola through all five, 9.32 R).  nan when the maximum is at an end."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    i = int(np.nanargmax(y))
    if i == 0 or i == len(x) - 1:
        return float("nan")
    a, b, _ = np.polyfit(x[i - 1:i + 2], y[i - 1:i + 2], 2)
    return float(-b / (2 * a)) if a < 0 else float("nan")


@register("case", "T4", doc="Surface tension: the Rayleigh-Plateau instability of a melt column in (r, z), its growth "
                            "rates and fastest-growing wavelength against Rayleigh's dispersion relation")
def case_t4(quick=False):
    melt, _ = seed_material()
    sig, rho0 = melt.surface_tension, melt.density
    return [_t4_model(model, quick, sig, rho0) for model in T4_MODELS]


#: the models T4 runs (the pairwise model refuses (r, z))
T4_MODELS = ("csf", "balanced_csf")


def _t4_model(model, quick, sig, rho):
    xs_th, lam_th = fastest_wavelength(sig, rho)
    r = Result("T4", f"{model}/rz", "periodic 36NHTU melt column, R = 4 um, one wavelength 2 pi R / x for x = kR in "
               f"{T4_X}, started in the growing mode at 2 % of R, inviscid, Riemann solver, 1.5 e-foldings",
               "Rayleigh 1878: gamma^2 = sigma/(rho R^3) x I1(x)/I0(x) (1 - x^2); fastest at x = 0.697, "
               "lambda = 9.02 R")
    for nR in (T4_LEVELS_QUICK if quick else T4_LEVELS_FULL):
        ratios, walls, parts, steps = [], 0.0, 0, 0
        for x in T4_X:
            ratio, s, _, wall = column_growth(x, nR, growth_times=1.5, model=model)
            ratios.append(ratio)
            walls, parts, steps = walls + wall, max(parts, s.p.n_real), steps + s.stats.steps
        rates = np.array(ratios) * rayleigh_plateau_rate(np.array(T4_X), sig, rho)
        xs = parabola_peak(np.array(T4_X), rates)
        lam = 2 * np.pi / xs
        err = {"lambda": abs(lam / lam_th - 1), "lambda_over_R": lam,
               **{f"rate_ratio_x{x}": q for x, q in zip(T4_X, ratios)},
               "rate": abs(ratios[T4_X.index(0.7)] - 1)}
        r.levels.append(Level(2 * nR, R_DROP / nR, err, walls, parts, steps))
    fin = r.levels[-1].errors
    r.metrics.update({"theory_fastest_x": xs_th, "theory_fastest_lambda_over_R": lam_th,
                      "lambda_over_R": [lv.errors["lambda_over_R"] for lv in r.levels],
                      "rate_ratio_x0.7": [lv.errors["rate_ratio_x0.7"] for lv in r.levels]})
    r.checks = [
        Check("|lambda_fastest / lambda_Rayleigh - 1| (finest)", fin["lambda"], "<=", 0.10, "the issue's bound"),
        Check("|gamma / gamma_Rayleigh - 1| at x = 0.7 (finest)", fin["rate"], "<=", 0.10,
              "the growth itself, not only where its maximum lies: 10 %, the wavelength's bound"),
    ]
    return r
