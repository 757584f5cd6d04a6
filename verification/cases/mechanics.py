"""Mechanics cases M1-M3 and M5-M8 (M4, the plate, is in plate.py); M1/M2 also run as property
tests in tests/test_momentum.py and M6's material-point core in tests/test_constitutive.py.

M3: a standing longitudinal elastic wave in a periodic 1D bar of the seed's 36NHTU (linear EOS,
K = 466.7 GPa from E and G, elastic deviatoric stress): v = V0 sin(kx) cos(omega t) with
omega = c_L k, c_L = sqrt((K + 4G/3)/rho0) = 8435 m/s (uniaxial strain).  The wave speed is read
from the first zero of the mode's amplitude, t = pi / (2 omega).
"""
from __future__ import annotations

import numpy as np

from sphv.kernels import KERNELS
from sphv.pairs import box_of
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY, register
from sphv.solver import Solver

from ..harness import Check, Level, Result, Timer
from .common import seed_material

WAVELENGTH = 10e-6
V0 = 0.1          # m/s: strain V0/c_L ~ 1e-5, linear


def _lattice_moment(kernel):
    """sum_j V_j x_ji dW/dx on the unit 1D lattice at the kernel's default h/dx (1 in the continuum)."""
    j = np.arange(-10, 11)
    j = j[j != 0].astype(float)
    g = kernel.grad(-j[:, None], kernel.h_factor, 1)[:, 0]
    return float(np.sum(j * g))


def _lattice_second_moment(kernel):
    """m2 = sum_b V_b y_b^2 G(y_b) on a 1D lattice (dx = 1, the kernel's own h), G = -W'(r)/r: the
    factor the pair Laplacian's 2 sum V u G puts on a smooth mode's second derivative (1 for a full
    continuous neighbourhood)."""
    h = kernel.h_factor
    n = int(np.ceil(kernel.support * h)) + 1
    y = np.arange(-n, n + 1, dtype=float)
    y = y[y != 0]
    gw = kernel.grad(np.c_[-y, np.zeros((len(y), 2))], h, 1)[:, 0]      # grad_a W at x_a - x_b = -y
    return float(np.sum(gw * y))


def longitudinal_wave_speed(mat) -> float:
    """c_L = sqrt((K + 4 G / 3) / rho) with the linear EOS's bulk modulus K = E G / (3 (3 G - E)), m/s."""
    G = mat.shear_modulus
    K = mat.youngs_modulus * G / (3 * (3 * G - mat.youngs_modulus))
    return float(np.sqrt((K + 4 * G / 3) / mat.density))


def first_zero(record) -> float:
    """The time of the first sign change (+ to -) of a recorded mode amplitude [(t, a), ...], linearly
    interpolated; inf if it never changes sign."""
    a = np.asarray(record)
    neg = np.flatnonzero(a[:, 1] < 0)
    if not neg.size:
        return float("inf")
    i = neg[0]
    return float(a[i - 1, 0] + (0 - a[i - 1, 1]) / (a[i, 1] - a[i - 1, 1]) * (a[i, 0] - a[i - 1, 0]))


def undeformed_length(z, lateral, ref, dx) -> float:
    """Taylor's undeformed length X of a bar whose free end is up (z its particles' axial coordinates):
    from the free end down to the first slice one spacing thick whose lateral size ``lateral(slice)``
    (a function of the slice's boolean mask) exceeds ``ref`` by 1 %; the whole length if none does."""
    top = z.max() + dx / 2
    length = float(z.max() - z.min()) + dx
    for k in range(int(np.ceil(length / dx))):
        sl = (z <= top - k * dx) & (z > top - (k + 1) * dx)
        if sl.any() and lateral(sl) > 1.01 * ref:
            return k * dx
    return length


def taylor_yield(rho, V, L0, Lf, X) -> float:
    """Taylor's (1948) 1D dynamic yield estimate rho V^2 (L0 - X) / (2 (L0 - L_f) ln(L0 / X)), Pa."""
    return float(rho * V ** 2 * (L0 - X) / (2 * (L0 - Lf) * np.log(L0 / X)))


def standing_wave(kernel, N, integrator, density="continuity", gradient="standard", dissipation=None):
    """``dissipation``: a dissipation spec ({model: ...}); None: the seed preset with alpha = beta = 0."""
    mat, _ = seed_material()
    cL = longitudinal_wave_speed(mat)
    k = 2 * np.pi / WAVELENGTH
    dx = WAVELENGTH / N
    x = lattice([0.0], [WAVELENGTH], dx)
    p = make_particles(x, dx, [mat], 0, 1380.0, 1)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 0] = V0 * np.sin(k * x[:, 0])
    kern = KERNELS[kernel]
    h = kern.h_factor * dx
    dom = Domain.box([0.0], [WAVELENGTH], [True])
    diss = None if dissipation is None else REGISTRY.from_spec("dissipation", dissipation)
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 1, dom, [mat], eos="linear", alpha=0.0, beta=0.0,
                                              density=density, gradient=gradient, dissipation=diss)
    amp = []
    with Timer() as tm:
        s = Solver(p, [mech], kernel=kern, h=h, domain=dom, integrator=integrator)
        E0 = mech.kinetic_energy(s.p) + float(np.sum(s.p.m * s.p.e))
        KE0 = mech.kinetic_energy(s.p)

        def record(sv):
            amp.append((sv.stats.t, 2 * np.mean(sv.p.real("v")[:, 0] * np.sin(k * sv.p.real("x")[:, 0]))))
        s.run(0.6 * 2 * np.pi / (cL * k), callback=record)
    c_num = (np.pi / 2) / (k * first_zero(amp))
    drift = (mech.kinetic_energy(s.p) + float(np.sum(s.p.m * s.p.e)) - E0) / KE0
    return c_num / cL - 1.0, drift, s, tm.s, cL


@register("case", "M3", doc="Standing elastic wave in a periodic bar: wave speed against c_L = sqrt((K + 4G/3)/rho)")
def case_m3(quick=False):
    out = []
    kernels = ("cubic", "quintic") if quick else tuple(sorted(KERNELS))
    combos = ([(i, k, "continuity", "standard", None) for i in ("heun", "euler") for k in kernels]
              + [("heun", "quintic", "summation", "standard", None)]
              + [("heun", k, "continuity", "corrected", None) for k in kernels]
              + [("heun", "quintic", "continuity", "standard", "riemann")])      # the dissipation must not pollute it
    for integ, kern, dens, grad, diss in combos:
        label = (f"{integ}/{kern}" + ("/summation-density" if dens == "summation" else "")
                 + ("/corrected-gradient" if grad == "corrected" else "") + (f"/{diss}" if diss else ""))
        r = Result("M3", label, "1D periodic standing longitudinal wave, 36NHTU, linear EOS",
                   "c_L = sqrt((K + 4G/3)/rho0) = 8435 m/s (K = 466.7 GPa from the seed's E, G)")
        for N in (16, 32, 64, 128):
            err, drift, s, w, cL = standing_wave(kern, N, integ, dens, grad, diss and {"model": diss})
            r.levels.append(Level(N, WAVELENGTH / N, {"L2": abs(err), "speed_err": err, "energy_drift": drift},
                                  w, s.p.n_real, s.stats.steps))
        r.metrics["c_L"] = cL
        r.metrics["lattice_first_moment"] = _lattice_moment(KERNELS[kern])
        xs = s.p.real("x")[:, 0]
        kw = 2 * np.pi / WAVELENGTH
        r.profile = {"x": xs, "sph": s.p.real("v")[:, 0],
                     "ref": V0 * np.sin(kw * xs) * np.cos(cL * kw * s.stats.t),
                     "xlabel": "x (m)", "ylabel": "v_x (m/s) at t = 0.6 T"}
        mom = r.metrics["lattice_first_moment"]
        floor = abs(mom - 1.0) > 1e-3 and grad == "standard"      # the corrected gradient divides the moment out
        speed = abs(r.levels[-1].errors["speed_err"])
        r.checks = [Check("|c/c_L - 1| (finest)", speed, "<=", 0.02, "issue tolerance: the wave speed within 2 %")]
        if floor:
            # the operator's limit: the gradient scaled by the lattice first moment m1 makes c_num -> m1 c_L
            for lv in r.levels:
                lv.errors["speed_err_op"] = abs((1.0 + lv.errors["speed_err"]) / mom - 1.0)
            r.checks.append(Check("order of the speed error vs m1 c_L", r.order("speed_err_op"), ">=", 1.5,
                                  f"the mechanism's limit c_num = m1 c_L (m1 = {mom:.4f}, the lattice first moment): "
                                  "with that bias removed the rest is the O((kh)^2) dispersion of a smooth mode"))
        else:
            r.checks.append(Check("order of the speed error", r.order(), ">=", 1.5,
                                  "a consistent SPH gradient on a lattice is second order for a smooth mode"))
        if integ == "heun":
            r.checks.append(Check("|energy drift| / initial kinetic energy (finest)",
                                  abs(r.levels[-1].errors["energy_drift"]), "<=", 1e-4,
                                  "second-order time integration at CFL 0.3: a drift of order (omega dt)^2"))
        if floor and abs(mom - 1.0) >= 0.5 * 0.02:       # declared where the predicted floor takes half the tolerance
            r.expect_fail("|c/c_L - 1| (finest)", f"the kernel's lattice first moment at its default h/dx is {mom:.4f}, not 1: "
                                  f"the SPH gradient carries that bias, so c_num tends to about {mom:.3f} c_L "
                                  "instead of converging (as in C1 for the seed scheme)")
        out.append(r)
    return out


def shear_wave(kernel, N, integrator, mu, diss=None, reg=None, viscosity="newtonian"):
    """Decaying transverse shear wave v_y = V0 sin(kx) exp(-nu k^2 t) in a periodic 1D viscous melt;
    ``diss``, ``reg``: a pair dissipation and a regularisation by spec (default: none of either);
    ``viscosity``: the viscous operator (newtonian: the seed's stress form; pairwise: its Laplacian
    as a pair term)."""
    from sphv.materials import material_from_dict
    melt = material_from_dict({"name": "test melt", "density": "7870 kg/m^3", "heat_capacity": "560 J/(kg*K)",
                               "conductivity": "28 W/(m*K)", "viscosity": f"{mu} Pa*s",
                               "youngs_modulus": "200 GPa", "shear_modulus": "70 GPa"})
    nu = mu / melt.density
    k = 2 * np.pi / WAVELENGTH
    t_end = 1.0 / (nu * k * k)
    dx = WAVELENGTH / N
    x = lattice([0.0], [WAVELENGTH], dx)
    p = make_particles(x, dx, [melt], 0, 1380.0, 1)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 1] = V0 * np.sin(k * x[:, 0])
    kern = KERNELS[kernel]
    h = kern.h_factor * dx
    dom = Domain.box([0.0], [WAVELENGTH], [True])
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 1, dom, [melt], eos="linear", strength=False,
                                              viscosity=REGISTRY.from_spec("viscosity", viscosity),
                                              dissipation=REGISTRY.from_spec("dissipation", diss or "none"),
                                              regularisation=REGISTRY.from_spec("regularisation", reg or "none"))
    with Timer() as tm:
        s = Solver(p, [mech], kernel=kern, h=h, domain=dom, integrator=integrator)
        s.run(t_end)
    vy = s.p.real("v")[:, 1]
    xs = s.p.real("x")[:, 0]
    amp = 2 * np.mean(vy * np.sin(k * xs))
    rate_err = -np.log(amp / V0) / (nu * k * k * t_end) - 1.0
    exact = V0 * np.sin(k * xs) * np.exp(-1.0)
    l2 = float(np.sqrt(np.mean((vy - exact) ** 2)) / V0)
    return rate_err, l2, s, tm.s


@register("case", "M5", doc="Decaying viscous shear wave in a periodic melt: decay rate nu k^2 and velocity error")
def case_m5(quick=False):
    mu = 5.4         # Pa s: 1000x the seed's melt, so one decay time is ~1000 acoustic steps
    out = []
    kernels = ("cubic", "quintic") if quick else tuple(sorted(KERNELS))
    # no pair dissipation with each kernel; then the drop study's quintic with a Riemann solver and with
    # particle shifting too: neither may pollute a smooth viscous flow
    # and the pairwise viscosity (its Laplacian as a pair term) with each kernel
    combos = ([(k, None, None, "newtonian") for k in kernels]
              + [("quintic", "riemann", None, "newtonian"), ("quintic", "riemann", "shifting", "newtonian")]
              + [(k, None, None, "pairwise") for k in kernels])
    for kern, diss, reg, visc in combos:
        label = (f"heun/{kern}" + (f"/{diss}" if diss else "") + (f"+{reg}" if reg else "")
                 + ("/pairwise viscosity" if visc == "pairwise" else ""))
        r = Result("M5", label, "1D periodic transverse shear wave in a Newtonian melt (mu = 5.4 Pa s)",
                   "v_y = V0 sin(kx) exp(-nu k^2 t), nu = mu / rho")
        for N in (16, 32, 64, 128):
            rate_err, l2, s, w = shear_wave(kern, N, "heun", mu, diss and {"model": diss}, reg and {"model": reg},
                                            visc)
            r.levels.append(Level(N, WAVELENGTH / N, {"L2": l2, "rate_err": rate_err}, w, s.p.n_real, s.stats.steps))
        pair = visc == "pairwise"
        mom = _lattice_moment(KERNELS[kern])
        r.metrics["lattice_first_moment"] = mom
        if pair:         # the pair Laplacian carries the lattice's second moment m2 once, not m1 twice
            m2 = _lattice_second_moment(KERNELS[kern])
            r.metrics["lattice_second_moment"] = m2
        xs = s.p.real("x")[:, 0]
        r.profile = {"x": xs, "sph": s.p.real("v")[:, 1],
                     "ref": V0 * np.sin(2 * np.pi / WAVELENGTH * xs) * np.exp(-1.0),
                     "xlabel": "x (m)", "ylabel": "v_y (m/s) after one decay time"}
        bias = (m2 if pair else mom * mom)      # the operator's lattice factor on nu k^2
        floor = abs(bias - 1.0) > 2e-3
        r.checks = [Check("|decay rate / nu k^2 - 1| (finest)", abs(r.levels[-1].errors["rate_err"]), "<=", 0.01,
                          "a second-order operator resolves a 128-particle wave's decay to well under 1 %")]
        if floor:
            # the operator's limit: the pair Laplacian carries the lattice second moment m2 once, the two
            # gradient passes of the stress form the first moment m1 squared
            for lv in r.levels:
                lv.errors["rate_err_op"] = abs((1.0 + lv.errors["rate_err"]) / bias - 1.0)
            what = (f"the pair Laplacian scales the rate by the lattice second moment m2 = {m2:.4f}" if pair else
                    f"the mechanism's limit: two gradient passes scale the rate by m1^2 (m1 = {mom:.4f})")
            r.checks.append(Check(f"order of the decay-rate error vs {'m2' if pair else 'm1^2'} nu k^2",
                                  r.order("rate_err_op"), ">=", 1.5,
                                  what + "; with that bias removed the rest is the O((kh)^2) dispersion of a smooth mode"))
        else:
            r.checks.append(Check("order L2(v_y)", r.order(), ">=", 1.5, "smooth mode on a lattice: second order expected"))
        if floor and abs(bias - 1.0) >= 0.5 * 0.01:   # declared where the predicted floor takes half the tolerance
            why = (f"lattice second moment {m2:.4f}: the pair Laplacian carries it, a {abs(bias - 1) * 100:.1f} % "
                   "decay-rate bias" if pair else
                   f"lattice first moment {mom:.4f}: the viscous term's two gradient passes carry "
                   f"its square, a {abs(bias - 1) * 100:.1f} % decay-rate bias")
            r.expect_fail("|decay rate / nu k^2 - 1| (finest)", why)
        out.append(r)
    return out


def _block_load(kernel, N, mode, gradient="standard"):
    """A 2D plane-strain block of 36NHTU, N x N particles, moved with a prescribed affine velocity
    (uniaxial compression along x, or pure shear); returns the history of an interior particle."""
    mat, _ = seed_material()
    side = 4e-6
    dx = side / N
    x = lattice([0.0, 0.0], [side, side], dx)
    p = make_particles(x, dx * dx, [mat], 0, 300.0, 2)
    rate = 1e6                          # 1/s
    c = x - side / 2
    p["v"] = np.zeros((p.n, 3))
    if mode == "uniaxial":
        p["v"][:, 0] = -rate * c[:, 0]
    else:
        p["v"][:, 0] = 0.5 * rate * c[:, 1]
        p["v"][:, 1] = 0.5 * rate * c[:, 0]
    kern = KERNELS[kernel]
    h = kern.h_factor * dx
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 2, Domain.open(), [mat], eos="linear", alpha=0.0, beta=0.0,
                                              gradient=gradient)
    s = Solver(p, [mech], kernel=kern, h=h, domain=Domain.open(), integrator="heun", frozen=("v",))
    centre = int(np.argmin(np.linalg.norm(c, axis=1)))
    hist = []

    def record(sv):
        S = sv.p["S"][centre]
        q = np.sqrt(1.5 * (S[0] ** 2 + S[1] ** 2 + S[2] ** 2) + 3 * (S[3] ** 2 + S[4] ** 2 + S[5] ** 2))
        hist.append((sv.stats.t, *sv.p["sig"][centre, [0, 3]], sv.p["eps_p"][centre], q))
    with Timer() as tm:
        s.run(0.03 / rate, callback=record)
    return np.array(hist), s, tm.s, mat


@register("case", "M6", doc="J2 plasticity on a homogeneously loaded block: elastic limit in uniaxial strain, Y/sqrt(3) in shear")
def case_m6(quick=False):
    mat, _ = seed_material()
    G, Y, E = mat.shear_modulus, mat.yield_stress, mat.youngs_modulus
    K = E * G / (3 * (3 * G - E))
    nu = E / (2 * G) - 1
    hel = Y * (1 - nu) / (1 - 2 * nu)
    eps_y = Y / (2 * G)                        # logarithmic strain at first yield
    hel_finite = K * (np.exp(eps_y) - 1) + 2 * Y / 3
    out = []
    combos = [(k, "standard") for k in (("cubic",) if quick else tuple(sorted(KERNELS)))]
    combos += [(k, "corrected") for k in (("cubic",) if quick else ("cubic", "quintic"))]
    for kern, grad in combos:
        r = Result("M6", f"heun/{kern}" + ("/corrected-gradient" if grad == "corrected" else ""),
                   "2D plane-strain block, prescribed homogeneous uniaxial strain / pure shear",
                   f"HEL = Y (1 - nu)/(1 - 2 nu) = {hel / 1e9:.3f} GPa (docs/references.md §5e), finite-strain "
                   f"{hel_finite / 1e9:.4f} GPa; pure shear Y/sqrt(3)")
        for N in (8, 12, 16):
            hu, s, w, _ = _block_load(kern, N, "uniaxial", grad)
            first = np.flatnonzero(hu[:, 3] > 0)[0]
            sig_y = -hu[first - 1, 1]                 # the last elastic state
            hs, s2, w2, _ = _block_load(kern, N, "shear", grad)
            tau = hs[-1, 2]
            errs = {"hel_err": abs(sig_y - hel_finite) / hel_finite,
                    "hel_small_strain_err": abs(sig_y - hel) / hel, "shear_err": abs(tau - Y / np.sqrt(3)) / Y,
                    "yield_surface_err": max(abs(hu[-1, 4] - Y), abs(hs[-1, 4] - Y)) / Y,
                    "eps_p_shear": float(hs[-1, 3])}
            r.levels.append(Level(N, 4e-6 / N, errs, w + w2, s.p.n_real, s.stats.steps))
        r.checks = [
            Check("|sigma_xx at first yield - finite-strain HEL| / HEL (every level)",
                  max(lv.errors["hel_err"] for lv in r.levels), "<=", 1e-2,
                  "the material-point update meets the HEL within one step (tests/test_constitutive.py); in the "
                  "block the SPH velocity gradient carries the lattice first-moment tensor (up to 2 % off 1 for "
                  "these kernels), which changes as the lattice compresses: a few per mille, bounded by 1 %"),
            Check("|sigma_xx - HEL| / HEL (small-strain formula)", max(lv.errors["hel_small_strain_err"]
                                                                       for lv in r.levels), "<=", 1e-2,
                  "the linear HEL neglects K eps_y^2 / 2 = 0.36 % at eps_y = Y/2G = 0.86 %"),
            Check("|von Mises stress - Y| / Y after yield (both loadings)",
                  max(lv.errors["yield_surface_err"] for lv in r.levels), "<=", 1e-9,
                  "radial return puts the stress on the yield surface exactly"),
            Check("|sigma_xy - Y/sqrt(3)| / Y in pure shear (every level)",
                  max(lv.errors["shear_err"] for lv in r.levels), "<=", 1e-3,
                  "on the sheared lattice the SPH gradient picks up small normal components, so s_xx, s_yy "
                  "are not exactly 0; 0.1 %"),
        ]
        out.append(r)
    return out


def _random_cloud(seed, n, dim, isotropic, jitter=None):
    """A random particle cloud with random velocities, densities, masses and stresses.  ``jitter``:
    instead of uniformly random positions in a box, the lattice points of a ball (a disc in 2D, a
    segment in 1D) of about n particles, each displaced by up to +-jitter/2 spacings: a cloud without
    the sparse pockets and corners of a random box."""
    rng = np.random.default_rng(seed)
    dx = 1e-5 / n ** (1 / dim)
    if jitter is not None:
        k = int(round((n * {1: 1.0, 2: 4 / np.pi, 3: 6 / np.pi}[dim]) ** (1 / dim))) + 1
        pts = lattice([0.0] * dim, [k * dx] * dim, dx)
        if dim > 1:
            pts = pts[np.linalg.norm(pts - k * dx / 2, axis=1) < k * dx / 2]
        n = pts.shape[0]
        pts = pts + jitter * dx * rng.uniform(-0.5, 0.5, pts.shape)
    x = np.zeros((n, 3))
    if jitter is None:
        x[:, :dim] = rng.random((n, dim)) * 1e-5
    else:
        x[:, :dim] = pts
    v = np.zeros((n, 3))
    v[:, :dim] = rng.normal(0, 100.0, (n, dim))
    m = rng.uniform(0.5, 1.5, n) * 7870 * dx ** dim
    rho = rng.uniform(7000, 9000, n)
    sig = np.zeros((n, 6))
    sig[:, :3] = -rng.normal(0, 1e9, n)[:, None]
    if not isotropic:
        S = rng.normal(0, 5e8, (n, 6))
        if dim == 1:
            S[:, [1, 2, 3, 4, 5]] = 0.0
        elif dim == 2:
            S[:, [2, 4, 5]] = 0.0
        sig += S
    return x, v, m, rho, sig, rng.uniform(3000, 6000, n), 1.3 * dx


def cloud_corrected_matrices(x, m, rho, h, dim, kernel):
    """The corrected-gradient matrices B_a of a free particle cloud (corrected_gradient_matrix; the
    identity where a particle falls back), stored xx yy zz xy xz yz."""
    from sphv.mechanics.momentum import corrected_gradient_matrix
    from sphv.neighbours import build
    k = KERNELS[kernel]
    n = x.shape[0]
    nl = build(x, k.support * h)
    B = np.zeros((n, 6))
    corrected_gradient_matrix(x, m, rho, n, nl.off, nl.nbr, box_of(Domain.open().length, dim), k.kid, h,
                              k.norm(dim, h) / h ** 2, B)
    return B


def fallback_count(B) -> int:
    """Particles that kept B = I (moment matrix too ill-conditioned to invert)."""
    return int(np.sum(np.all(B == [1.0, 1.0, 1.0, 0.0, 0.0, 0.0], axis=1)))


def cloud_sweep(x, v, m, rho, sig, cs, h, dim, kernel, alpha, beta, art=0.0, corrected=False, B=None):
    """One momentum sweep over a free particle cloud (no ghosts): (dv/dt, L, artificial-viscosity and
    artificial-stress heating).  ``art``: Monaghan's artificial stress epsilon; ``corrected``: the
    corrected gradient (sphv.mechanics.momentum), with the matrices ``B`` when already computed
    (cloud_corrected_matrices)."""
    from sphv.dissipation.monaghan import MonaghanAV
    from sphv.mechanics.momentum import ArtificialStress, artificial_stress_tensor, momentum_sweep
    from sphv.neighbours import build
    k = KERNELS[kernel]
    n = x.shape[0]
    nl = build(x, k.support * h)
    s = k.norm(dim, h) / h ** 2
    art_term = None
    if art > 0:
        R = np.zeros((n, 6))
        artificial_stress_tensor(sig, rho, art, n, R)
        art_term = ArtificialStress(R, 4.0, 0.5)
    if not corrected:
        B = None
    elif B is None:
        B = cloud_corrected_matrices(x, m, rho, h, dim, kernel)
    diss = MonaghanAV(float(alpha), float(beta), float(h), 0.01 * h * h, cs, np.ones(n)) if alpha > 0 or beta > 0 else None
    dvdt, L, eav = np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n)
    momentum_sweep(box_of(Domain.open().length, dim), x, v, m, rho, sig, B, n, nl.off, nl.nbr, k.kid, h, s, diss,
                   art_term, None, None, dvdt, L, eav, None, None)
    return dvdt, L, eav


#: the corrected-gradient clouds of M1: jittered balls (lattice points displaced by up to +-0.05 dx)
CORRECTED_CLOUD_JITTER = 0.1


def _cloud_balance(seed, n, dim, kernel, isotropic, corrected=False, jitter=None):
    """(linear, angular, energy-balance residuals, particles that fell back to B = I) of one cloud."""
    from sphv.mechanics.momentum import stress_power
    x, v, m, rho, sig, cs, h = _random_cloud(seed, n, dim, isotropic, jitter)
    n = x.shape[0]
    B = cloud_corrected_matrices(x, m, rho, h, dim, kernel) if corrected else None
    dvdt, L, eav = cloud_sweep(x, v, m, rho, sig, cs, h, dim, kernel, 1.0, 2.0, corrected=corrected, B=B)
    f = m[:, None] * dvdt
    lin = float(np.abs(f.sum(0)).max() / (np.abs(f).sum() + 1e-300))
    ang = float(np.abs(np.cross(x, f).sum(0)).max() / ((np.linalg.norm(x, axis=1)[:, None] * np.abs(f)).sum() + 1e-300))
    sp = np.zeros(n)
    stress_power(sig, L, rho, n, sp)
    kin = np.sum(m[:, None] * v * dvdt)
    bal = float(abs(kin + np.sum(m * (sp + eav))) / (np.sum(np.abs(m[:, None] * v * dvdt)) + np.sum(np.abs(m * sp))))
    return lin, ang, bal, fallback_count(B) if corrected else 0


@register("case", "M1", doc="Linear and angular momentum of the seed's eq. (11) on random clouds, to round-off")
def case_m1(quick=False):
    out = []
    for iso, corr in ((True, False), (False, False), (False, True)):
        label = ("pressure+AV" if iso else "anisotropic stress") + (", corrected gradient" if corr else "")
        r = Result("M1", label, "random clouds (1D/2D/3D, 200 particles, random v, rho, m, stress)",
                   "exact: pair forces are equal and opposite (and central for isotropic stress; with the corrected "
                   "gradient, torque-free for any symmetric stress)")
        for i, dim in enumerate((1, 2, 3)):
            lin, ang, fb = 0.0, 0.0, 0
            nfull = 0
            for seed in range(5 if quick else 20):
                jit = CORRECTED_CLOUD_JITTER if corr else None
                a, b, _, nfb = _cloud_balance(1000 * dim + seed, 200, dim, "cubic", iso, corrected=corr, jitter=jit)
                fb += nfb
                lin = max(lin, a)
                if nfb == 0:             # the torque vanishes where every particle keeps its correction
                    ang = max(ang, b)
                    nfull += 1
            r.levels.append(Level(dim, float(dim), {"linear": lin, "angular": ang, "uncorrected_particles": fb,
                                                    "fully_corrected_clouds": nfull,
                                                    "clouds": 5 if quick else 20}, 0.0, 200, 0))
        r.checks = [Check("max relative linear momentum rate", max(lv.errors["linear"] for lv in r.levels), "<=",
                          1e-12, "antisymmetric pair forces: round-off only")]
        r.checks.append(Check("max relative angular momentum rate", max(lv.errors["angular"] for lv in r.levels),
                              "<=", 1e-12, "central pair forces conserve angular momentum to round-off" if not corr
                              else "corrected gradient: sum_b V_b x_ba (x) B_a grad W = I makes the torque vanish "
                              "for symmetric stress, to round-off (amplified by the moment matrix's condition)"))
        if corr:
            r.metrics["uncorrected_particles"] = [lv.errors["uncorrected_particles"] for lv in r.levels]
            r.checks.append(Check("fraction of clouds with every particle corrected (every dimension)",
                                  min(lv.errors["fully_corrected_clouds"] / lv.errors["clouds"] for lv in r.levels),
                                  ">=", 0.8, "the angular-momentum check is over the clouds in which no particle fell "
                                  "back to B = I (moment matrix eigenvalue < 0.2), the condition of the exact torque; "
                                  "most of the jittered balls must qualify, or the check says little"))
        if not iso and not corr:
            r.expect_fail("max relative angular momentum rate", "with a deviatoric stress the seed's pair force (sigma_a + sigma_b) . grad W is not "
                                  "central: angular momentum is not conserved (Bonet & Lok 1999 restore it with a "
                                  "corrected gradient: the variant below)")
        out.append(r)
    return out


@register("case", "M2", doc="The seed's eq. (13): sum m v.a = -sum V sigma : L (+ artificial-viscosity heating), to round-off")
def case_m2(quick=False):
    out = []
    for kern in (("cubic",) if quick else tuple(sorted(KERNELS))):
        r = Result("M2", kern, "random clouds, random stresses (anisotropic) and velocities, artificial viscosity on",
                   "exact identity of the symmetrised momentum equation and its velocity gradient")
        for dim in (1, 2, 3):
            worst = 0.0
            for seed in range(5 if quick else 20):
                worst = max(worst, _cloud_balance(7 * dim + seed, 200, dim, kern, False)[2])
            r.levels.append(Level(dim, float(dim), {"balance": worst}, 0.0, 200, 0))
        r.checks = [Check("max |kinetic rate + stress power + AV heating| / scale",
                          max(lv.errors["balance"] for lv in r.levels), "<=", 1e-11,
                          "the identity holds pair by pair: round-off of sums over ~200 x 60 pairs")]
        out.append(r)
    return out


def drop_impact(V, N, integrator, t_frac=1.0, diss=None, reg=None):
    """2D plane-strain 36NHTU melt drop (R = 4 um, 1380 K) hitting a free iron block (300 K) at V.
    Full thermo-mechanics: MG EOS, Newtonian melt, elastic-plastic iron, artificial viscosity,
    pairwise conduction, enthalpy phase change.  Runs for t_frac * D / V; returns the energy and
    momentum history.  ``diss``, ``reg``: the pair dissipation and regularisation by spec (default: the
    seed's Monaghan viscosity, no regularisation)."""
    steel, iron = seed_material()
    R = 4e-6
    dx = R / N
    blk = lattice([-3 * R, -2 * R], [3 * R, 0.0], dx)
    drop = lattice([-R, 0.0], [R, 2 * R], dx)
    drop = drop[np.linalg.norm(drop - [0.0, R], axis=1) < R]
    x = np.concatenate([blk, drop])
    mat = np.r_[np.ones(len(blk), np.int32), np.zeros(len(drop), np.int32)]
    p = make_particles(x, dx * dx, [steel, iron], mat, np.where(mat == 0, 1380.0, 300.0), 2)
    p["v"] = np.zeros((p.n, 3))
    p["v"][mat == 0, 1] = -V
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    dom = Domain.open()
    mech = REGISTRY.get("mechanics", "seed")(
        kern, h, 2, dom, [steel, iron], eos="mie-gruneisen",
        dissipation=None if diss is None else REGISTRY.from_spec("dissipation", diss),
        regularisation=REGISTRY.from_spec("regularisation", reg or "none"))
    cond = REGISTRY.get("thermal", "pairwise")(kern, h, 2, dom)
    hist = []
    with Timer() as tm:
        s = Solver(p, [mech, cond], kernel=kern, h=h, domain=dom, phase="enthalpy", integrator=integrator)
        ke0 = mech.kinetic_energy(s.p)
        e0 = ke0 + float(np.sum(s.p.real("m") * s.p.real("e")))
        mom0 = np.sum(s.p.real("m")[:, None] * s.p.real("v"), axis=0)

        eq14 = [0.0]

        def record(sv):
            ke = mech.kinetic_energy(sv.p)
            e = ke + float(np.sum(sv.p.real("m") * sv.p.real("e")))
            mom = np.sum(sv.p.real("m")[:, None] * sv.p.real("v"), axis=0)
            # the seed's eq. (14): a first-order step adds dt^2/2 sum m a^2 to the kinetic energy
            eq14[0] += 0.5 * sv.stats.dt ** 2 * float(np.sum(sv.p.real("m")[:, None] * sv.p.real("dvdt") ** 2))
            hist.append((sv.stats.t, ke / ke0, (e - e0) / ke0, float(np.abs(mom - mom0).max() / abs(mom0[1])),
                         eq14[0] / ke0))
        s.run(t_frac * 2 * R / V, callback=record)
    return np.array(hist), s, tm.s


@register("case", "M8", doc="Energy error of a 36NHTU drop impact at 100, 500 and 2000 m/s (the seed's <= 4 % criterion)")
def case_m8(quick=False):
    out = []
    # the seed's Monaghan viscosity with both integrators; Heun with a Riemann solver, and with shifting
    combos = [("heun", None, None), ("euler", None, None), ("heun", "riemann", None), ("heun", "riemann", "shifting")]
    for integ, diss, reg in combos:
        for V in (100.0, 500.0, 2000.0):
            label = integ + (f"/{diss}" if diss else "") + (f"+{reg}" if reg else "")
            r = Result(f"M8.{int(V)}", label, f"2D melt drop (R = 4 um, 1380 K) on a free iron block, V = {V:g} m/s, "
                       "t = D/V", "exact: kinetic + internal energy and momentum are invariant")
            for N in (6, 10, 14):
                hist, s, w = drop_impact(V, N, integ, diss=diss and {"model": diss}, reg=reg and {"model": reg})
                r.levels.append(Level(N, 4e-6 / N, {"energy_err": float(np.abs(hist[:, 2]).max()),
                                                    "energy_err_end": float(hist[-1, 2]),
                                                    "eq14_term": float(hist[-1, 4]),
                                                    "ke_left": float(hist[-1, 1]),
                                                    "momentum_err": float(hist[:, 3].max())},
                                      w, s.p.n_real, s.stats.steps))
            r.checks = [
                Check("max |E - E0| / KE0 over the impact (every level)", max(lv.errors["energy_err"] for lv in r.levels),
                      "<=", 0.04, "the seed's criterion (eqs. 13-14): total-energy error within 4 % of the impact energy"),
                Check("max relative momentum change", max(lv.errors["momentum_err"] for lv in r.levels), "<=", 1e-10,
                      "free bodies, antisymmetric pair forces: round-off"),
            ]
            if reg:
                r.expect_fail("max relative momentum change", "the shifting's first-order velocity correction "
                              "v += L dr is not pairwise: it changes the momentum by sum m L dr (correct: false keeps it "
                              "exact, at the price of an inconsistent velocity field)")
            if integ == "euler":
                r.checks.append(Check("|energy error - seed eq. (14) term| / term (finest)",
                                      abs(r.levels[-1].errors["energy_err_end"] - r.levels[-1].errors["eq14_term"])
                                      / r.levels[-1].errors["eq14_term"], "<=", 0.01,
                                      "the first-order scheme's whole energy error is the dt^2/2 sum m a^2 of the seed's "
                                      "eq. (14), summed over the steps (1 %: the first and last steps' rates)"))
                r.expect_fail("max |E - E0| / KE0 over the impact (every level)", "the seed's first-order scheme: each step adds dt^2/2 sum m a^2 (its eq. 14), always "
                                      "positive; the ringing substrate makes it grow past 4 % of the impact energy over "
                                      "the long 100 m/s run (the seed quotes 4 % for the first moments after impact)")
            out.append(r)
    return out


def taylor_bar(N, V=200.0, t_end=80e-6, gradient="standard"):
    """Two identical 36NHTU bars (plane strain, 7.6 mm x 25.4 mm) meeting head-on at +-V: the plane of
    symmetry is a rigid, frictionless wall for each (a Taylor impact).  Returns final L_f, X, the
    mushroom width and the energy error, read off bar A's particles."""
    mat, _ = seed_material()
    W, L0 = 7.6e-3, 25.4e-3
    dx = L0 / N
    xa = lattice([0.0, 0.0], [W, L0], dx)
    xa[:, 0] -= W / 2
    x = np.concatenate([xa, xa * [1, -1]])
    bar_a = np.r_[np.ones(len(xa), bool), np.zeros(len(xa), bool)]
    p = make_particles(x, dx * dx, [mat], 0, 300.0, 2)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 1] = np.where(bar_a, -V, V)
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 2, Domain.open(), [mat], eos="mie-gruneisen", alpha=1.0,
                                              beta=2.0, gradient=gradient)
    with Timer() as tm:
        s = Solver(p, [mech], kernel=kern, h=h, integrator="heun")
        ke0 = mech.kinetic_energy(s.p)
        e0 = ke0 + float(np.sum(s.p.m * s.p.e))
        s.run(t_end)
    A = s.p.real("x")[bar_a]
    Lf = float(A[:, 1].max() - A[:, 1].min()) + dx            # particle extent: centres +- dx/2
    # the undeformed length X, read as Taylor read it, off the profile (the slice's width against W)
    X = undeformed_length(A[:, 1], lambda sl: A[sl, 0].max() - A[sl, 0].min() + dx, W, dx)
    width = float(A[:, 0].max() - A[:, 0].min() + dx)
    energy = (mech.kinetic_energy(s.p) + float(np.sum(s.p.m * s.p.e)) - e0) / ke0
    return {"Lf": Lf, "X": X, "width": width, "energy_err": energy, "L0": L0, "W": W,
            "ke_left": mech.kinetic_energy(s.p) / ke0}, s, tm.s


@register("case", "M7", doc="Taylor bar of a perfectly plastic material: Taylor's (1948) yield estimate recovers Y0")
def case_m7(quick=False):
    mat, _ = seed_material()
    V = 200.0
    out = []
    for grad in ("standard", "corrected"):
        r = Result("M7", "heun/quintic" + ("/corrected-gradient" if grad == "corrected" else ""),
                   "plane-strain Taylor bar, 36NHTU (Y0 = 1.2 GPa), 200 m/s, t = 80 us",
                   "Taylor (1948): Y = rho V^2 (L0 - X) / (2 (L0 - L_f) ln(L0 / X))")
        for N in ((40, 60) if quick else (40, 60, 80)):
            m, s, w = taylor_bar(N, V, gradient=grad)
            Y = taylor_yield(mat.density, V, m["L0"], m["Lf"], m["X"])
            r.levels.append(Level(N, m["L0"] / N, {"Y_rel": Y / mat.yield_stress, "Lf_over_L0": m["Lf"] / m["L0"],
                                                   "X_over_L0": m["X"] / m["L0"],
                                                   "mushroom_over_W": m["width"] / m["W"],
                                                   "energy_err": m["energy_err"], "ke_left": m["ke_left"]},
                                  w, s.p.n_real, s.stats.steps))
        fin = r.levels[-1].errors
        r.metrics["mushroom_width_m"] = fin["mushroom_over_W"] * 7.6e-3
        r.checks = [
            Check("|Y_Taylor / Y0 - 1| (finest)", abs(fin["Y_rel"] - 1.0), "<=", 0.15,
                  "issue tolerance: Taylor's 1D estimate recovers Y within 15 % (in plane strain the bar's axial "
                  "yield under the z constraint is up to 2/sqrt(3) Y = 1.155 Y, so an estimate above Y is expected)"),
            Check("|energy error| / KE0 (every level)", max(abs(lv.errors["energy_err"]) for lv in r.levels), "<=",
                  1e-2, "Heun at CFL 0.3 with artificial viscosity: energy is kept to well under 1 % of the impact "
                  "energy"),
        ]
        out.append(r)
    return out
