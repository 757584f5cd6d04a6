"""Surface tension (sphv.surface_tension): the pairwise cohesion conserves linear and angular momentum
to round-off and derives from its potential (hypothesis, random clouds in 1D/2D/3D, both shapes);
its calibration's lattice sum tends to the continuum integral; the CSF delta calibration integrates
to one across a flat surface; the CSF curvature of a disc and a sphere of concentric shells; the
balanced CSF's pressure defect is the mechanics' own operator on a uniform pressure (hypothesis, 2D,
(r, z), 3D) and holds an (r, z) drop still under the Riemann solver; T2's Lamb damping reference
against the dissipation integral; the models refuse what they cannot do (exit-2 errors)."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.errors import InputError
from sphv.kernels import KERNELS
from sphv.neighbours import build
from sphv.surface_tension.pairwise import (BALANCED, COSINE, balanced_constant, cohesion_potential, cohesion_sweep,
                                           continuum_constant, lattice_constant, unit_potential)


def _cloud(seed, n, dim):
    rng = np.random.default_rng(seed)
    dx = 1e-6
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(0, dx * n ** (1 / dim), (n, dim))
    V0 = rng.uniform(0.8, 1.2, n) * dx ** dim
    m = 7000.0 * V0
    s = np.where(rng.random(n) < 0.7, rng.uniform(0.5, 2.0, n), 0.0)     # some solid (0) particles
    return x, m, V0, s, dx


def _forces(x, m, V0, s, dx, dim, shape, kernel="quintic"):
    k = KERNELS[kernel]
    h = dx
    R = k.support * h
    nl = build(x, R)
    n = len(m)
    a, vir, u = np.zeros((n, 3)), np.zeros(n), np.zeros(n)
    norm = k.norm(dim, h)
    ca = 0.97 if shape == BALANCED else 0.0
    box = (0.0,) * dim
    cohesion_sweep(box, x, m, V0, s, n, nl.off, nl.nbr, shape, k.kid, R, h, norm, ca, a, vir)
    cohesion_potential(box, x, V0, s, n, nl.off, nl.nbr, shape, k.kid, R, h, norm, ca, u)
    return a, u.sum()


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 150), dim=st.sampled_from([1, 2, 3]),
       shape=st.sampled_from([COSINE, BALANCED]))
def test_cohesion_conserves_momentum_and_angular_momentum(seed, n, dim, shape):
    x, m, V0, s, dx = _cloud(seed, n, dim)
    a, _ = _forces(x, m, V0, s, dx, dim, shape)
    f = m[:, None] * a
    scale = np.abs(f).sum() + 1e-300
    assert np.abs(f.sum(0)).max() <= 1e-12 * scale
    torque = np.cross(x, f).sum(0)                    # central pair forces: no torque
    assert np.abs(torque).max() <= 1e-12 * scale * np.abs(x).max()


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(2, 60), dim=st.sampled_from([2, 3]),
       shape=st.sampled_from([COSINE, BALANCED]))
def test_cohesion_is_minus_the_gradient_of_its_potential(seed, n, dim, shape):
    """m a = -dU/dx (central differences, relative step 1e-6 of dx: the force is conservative, so
    kinetic + potential is what the integrator keeps)."""
    x, m, V0, s, dx = _cloud(seed, n, dim)
    a, _ = _forces(x, m, V0, s, dx, dim, shape)
    rng = np.random.default_rng(seed)
    i, c = int(rng.integers(n)), int(rng.integers(dim))
    eps = 1e-6 * dx
    xp, xm = x.copy(), x.copy()
    xp[i, c] += eps
    xm[i, c] -= eps
    _, up = _forces(xp, m, V0, s, dx, dim, shape)
    _, um = _forces(xm, m, V0, s, dx, dim, shape)
    grad = (up - um) / (2 * eps)
    ref = np.abs(m[i] * a[i]).max() + abs(grad) + 1e-300
    # the central difference's error is O(eps^2 U''') plus round-off U / eps ~ 1e-10 of the force scale
    assert abs(m[i] * a[i, c] + grad) <= 1e-5 * ref


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("shape", [COSINE, BALANCED])
def test_lattice_calibration_tends_to_the_continuum(dim, shape):
    """G on the lattice at h/dx = 1, 2, 4 approaches its continuum integral (the lattice sum is a
    quadrature of it): the relative gap shrinks by at least 2 per doubling beyond the first."""
    k = KERNELS["quintic"]
    h = 1e-6
    gaps = []
    for ratio in (1, 2, 4):
        dx = h / ratio
        a = balanced_constant(k, dim, h, dx) if shape == BALANCED else 0.0
        psi = unit_potential(shape, k, dim, h, a)
        gaps.append(abs(lattice_constant(psi, dim, k.support * h, dx) / continuum_constant(psi, dim, k.support * h) - 1))
    assert gaps[2] <= 0.5 * gaps[1] + 1e-9 and gaps[2] <= 0.05, gaps


def test_csf_delta_calibration_is_a_sum_across_the_layer():
    """S (the sampled delta function's integral across a flat lattice surface) is below one (the
    particles see only the inside of the concentration's fall) and the same at any dx for a fixed
    h / dx (it is dimensionless)."""
    from sphv.surface_tension.csf import delta_calibration
    k = KERNELS["quintic"]
    s1 = delta_calibration(k, 2, 1e-6, 1e-6)
    s2 = delta_calibration(k, 2, 3e-7, 3e-7)
    assert 0.3 < s1 < 0.8 and abs(s1 - s2) <= 1e-9 * s1
    # every layer's sum: near the continuum's 1/2 (the concentration falls from 1 to 0 across the
    # kernel, half of it inside the body), within the lattice sum's error at h = dx
    assert abs(s1 - 0.5) <= 0.03, s1


def _csf_force_ratio(dim, ppd):
    """The inward capillary force summed over a drop of concentric shells, over sigma kappa A (the
    Laplace pressure times the area: what it must be for the pressure jump to come out right)."""
    from sphv.mechanics.solid import Mechanics
    from sphv.neighbours import Domain
    from sphv.particles import make_particles
    from sphv.registry import REGISTRY
    from sphv.solver import Solver
    from verification.cases.common import seed_material
    from verification.cases.surface_tension import shells
    steel, _ = seed_material()
    R, dx = 4e-6, 8e-6 / ppd
    x, vol = shells(R, dx, dim)
    p = make_particles(x, vol, [steel], 0, 1380.0, dim)
    p["v"] = np.zeros((p.n, 3))
    k = KERNELS["quintic"]
    mech = Mechanics(k, dx, dim, Domain.open(), [steel], strength=False,
                     surface_tension=REGISTRY.plugin("surface_tension", "csf").obj())
    s = Solver(p, [mech], kernel=k, h=dx, integrator="euler")
    s.evaluate(s.p)
    xr = s.p.real("x")[:, :dim]
    r = np.linalg.norm(xr, axis=1)
    F = -np.sum(s.p.real("m") * np.sum(s.p.real("a_st")[:, :dim] * xr / r[:, None], axis=1))
    area = 2 * np.pi * R if dim == 2 else 4 * np.pi * R * R
    return F / (steel.surface_tension * (dim - 1) / R * area)


def test_csf_capillary_force_of_a_disc_converges_to_laplace():
    # measured 1.030, 1.016, 1.0065 at 20, 40, 80 per diameter: first order in dx / R
    err = [abs(_csf_force_ratio(2, n) - 1) for n in (20, 40, 80)]
    assert err[0] <= 0.05 and err[2] <= 0.5 * err[0], err


def test_pairwise_refuses_an_axisymmetric_scene():
    from sphv.geometry import Axisymmetric
    from sphv.mechanics.solid import Mechanics
    from sphv.neighbours import Domain
    from sphv.particles import lattice, make_particles
    from sphv.registry import REGISTRY
    from sphv.solver import Solver
    from verification.cases.common import seed_material
    steel, _ = seed_material()
    dx = 1e-6
    x = lattice([0.0, 0.0], [4e-6, 4e-6], dx)
    geom = Axisymmetric()
    p = make_particles(x, geom.ring_volume(x, dx * dx), [steel], 0, 1380.0, 2)
    p["v"] = np.zeros((p.n, 3))
    k = KERNELS["quintic"]
    mech = Mechanics(k, dx, 2, Domain.open(), [steel], strength=False,
                     surface_tension=REGISTRY.plugin("surface_tension", "pairwise").obj())
    with pytest.raises(InputError, match="pairwise surface tension does not support the axisymmetric"):
        Solver(p, [mech], kernel=k, h=dx, geometry=geom)


@pytest.mark.slow          # T1 and T2 at 20 per diameter: half an hour of one core on a slow night (2026-12-17); the full verification set runs them too
def test_csf_static_drop_and_rayleigh_period_at_20_per_diameter():
    """T1 and T2 (verification/cases/surface_tension.py) at their coarsest 2D level, with their checks:
    the Laplace pressure within 5 % (measured 3.3 %) and a parasitic capillary number below 1e-3
    (measured 1e-5); the
    Rayleigh period within 5 % (measured -3.9 %) and the energy within 5 % of the oscillation's over
    3 periods (measured 0.22 %)."""
    from verification.cases.surface_tension import laplace, oscillation
    err, _, _ = laplace("csf", 20, 2)
    assert err["pressure"] <= 0.05 and err["capillary_number"] <= 1e-3, err
    err, *_ = oscillation("csf", 20, 2)
    assert err["period"] <= 0.05 and err["energy"] <= 0.05, err


def test_lamb_damping_reference_against_the_dissipation_integral():
    """T2's damping reference (verification/cases/surface_tension.py): the amplitude decay rate of a
    potential-flow mode is the mean viscous dissipation 2 mu e:e over four times its kinetic energy.
    Here both are integrated numerically over the disc / ball (independently of the closed forms):
    phi = r^n cos(n theta) in 2D (2 n (n - 1) nu / R^2) and r^n P_n(cos theta) in 3D (Lamb's
    (n - 1)(2n + 1) nu / R^2) for n = 2, 3."""
    from scipy.special import eval_legendre
    from verification.cases.surface_tension import lamb_damping
    mu = rho = R = 1.0
    for n in (2, 3):
        for dim in (2, 3):
            # the strain rate of u = grad phi is the Hessian of phi: finite differences on a polar / meridional grid
            r = (np.arange(400) + 0.5) / 400 * R
            th = (np.arange(400) + 0.5) / 400 * (2 * np.pi if dim == 2 else np.pi)
            rr, tt = np.meshgrid(r, th, indexing="ij")
            if dim == 2:
                X, Y = rr * np.cos(tt), rr * np.sin(tt)
                phi = lambda a, b: np.real((a + 1j * b) ** n)
                d = 1e-4
                hxx = (phi(X + d, Y) - 2 * phi(X, Y) + phi(X - d, Y)) / d ** 2
                hyy = (phi(X, Y + d) - 2 * phi(X, Y) + phi(X, Y - d)) / d ** 2
                hxy = (phi(X + d, Y + d) - phi(X + d, Y - d) - phi(X - d, Y + d) + phi(X - d, Y - d)) / (4 * d * d)
                ee = hxx ** 2 + hyy ** 2 + 2 * hxy ** 2
                dA = rr * (R / 400) * (2 * np.pi / 400)
                diss = np.sum(2 * mu * ee * dA)
                ke = 0.5 * rho * np.sum((n * rr ** (n - 1)) ** 2 * dA)       # |grad phi| = n r^(n-1)
            else:
                Z, S = rr * np.cos(tt), rr * np.sin(tt)
                phi = lambda s_, z_: np.hypot(s_, z_) ** n * eval_legendre(n, z_ / np.hypot(s_, z_))
                d = 1e-4
                hss = (phi(S + d, Z) - 2 * phi(S, Z) + phi(S - d, Z)) / d ** 2
                hzz = (phi(S, Z + d) - 2 * phi(S, Z) + phi(S, Z - d)) / d ** 2
                hsz = (phi(S + d, Z + d) - phi(S + d, Z - d) - phi(S - d, Z + d) + phi(S - d, Z - d)) / (4 * d * d)
                hpp = (phi(S + d, Z) - phi(S - d, Z)) / (2 * d) / S               # the azimuthal strain u_s / s
                ee = hss ** 2 + hzz ** 2 + 2 * hsz ** 2 + hpp ** 2
                dV = 2 * np.pi * S * rr * (R / 400) * (np.pi / 400)
                diss = np.sum(2 * mu * ee * dV)
                us = (phi(S + d, Z) - phi(S - d, Z)) / (2 * d)
                uz = (phi(S, Z + d) - phi(S, Z - d)) / (2 * d)
                ke = 0.5 * rho * np.sum((us ** 2 + uz ** 2) * dV)
            # amplitude decay = (mean dissipation) / (2 E) = (diss / 2) / (2 * ke); 1e-3: the midpoint rule on
            # 400 x 400 cells and second differences at 1e-4 are good to 1e-5
            assert diss / (4 * ke) == pytest.approx(lamb_damping(n, dim, mu / rho, R), rel=1e-3), (n, dim)


def test_decay_rate_of_a_damped_oscillation():
    """T2's estimator: the decay rate of a sampled damped cosine from its half-cycle extremes."""
    from verification.cases.surface_tension import decay_rate
    t = np.linspace(0, 3.2, 4001)
    q = np.exp(-0.3 * t) * np.sin(2 * np.pi * t)
    z = np.flatnonzero(np.sign(q[:-1]) != np.sign(q[1:]))
    assert decay_rate(t, q, z) == pytest.approx(0.3, rel=1e-3)
    assert np.isnan(decay_rate(t[:700], q[:700], z[:1]))


def test_rayleigh_plateau_reference_matches_the_published_numbers():
    """T4's reference (verification/cases/surface_tension.py) against Rayleigh's (1878) published
    figures (Eggers & Villermaux 2008, Rep. Prog. Phys. 71, 036601, sec. III.A): the fastest-growing
    disturbance at kR = 0.697, lambda = 9.01 R, growing at 0.3433 sqrt(sigma / (rho R^3)); and the
    long-wave limit sigma x^2 (1 - x^2) / (2 rho R^3), which I1(x) / I0(x) -> x / 2 gives."""
    from verification.cases.surface_tension import fastest_wavelength, rayleigh_plateau_rate
    x, lam = fastest_wavelength(1.0, 1.0, 1.0)
    assert x == pytest.approx(0.697, abs=5e-4) and lam == pytest.approx(9.01, abs=5e-3)
    assert rayleigh_plateau_rate(x, 1.0, 1.0, 1.0) == pytest.approx(0.3433, abs=5e-5)
    small = 1e-3
    assert rayleigh_plateau_rate(small, 1.0, 1.0, 1.0) ** 2 == pytest.approx(small ** 2 * (1 - small ** 2) / 2, rel=1e-6)
    assert rayleigh_plateau_rate(1.2, 1.0, 1.0, 1.0) == 0.0          # shorter than the circumference: stable


@pytest.mark.slow          # T4's coarsest level: 18 minutes of one core on a slow night (2026-12-17); the full verification set runs it too
def test_csf_melt_column_grows_at_rayleighs_rate_in_rz():
    """T4 at its coarsest level (6 across the radius, kR = 0.7, one e-folding): the (r, z) CSF column
    grows at Rayleigh's rate within the issue's 10 %.  Without the azimuthal curvature -n_r / r the
    column is stable (no growth); with the delta function of the outer layer alone (before
    delta_share_sweep) it grew at 0.75 of Rayleigh's rate."""
    from verification.cases.surface_tension import column_growth
    ratio, s, rec, _ = column_growth(0.7, 6, growth_times=1.0)
    assert abs(ratio - 1) <= 0.10, ratio
    assert np.all(np.isfinite(rec))


def _stretched_disc_force_ratio(rings, ppd=20):
    """The CSF's summed inward force over sigma kappa A on a 2D disc of R = 4 um whose rings are
    R / rings apart, with the points on each ring D / ppd apart: a lattice stretched (rings < ppd / 2)
    or squeezed normal to its surface."""
    from sphv.mechanics.solid import Mechanics
    from sphv.neighbours import Domain
    from sphv.particles import make_particles
    from sphv.registry import REGISTRY
    from sphv.solver import Solver
    from verification.cases.common import seed_material
    steel, _ = seed_material()
    R = 4e-6
    dx, dr = 2 * R / ppd, R / rings
    pts, vol = [], []
    for i in range(rings):
        r = (i + 0.5) * dr
        n = max(1, int(round(2 * np.pi * r / dx)))
        th = (np.arange(n) + 0.5 * (i % 2)) * 2 * np.pi / n
        pts.append(np.c_[r * np.cos(th), r * np.sin(th)])
        vol.append(np.full(n, np.pi * ((i + 1) ** 2 - i ** 2) * dr ** 2 / n))
    p = make_particles(np.concatenate(pts), np.concatenate(vol), [steel], 0, 1380.0, 2)
    p["v"] = np.zeros((p.n, 3))
    k = KERNELS["quintic"]
    mech = Mechanics(k, dx, 2, Domain.open(), [steel], strength=False,
                     surface_tension=REGISTRY.plugin("surface_tension", "csf").obj())
    s = Solver(p, [mech], kernel=k, h=dx, integrator="euler")
    s.evaluate(s.p)
    xr = s.p.real("x")[:, :2]
    r = np.linalg.norm(xr, axis=1)
    outer = r > R / 2          # the surface's force (a stretched disc's centre rings carry a spurious normal)
    F = -np.sum((s.p.real("m") * np.sum(s.p.real("a_st")[:, :2] * xr / r[:, None], axis=1))[outer])
    return F / (steel.surface_tension * 2 * np.pi)


def test_csf_force_does_not_depend_on_the_spacing_normal_to_the_surface():
    """The capillary force is sigma kappa per unit area of surface whatever the particles' spacing
    across it: a disc's summed force may differ from sigma kappa A by its discretisation error (3.0 %
    at 20 per diameter on an unstretched disc, first order in dx / R: 1.6 % at 40), which a stretch
    of the normal spacing by -17 / +25 % moves by about that fraction of itself (under 1 %); the bound,
    3 % between the largest and the smallest, leaves a margin of three over that.  On a deforming
    surface the layers' spacing changes with the flow (by eps on T4's column at amplitude eps R), and
    a spacing-dependent force adds a spurious restoring pressure of the order of the physics'.
    Measured: 1.019 / 1.027 / 1.038 at 0.83 / 1.00 / 1.25 x the tangential spacing (20 per diameter);
    before the delta function was shared out from every layer (sphv.surface_tension.csf,
    delta_share_sweep) 0.965 / 1.030 / 1.060, which slowed T4's Rayleigh-Plateau growth to 0.75 of
    Rayleigh's."""
    ratios = [_stretched_disc_force_ratio(n) for n in (8, 10, 12)]     # radial spacing 1.25 / 1.0 / 0.83 x
    assert max(ratios) / min(ratios) - 1 <= 0.03, ratios


def _jittered_drop(geometry, dim, ppd, seed, jitter=0.2):
    """A settled-free drop of the seed's melt with a uniform pressure (its Laplace pressure), every
    particle moved by up to ``jitter`` dx at random, evaluated once without dissipation or tension."""
    from verification.cases.surface_tension import R_DROP, capillary_drop
    s, mech, melt = capillary_drop("none", ppd, dim, laplace_start=True, dissipation="none", geometry=geometry)
    rng = np.random.default_rng(seed)
    dx = 2 * R_DROP / ppd
    nr = s.p.n_real
    s.p.x[:nr, :dim] += rng.uniform(-jitter, jitter, (nr, dim)) * dx
    if geometry == "axisymmetric":
        s.p.x[:nr, 0] = np.abs(s.p.x[:nr, 0])
    s.run(1e-30)
    return s, mech


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 2 ** 31), case=st.sampled_from([("cartesian", 2, 16), ("axisymmetric", 2, 16),
                                                           ("cartesian", 3, 8)]))
def test_pressure_defect_is_the_momentum_operator_on_a_uniform_pressure(seed, case):
    """Mechanics.pressure_defect (the balanced CSF's delta function) is what a uniform pressure does to
    each particle under the mechanics' own operator, on a jittered drop in 2D, (r, z) and 3D, to
    round-off; in Cartesian scenes its mass-weighted sum vanishes to round-off (the pair antisymmetry:
    a constant curvature's balanced capillary force has no net force)."""
    geometry, dim, ppd = case
    s, mech = _jittered_drop(geometry, dim, ppd, seed)
    p = s.p
    D = mech.pressure_defect(p, s.nl)
    a, P = p.real("dvdt"), p.real("P")
    assert np.ptp(P) <= 1e-9 * P.max()
    assert np.abs(a - P[:, None] * D).max() <= 1e-12 * np.abs(a).max()
    if geometry == "cartesian":
        m = p.real("m")
        assert np.abs((m[:, None] * D).sum(0)).max() <= 1e-12 * np.sum(m * np.linalg.norm(D, axis=1))


def test_balanced_csf_keeps_an_rz_drop_quiet_under_the_riemann_solver():
    """The (r, z) drop of T1 released at rest with its Laplace pressure, under the low-dissipation
    Riemann solver, for 0.3 of its mode-2 period (20 per diameter): with the balanced CSF the
    fastest particle stays below 0.05 of the capillary speed sqrt(sigma / (rho R)) (measured 0.017).
    The reliable-layer CSF (csf) runs away there (15 m/s, twice the capillary speed, by 0.3 periods;
    docs/journal, T2)."""
    from verification.cases.surface_tension import R_DROP, capillary_drop, rayleigh_omega
    s, mech, melt = capillary_drop("balanced_csf", 20, 2, laplace_start=True, dissipation="riemann",
                                   geometry="axisymmetric")
    T = 2 * np.pi / rayleigh_omega(2, 3, melt.surface_tension, melt.density)
    s.run(0.3 * T)
    u_cap = np.sqrt(melt.surface_tension / (melt.density * R_DROP))
    assert np.linalg.norm(s.p.real("v"), axis=1).max() / u_cap <= 0.05


@pytest.mark.slow          # 1.3 periods at 20 per diameter: 17 minutes of one core on a slow night (2026-12-17); the default suite keeps the shorter Riemann-solver guard of the same drop
def test_balanced_csf_keeps_a_static_rz_drop_at_rest_under_a_weak_viscosity():
    """The general check behind T2's damping: a drop at rest, with its Laplace pressure, must stay at rest
    when the dissipation is weak (Monaghan alpha = 0.01, the melt's viscosity; (r, z), 20 per diameter,
    1.5 us ~ 1.3 periods): its fastest particle below 5e-3 of the capillary speed.  Measured 5.8e-4 with
    the carried curvature; 3.0e-2 (and growing) when the curvature faded to zero a few spacings inside the
    surface: the force then did steady work on a parasitic circulation there, which read as a mode-2
    anti-damping of ~0.8 Lamb rates (docs/journal, T2)."""
    from verification.cases.surface_tension import R_DROP, capillary_drop
    s, mech, melt = capillary_drop("balanced_csf", 20, 2, laplace_start=True, geometry="axisymmetric",
                                   dissipation={"model": "monaghan", "alpha": 0.01, "beta": 0.02})
    s.run(1.5e-6)
    u_cap = np.sqrt(melt.surface_tension / (melt.density * R_DROP))
    assert np.linalg.norm(s.p.real("v"), axis=1).max() / u_cap <= 5e-3


@pytest.mark.parametrize("geometry", ["cartesian", "axisymmetric"])
def test_carried_curvature_is_uniform_inside_a_drop_and_zero_off_the_melt(geometry):
    """The balanced CSF's carried curvature on a fresh static drop of shells (20 per diameter): a weighted
    mean, with positive weights, of the reliable particles' curvature and of its melt neighbours' carried
    values, so every particle's lies within the reliable particles' range (to round-off), and inside the
    body, where it is a Shepard mean, it is smoother than on the surface: deeper than four spacings it
    departs from the reliable mean by at most a quarter of the reliable particles' own largest departure
    (measured 0.05 in 2D, where that is 1.3e-3; the centre 7e-8).  A particle marked solid carries none (and feels no force)."""
    from verification.cases.surface_tension import R_DROP, capillary_drop
    s, mech, melt = capillary_drop("balanced_csf", 20, 2, laplace_start=True, geometry=geometry,
                                   dissipation={"model": "monaghan", "alpha": 0.01, "beta": 0.02})
    s.run(1e-30)
    k, kb = s.p.real("kappa"), s.p.real("st_kbar")
    rel = k[k != 0]
    assert rel.min() * (1 - 1e-12) <= kb.min() and kb.max() <= rel.max() * (1 + 1e-12)
    x = s.p.x[:s.p.n_real, :2]
    c = np.average(x, axis=0, weights=s.p.real("m"))
    if geometry == "axisymmetric":
        c[0] = 0.0
    inner = np.linalg.norm(x - c, axis=1) < R_DROP - 4 * 2 * R_DROP / 20
    spread = np.abs(rel / rel.mean() - 1).max()
    assert np.abs(kb[inner] / rel.mean() - 1).max() <= 0.25 * spread
    st_model = mech.surface_tension
    liquid = np.ones(s.p.n, np.int8)
    deep = np.argmin(np.linalg.norm(x - c, axis=1))
    liquid[deep] = 0
    s.p["st_kbar"][:] = 0.0
    st_model.apply(s.p, s.nl, mech, liquid)
    assert s.p["st_kbar"][deep] == 0.0 and s.p["a_st"][deep].tolist() == [0.0, 0.0, 0.0]


def _mean_curvature_ratio(geometry, ppd, where):
    """The mean curvature that the reliable particles of a static drop of shells carry, over the sphere's
    (r, z) or the circle's (2D) exact 2 / R or 1 / R."""
    from verification.cases.surface_tension import R_DROP, capillary_drop
    s, mech, melt = capillary_drop("balanced_csf", ppd, 2, dissipation="none", geometry=geometry,
                                   options={"curvature_at": where})
    s.run(1e-30)
    k = s.p.real("kappa")
    return float(np.mean(k[k != 0]) / ((2 if geometry == "axisymmetric" else 1) / R_DROP))


@pytest.mark.parametrize("geometry", ["cartesian", "axisymmetric"])
def test_curvature_at_the_surface_converges_at_second_order(geometry):
    """Morris's curvature is that of the level set through the reliable particle, a depth d ~ dx / 2 inside
    the surface: k / (1 - k d), first order in dx / R (measured +5.4 / +2.6 % at 20 / 40 per diameter, 2D;
    +5.3 / +2.6 % in (r, z)).  ``curvature_at: surface`` reads it on the surface, k / (1 + k d) with the
    depth from the concentration (sphv.surface_tension.csf.flat_surface_depth_scale): measured +0.48 /
    +0.12 % (2D), +0.40 / +0.09 % ((r, z)), second order.  Bounds: under 1 % at 20 per diameter, and
    the error at 40 below a third of that at 20 (order above 1.58); the particle form's above 4 % at 20."""
    e20 = abs(_mean_curvature_ratio(geometry, 20, "surface") - 1)
    e40 = abs(_mean_curvature_ratio(geometry, 40, "surface") - 1)
    assert e20 <= 0.01 and e40 <= e20 / 3, (e20, e40)
    assert _mean_curvature_ratio(geometry, 20, "particle") - 1 >= 0.04


@pytest.mark.parametrize("geometry", ["cartesian", "axisymmetric"])
def test_curvature_at_half_the_force_depth_is_first_order_at_that_depth(geometry):
    """``curvature_at: half_force_depth`` reads the curvature on the level set d_t = d_F / 2 below the surface
    (d_F the pressure defect's force-weighted depth on a flat surface of the lattice, 0.575 dx for the
    quintic at h = dx in 2D), whose curvature is 1 / (R - d_t) per principal curvature: the mean curvature's
    ratio to the exact one is 1 + d_t / R to first order, plus the surface reading's second-order remainder
    (+0.48 / +0.21 / +0.12 % at 20 / 30 / 40 per diameter, 2D).  Measured 2D: +3.47 / +2.17 / +1.58 %
    (predicted +2.88 / +1.92 / +1.44 % at first order); (r, z) +3.38 / +2.13 / +1.55 %.  Bounds: within
    1 % of 1 + d_t / R at every level (the remainder), its observed order over 20 / 30 / 40 between 0.8 and
    1.3 (first order), and between the surface reading and the particle reading's."""
    from sphv.kernels import KERNELS
    from sphv.surface_tension.balanced import BalancedCSF
    from verification.cases.surface_tension import R_DROP
    d_t = 0.5 * BalancedCSF().flat_force_depth(KERNELS["quintic"], 2, 1.0, 1.0)    # in units of dx (h = dx)
    assert d_t == pytest.approx(0.2875, abs=1e-3)
    lv = np.array([20, 30, 40])
    e = []
    for n in lv:
        dx = 2 * R_DROP / n
        ratio = _mean_curvature_ratio(geometry, n, "half_force_depth")
        assert abs(ratio - (1 + d_t * dx / R_DROP)) <= 0.01, (n, ratio)
        e.append(ratio - 1)
    e = np.array(e)
    orders = np.log(e[:-1] / e[1:]) / np.log(lv[1:] / lv[:-1])
    assert np.all((0.8 < orders) & (orders < 1.3)), (e, orders)
    assert _mean_curvature_ratio(geometry, 20, "surface") < 1 + e[0] < _mean_curvature_ratio(geometry, 20, "particle")


def _holed_rz_drop(seed):
    """T1's (r, z) drop (16 per diameter, the surface reading), every particle jittered by up to 0.3 dx
    and a random blob of them (radius 1-3 dx, centred anywhere in the drop, the axis included) taken out
    to well outside it: the holes, thin walls and axis-facing surfaces that an impact makes, on which a
    particle's depth estimate (C - 1/2) / |grad C| can say anything.  Evaluated once."""
    from verification.cases.surface_tension import R_DROP, capillary_drop
    s, mech, melt = capillary_drop("balanced_csf", 16, 2, laplace_start=True, dissipation="none",
                                   geometry="axisymmetric", options={"curvature_at": "surface"})
    rng = np.random.default_rng(seed)
    dx = 2 * R_DROP / 16
    nr = s.p.n_real
    x = s.p.x[:nr]
    x[:, :2] += rng.uniform(-0.3, 0.3, (nr, 2)) * dx
    x[:, 0] = np.abs(x[:, 0])
    c = np.array([rng.uniform(0, 0.8 * R_DROP), rng.uniform(-0.8 * R_DROP, 0.8 * R_DROP)])
    blob = np.linalg.norm(x[:, :2] - c, axis=1) < rng.uniform(1, 3) * dx
    x[blob, 1] += 4 * R_DROP
    s.run(1e-30)
    return s, mech


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2 ** 31))
def test_an_off_particle_reading_stays_within_twice_the_particles_curvatures(seed):
    """Reading the curvature off the particle (``surface``, ``half_force_depth``) moves it along the normal
    by the depth estimate: the meridional curvature k becomes k / (1 + k d), kept within 2 k, and the
    azimuthal one -n_r / r becomes -n_r / (r - d n_r), the ring's radius kept above r / 2.  So on any
    particle set every reading's curvature is bounded by twice the particle's principal curvatures,
    |kappa| <= 2 (|k| (2 - w) + w |n_r| / r), w = min(r / h, 1) the axis blend.  This is the check that
    the (r, z) impact's defect would have failed: a melt particle 0.8 dx from the axis on the wall of a
    hole there read 800 / dx, its ring's radius put across the axis by a depth estimate of 1.7 h, and the
    capillary work ended at -2.9 % of the impact energy (docs/journal, "The half reading's impact defect")."""
    from sphv.surface_tension.csf import curvature_sweep
    s, mech = _holed_rz_drop(seed)
    p, nl, st_m = s.p, s.nl, mech.surface_tension
    nr, h = p.n_real, mech.h
    rho_s = mech.geometry.pair_density(p)
    coef = np.ones(p.n)
    r = np.abs(p.x[:, 0])

    def kappa(axis_r, conc, dread):
        k, a = np.zeros(p.n), np.zeros((p.n, 3))
        curvature_sweep(mech.box, p.x, p.m, rho_s, p.rho, nr, nl.off, nl.nbr, mech.kernel.kid, h, mech.s, st_m.w0,
                        p["st_n"], st_m.threshold, coef, axis_r, p["st_Z"], k, a, conc, st_m.dscale, None, dread)
        return k[:nr]
    k_plane = kappa(np.empty(0), None, 0.0)             # the meridional curvature at the particle
    n = p["st_n"][:nr]
    ln = np.linalg.norm(n, axis=1)
    ur = np.divide(n[:, 0], ln, out=np.zeros(nr), where=ln > 0)
    w = np.minimum(r[:nr] / h, 1.0)
    bound = 2 * (np.abs(k_plane) * (2 - w) + w * np.abs(ur) / np.maximum(r[:nr], 1e-3 * h))
    dF = 0.5 * st_m.flat_force_depth(mech.kernel, 2, h, st_m.dx)
    for dread in (0.0, dF):
        k = kappa(r, p["st_C"], dread)
        assert np.all(np.abs(k) <= bound * (1 + 1e-9)), (dread, np.max(np.abs(k) / np.maximum(bound, 1e-300)))


def test_the_flat_surface_force_depths():
    """d_F on a flat surface of the quintic lattice at h = dx: the pressure defect's (balanced_csf) is grad C's
    signed profile over its two layers, -0.4629 / -0.0375 (2D) in units of 1 / h: (0.4629 x 0.5 + 0.0375 x 1.5) /
    0.5004 = 0.575 dx; csf's force sits on the reliable outer layer only, dx / 2.  force_depth itself on
    hand-made profiles: one layer at its depth, a layer pulled the other way counting against."""
    from sphv.kernels import KERNELS
    from sphv.surface_tension.balanced import BalancedCSF
    from sphv.surface_tension.csf import CSF, flat_surface_gradient, force_depth
    q = KERNELS["quintic"]
    g = flat_surface_gradient(q, 2, 1.0, 1.0)
    assert g[0] == pytest.approx(-0.4629, abs=1e-4) and g[1] == pytest.approx(-0.0375, abs=1e-4)
    assert BalancedCSF().flat_force_depth(q, 2, 1.0, 1.0) == pytest.approx(
        (0.4629 * 0.5 + 0.0375 * 1.5) / 0.5004, abs=2e-4)
    assert BalancedCSF().flat_force_depth(q, 2, 0.5e-6, 0.5e-6) == pytest.approx(
        0.5e-6 * BalancedCSF().flat_force_depth(q, 2, 1.0, 1.0), rel=1e-12)         # scales with dx
    assert CSF().flat_force_depth(q, 3, 1.0, 1.0) == pytest.approx(0.5, abs=1e-12)
    assert force_depth([0.0, 2.0], 1.0) == pytest.approx(1.5)
    assert force_depth([1.0, -1.0, 1.0], 2.0) == pytest.approx(3.0)        # (1 - 3 + 5) / (1 - 1 + 1), dx = 2


def test_depth_scale_reads_the_outer_layer_of_a_flat_surface_at_half_a_spacing():
    """The normal sweep's concentration (self term included) and gradient on a flat slab of the lattice
    (periodic along it), turned into a depth by the lattice's own scale, put the outer layer at dx / 2
    below the body's boundary (the scale is computed by separate sums in flat_surface_depth_scale, so
    this checks that the sweep and the calibration sum the same kernel); the scale is dimensionless."""
    from sphv.neighbours import Domain, build
    from sphv.pairs import box_of
    from sphv.particles import lattice
    from sphv.surface_tension.csf import flat_surface_depth_scale, normal_sweep
    k = KERNELS["quintic"]
    dx = 0.5e-6
    scale = flat_surface_depth_scale(k, 2, dx, dx)
    assert scale == pytest.approx(flat_surface_depth_scale(k, 2, 1.0, 1.0), rel=1e-12)
    assert 0.7 < scale < 1.0                       # the first-order estimate reads 0.60 dx for 0.5 dx
    L = 16 * dx
    x = np.zeros((16 * 12, 3))
    x[:, :2] = lattice([0.0, -12 * dx], [L, 0.0], dx)      # the body below y = 0, its outer layer at -dx/2
    dom = Domain.box([0.0, -1.0], [L, 1.0], (True, False))
    nl = build(x, k.support * dx, dom)
    n = len(x)
    m = np.full(n, 7000.0 * dx * dx)
    rho = np.full(n, 7000.0)
    normal, conc = np.zeros((n, 3)), np.zeros(n)
    w0 = k.norm(2, dx) * k.shape(2, 0.0)
    normal_sweep(box_of(dom.length, 2), x, m, rho, n, nl.off, nl.nbr, k.kid, dx, k.norm(2, dx) / dx ** 2,
                 normal, w0, conc)
    top = np.isclose(x[:, 1], -0.5 * dx)
    d = scale * (conc[top] - 0.5) / np.linalg.norm(normal[top], axis=1)
    assert np.allclose(d, 0.5 * dx, rtol=1e-9), d / dx
    deep = x[:, 1] < -4 * dx
    assert np.allclose(conc[deep & (x[:, 1] > -8 * dx)], 1.0, atol=2e-3)       # the bulk: C = 1 (lattice sum)


# --- the drop study's default: surface tension on, the model verified by T1-T4 --------------------------------

def test_the_default_scene_has_the_verified_surface_tension():
    """The built-in scene (what ``sphv run materials/36NHTU.yaml`` runs) carries the melt's surface tension
    with the default model, sigma from the material file; ``null`` turns it off."""
    from sphv.scene import DEFAULT_SURFACE_TENSION, build, load_scene
    on = build(load_scene(None, overrides={"geometry": "2d", "drop.particles_per_diameter": 8}))
    st = on[1][0].surface_tension
    assert st.active and st.name == DEFAULT_SURFACE_TENSION == "balanced_csf"
    # half the force's depth: the reading that passes T1 and T2 in every geometry (docs/journal)
    assert st.describe()["curvature_at"] == "half_force_depth" and st.reads_concentration
    assert st.sigma[0] == pytest.approx(1.8)
    off = build(load_scene(None, overrides={"geometry": "2d", "drop.particles_per_diameter": 8,
                                            "physics.surface_tension": None}))
    assert not off[1][0].surface_tension.active


def test_a_drop_material_without_a_surface_tension_is_refused(tmp_path):
    """Surface tension on with a melt that has no sigma would run without it silently: exit 2 naming the
    material file and its key, and the scene's way out; with surface tension off the same material runs."""
    import contextlib
    import io

    import yaml

    from sphv.cli import main
    from sphv.scene import MATERIALS_DIR, build, load_scene
    mat = yaml.safe_load((MATERIALS_DIR / "36NHTU.yaml").read_text())
    mat.pop("surface_tension")
    mat["references"].pop("surface_tension")
    f = tmp_path / "nosigma.yaml"
    f.write_text(yaml.safe_dump(mat))
    with pytest.raises(InputError) as e:
        build(load_scene(None, material=f, overrides={"geometry": "2d", "drop.particles_per_diameter": 8}))
    assert e.value.key == "surface_tension" and e.value.file == str(f) and e.value.unit == "N/m"
    assert "physics.surface_tension: null" in str(e.value)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        assert main(["run", str(f), "--geometry", "2d", "--resolution", "8", "--explain"]) == 2
    assert "Traceback" not in err.getvalue() and "surface_tension" in err.getvalue()
    build(load_scene(None, material=f, overrides={"geometry": "2d", "drop.particles_per_diameter": 8,
                                                  "physics.surface_tension": None}))


@pytest.mark.parametrize("geometry,model", [("quarter", "balanced_csf"), ("axisymmetric", "balanced_csf"),
                                            ("2d", "csf"), ("quarter", "csf")])
def test_the_curvature_sweeps_over_the_melt_halo_change_nothing(monkeypatch, geometry, model):
    """The CSF models sweep only the melt, its neighbours and one support further (melt_halo), so the
    substrate under a drop costs nothing; every particle's state after a few steps of the drop scene
    (melt on a solid block, mirror planes in quarter 3D, the axis in (r, z)) is bit for bit that of the
    sweeps over every particle."""
    import sphv.surface_tension.csf as csf_mod
    from sphv.scene import build, load_scene
    from sphv.solver import Solver

    def run():
        p, mods, kw, _ = build(load_scene(None, overrides={"geometry": geometry, "drop.particles_per_diameter": 8,
                                                           "physics.surface_tension": model}))
        s = Solver(p, mods, **kw)
        dt = 0.5 * s.stable_dt()
        for _ in range(3):
            s.step(dt)
        return s.p
    halo = run()
    full_rows = lambda liquid, nr, off, nbr, src: (np.flatnonzero(np.asarray(liquid[:nr]) != 0),) + (np.arange(nr),) * 2
    monkeypatch.setattr(csf_mod, "melt_halo", full_rows)
    full = run()
    melt = halo.real("phase") == 2
    assert melt.any() and (~melt).any()
    for f in ("x", "v", "rho", "e", "S", "a_st", "e_st") + (("st_kbar",) if model == "balanced_csf" else ()):
        assert np.array_equal(halo.real(f), full.real(f)), f
    assert np.array_equal(halo.real("kappa")[melt], full.real("kappa")[melt])


def test_the_force_depth_lengthens_the_period_at_first_order():
    """The capillary force acts on the surface layers, a depth inside the surface where the mode's flow moves
    the melt less, so Rayleigh's omega^2 is read times the force-weighted mean of (r / R)^(n - 1): a period
    factor above 1 that falls at first order in dx / R (the centroid a fixed ~0.7 dx deep) and doubles from
    mode 2 to mode 3.  It predicts the surface-read 2D period (1.038 at 20 per diameter, measured 1.038;
    docs/journal, "Where the curvature is read"); here the factor itself, from the start's forces only."""
    from verification.cases.surface_tension import capillary_drop, force_depth_period_factor
    lv = (20, 30, 40)
    f2, f3 = [], []
    for n in lv:
        s, _, _ = capillary_drop("balanced_csf", n, 2, laplace_start=True, dissipation="monaghan",
                                 options={"curvature_at": "surface"})
        s.run(1e-30)
        f2.append(force_depth_period_factor(s, False, 2) - 1.0)
        f3.append(force_depth_period_factor(s, False, 2, n=3) - 1.0)
    f2, f3 = np.array(f2), np.array(f3)
    orders = np.log(f2[:-1] / f2[1:]) / np.log(np.array(lv[1:]) / lv[:-1])
    assert np.all(f2 > 0) and np.all((0.8 < orders) & (orders < 1.2)), (f2, orders)   # first order
    assert 0.02 < f2[0] < 0.06                       # a centroid ~0.7 dx deep at R = 10 dx: ~3.5 %
    # ~(n - 1) = 2 to first order (1.8-1.9 with the second-order terms of the mean of (r / R)^2 at these depths)
    assert np.allclose(f3 / f2, 1.85, atol=0.15), f3 / f2
