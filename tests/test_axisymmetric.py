"""Axisymmetric (r, z) geometry: pairwise energy exchange to round-off on random ring sets with the
axis mirror (hypothesis), modules that do not support the geometry refuse it, and the geometry's
weights."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from sphv.errors import InputError
from sphv.geometry import Axisymmetric
from sphv.kernels import KERNELS
from sphv.neighbours import Domain
from sphv.particles import make_particles
from sphv.registry import REGISTRY
from sphv.solver import Solver

from test_conservation import MATS


def _rings(n, seed, kernel, z_periodic, renormalize=True):
    rng = np.random.default_rng(seed)
    L = 1e-5
    x = rng.random((n, 2)) * L                       # r in (0, L): many particles within h of the axis
    dx = L / np.sqrt(n)
    h = 1.3 * dx
    geom_dom = Domain.box([0.0, 0.0], [L, L], [False, True]) if z_periodic and L >= 2 * KERNELS[kernel].support * h \
        else Domain.open()
    geom = Axisymmetric(geom_dom)
    vol = geom.ring_volume(x, dx * dx * rng.uniform(0.5, 1.5, n))
    p = make_particles(x, vol, MATS, rng.integers(0, 2, n), rng.uniform(300, 1500, n), 2)
    mod = REGISTRY.get("thermal", "pairwise")(KERNELS[kernel], h, 2, geom_dom, renormalize=renormalize)
    return Solver(p, [mod], kernel=KERNELS[kernel], h=h, domain=geom_dom, geometry=geom)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(2, 300), seed=st.integers(0, 2 ** 31), kernel=st.sampled_from(sorted(KERNELS)),
       z_periodic=st.booleans(), renormalize=st.booleans())
def test_ring_exchange_is_pairwise_to_round_off(n, seed, kernel, z_periodic, renormalize):
    """sum m de/dt = 0 over the real rings (ring masses), with the axis mirror's ghosts among the
    neighbours: each pair's ring conductance 2 pi (r_a + r_b) / 2 is symmetric."""
    s = _rings(n, seed, kernel, z_periodic, renormalize)
    p = s.p
    nr = p.n_real
    assert p.ghosts is not None
    flux = p.m[:nr] * p["dedt"][:nr]
    scale = np.sum(np.abs(flux)) + 1e-300
    assert abs(np.sum(flux)) <= 1e-12 * scale


def test_the_ring_laplacian_of_r_squared_is_four():
    """T = T0 + b r^2 on a ring lattice: the cylindrical Laplacian (1/r) d/dr (r dT/dr) = 4 b (a plane 2D
    operator would give 2 b). Every particle two or more columns from the axis gets it to round-off (the
    renormalised operator is exact for a quadratic, and the ring factor pi (r_a + r_b) is linear). The two
    columns beside the axis carry the kink of |r| in the ring weight across the mirror: measured 5.65 %
    (r = dx/2) and 0.63 % (3 dx/2) at every resolution, so it is a fixed local error in a layer whose
    ring volume falls as dx^2; it must not grow with resolution."""
    from sphv.particles import lattice
    steel = _steel()
    k = KERNELS["quintic"]
    axis_err = []
    for n in (10, 20, 40):
        dx = 1e-5 / n
        x = lattice([0.0, -1e-5], [1e-5, 1e-5], dx)
        geom = Axisymmetric()
        p = make_particles(x, geom.ring_volume(x, dx * dx), [steel], 0, 1000.0 + 1e12 * x[:, 0] ** 2, 2)
        h = k.h_factor * dx
        s = Solver(p, [REGISTRY.get("thermal", "pairwise")(k, h, 2, Domain.open())], kernel=k, h=h, geometry=geom)
        err = np.abs(s.p["dedt"][:s.p.n_real] / (steel.conductivity * 4e12 / steel.density) - 1.0)
        inside = (x[:, 0] < 1e-5 - 4 * dx) & (np.abs(x[:, 1]) < 1e-5 - 4 * dx)
        assert err[inside & (x[:, 0] > 2 * dx)].max() <= 1e-9
        axis_err.append(err[inside & (x[:, 0] < dx)].max())
    assert axis_err[-1] <= axis_err[0] * (1 + 1e-6) and axis_err[0] < 0.1


def test_ring_masses_are_the_3d_body():
    """m = 2 pi r rho dA: a lattice half-disc of radius R in (r, z) has the sphere's volume up to the
    lattice's staircase surface (a few dx / R)."""
    from sphv.particles import lattice
    R, dx = 1e-5, 2.5e-7
    x = lattice([0.0, -R], [R, R], dx)
    x = x[np.hypot(x[:, 0], x[:, 1]) < R]
    vol = Axisymmetric().ring_volume(x, dx * dx)
    assert abs(vol.sum() / (4 / 3 * np.pi * R ** 3) - 1) < 5 * dx / R      # a lattice's staircase surface


def _steel():
    from pathlib import Path

    from sphv.materials import load_material
    return load_material(Path(__file__).resolve().parents[1] / "materials" / "36NHTU.yaml")


def test_unsupported_modules_and_options_refuse_the_geometry():
    """The seed's conduction scheme does not support (r, z), and the mechanics refuses the options its
    (r, z) form does not cover yet: the solver stops with one message naming them, exit code 2."""
    steel = _steel()
    k = KERNELS["quintic"]
    x = np.array([[0.5e-6, 0.0], [1.5e-6, 0.0]])
    geom = Axisymmetric()
    p = make_particles(x, geom.ring_volume(x, 1e-12), [steel], 0, 1380.0, 2)
    th = REGISTRY.get("thermal", "seed")(k, 1e-6, 2, Domain.open())
    with pytest.raises(InputError, match="does not support the axisymmetric geometry") as e:
        Solver(p, [th], kernel=k, h=1e-6, geometry=geom)
    assert e.value.exit_code == 2
    for opts in ({"density": "summation"}, {"xsph": 0.5}, {"artificial_stress": 0.3},
                 {"viscosity": REGISTRY.from_spec("viscosity", "pairwise")}):
        mech = REGISTRY.get("mechanics", "seed")(k, 1e-6, 2, Domain.open(), [steel], **opts)
        with pytest.raises(InputError, match="axisymmetric mechanics does not support"):
            Solver(p, [mech], kernel=k, h=1e-6, geometry=Axisymmetric())


def _ring_mechanics(x, area, v, rho_factor, strength, dissipation, gradient="standard", seed=0, S_amp=0.0):
    steel = _steel()
    k = KERNELS["quintic"]
    dx = np.sqrt(np.mean(area))
    h = k.h_factor * dx
    geom = Axisymmetric()
    p = make_particles(x, geom.ring_volume(x, area), [steel], 0, 1380.0, 2)
    p["v"] = v
    p["rho"] = p.rho * rho_factor
    p["m"] = p.m * rho_factor              # a compressed state: the particle keeps its area dA = m / eta
    diss = REGISTRY.from_spec("dissipation", dissipation)
    mech = REGISTRY.get("mechanics", "seed")(k, h, 2, Domain.open(), [steel], eos="mie-gruneisen",
                                              strength=strength, dissipation=diss, gradient=gradient)
    if S_amp:
        rng = np.random.default_rng(seed)
        p.add("S", (6,))
        S = rng.normal(0, S_amp, (p.n, 6))
        S[:, 4:] = 0.0                         # (r, z): no r-theta or z-theta shear
        S[:, :3] -= S[:, :3].mean(axis=1, keepdims=True)
        p["S"] = S
    return Solver(p, [mech], kernel=k, h=h, geometry=geom, integrator="heun"), mech


@settings(max_examples=25, deadline=None)
@given(n=st.integers(2, 200), seed=st.integers(0, 2 ** 31), strength=st.booleans(),
       dissipation=st.sampled_from(["monaghan", "riemann", "none"]), corrected=st.booleans())
def test_ring_mechanics_conserves_z_momentum_and_energy_to_round_off(n, seed, strength, dissipation, corrected):
    """Random rings, many within the kernel support of the axis (mirror ghosts among the neighbours),
    random velocities, densities and deviatoric stress: one evaluation gives sum m dv_z/dt = 0
    (no z-force from the hoop terms or the axis) and sum m (v . dv/dt + de/dt) = 0 (the pair terms,
    the hoop terms and the axis's signed r-row all book their work)."""
    rng = np.random.default_rng(seed)
    L = 1e-5
    x = rng.random((n, 2)) * L
    dx = L / np.sqrt(n)
    area = dx * dx * rng.uniform(0.7, 1.3, n)
    v = np.zeros((n, 3))
    v[:, :2] = rng.normal(0, 50.0, (n, 2))
    s, mech = _ring_mechanics(x, area, v, rng.uniform(0.98, 1.02, n), strength, dissipation,
                              "corrected" if corrected else "standard", seed, 1e8 if strength else 0.0)
    p = s.p
    nr = p.n_real
    m, vv, a = p.m[:nr], p["v"][:nr], p["dvdt"][:nr]
    fz = m * a[:, 1]
    assert abs(fz.sum()) <= 1e-12 * (np.abs(fz).sum() + 1e-300)
    power = m * (np.sum(vv * a, axis=1) + p["dedt_mech"][:nr])
    scale = np.sum(np.abs(m * np.sum(vv * a, axis=1))) + np.sum(np.abs(m * p["dedt_mech"][:nr])) + 1e-300
    assert abs(power.sum()) <= 1e-11 * scale


def _block(n_r, n_z, dx):
    from sphv.particles import lattice
    return lattice([0.0, -0.5 * n_z * dx], [n_r * dx, 0.5 * n_z * dx], dx)


def test_uniform_pressure_exerts_no_force_beside_the_axis():
    """A compressed block at rest (uniform P = 5.6 GPa): away from the free surface the pair term and
    the hoop term cancel, the axis particles included, to the quintic lattice's first moment
    (a few 1e-3 of P / (rho dx)); with |r| as the r-row's ring weight it was 1.07 P / (rho dx) at r = dx / 2."""
    dx = 2.5e-7
    x = _block(20, 40, dx)
    s, mech = _ring_mechanics(x, np.full(len(x), dx * dx), np.zeros((len(x), 3)), 1.03, True, "riemann")
    p = s.p
    nr = p.n_real
    P = p["P"][:nr]
    assert np.ptp(P) <= 1e-9 * P.mean() and P.mean() > 1e9
    xr = p.x[:nr]
    interior = (xr[:, 0] < 20 * dx - 4 * dx) & (np.abs(xr[:, 1]) < 20 * dx - 4 * dx)
    scale = P.mean() / (p.rho[:nr].mean() * dx)
    acc = np.abs(p["dvdt"][:nr][interior, :2]).max() / scale
    assert acc <= 5e-3, acc
    assert interior[xr[:, 0] < dx].any()


def test_uniform_expansion_has_the_exact_divergence_on_and_off_the_axis():
    """v_r = a r, v_z = b z: with the corrected gradient tr L = 2a + b to round-off on every particle
    whose neighbourhood is full (the axis ones included: v_r is odd across the axis mirror, a linear
    field), and L_tt = v_r / r = a exactly."""
    dx = 2.5e-7
    x = _block(16, 32, dx)
    a, b = 1e6, -3e5
    v = np.zeros((len(x), 3))
    v[:, 0] = a * x[:, 0]
    v[:, 1] = b * x[:, 1]
    s, mech = _ring_mechanics(x, np.full(len(x), dx * dx), v, 1.0, False, "none", "corrected")
    p = s.p
    nr = p.n_real
    L = p["L"][:nr]
    xr = p.x[:nr]
    interior = (xr[:, 0] < 16 * dx - 4 * dx) & (np.abs(xr[:, 1]) < 16 * dx - 4 * dx)
    div = L[:, 0] + L[:, 4] + L[:, 8]
    assert np.abs(div[interior] - (2 * a + b)).max() <= 1e-9 * abs(2 * a + b)
    assert np.abs(L[interior, 8] - a).max() <= 1e-12 * a
    assert interior[xr[:, 0] < dx].any()


def test_a_check_with_an_unknown_operator_is_refused():
    """A harness check takes '<=' or '>=' only: '<' used to be read silently as '>='."""
    from verification.harness import Check
    with pytest.raises(ValueError, match="op must be"):
        Check("x", 1.0, "<", 2.0, "reason")


def test_an_axisymmetric_scene_runs_and_writes_its_revolved_frames(tmp_path):
    """geometry: axisymmetric end to end at 8 per diameter (a few ns): ring masses sum to the 3D drop,
    the frames are the (r, z) section, and output.revolve writes 3D clouds (read back with meshio)
    with the velocity turned with each copy."""
    import meshio

    from sphv.errors import InputError
    from sphv.impact import run_scene
    from sphv.scene import build, scene_from_dict
    with pytest.raises(InputError, match="output.revolve"):        # a Cartesian scene cannot be revolved
        scene_from_dict({"output": {"revolve": 12}})
    sc = scene_from_dict({"geometry": "axisymmetric", "drop": {"particles_per_diameter": 8},
                          "thermal_stage": {"enabled": False}, "stop": {"max_time": "3 ns"},
                          "output": {"frame_every": "1 ns", "revolve": 12}})
    p, mods, kw, _ = build(sc)
    drop = p.mat[:p.n] == 0
    V = np.sum(p.m[drop] / p.rho[drop])
    assert abs(V / (np.pi / 6 * sc.drop.diameter ** 3) - 1) < 0.1           # an 8 per diameter staircase
    summ = run_scene(sc, tmp_path / "run", quiet=True)
    assert summ["energy_error_max"] < 4e-2 and summ["geometry"] == "axisymmetric"
    f2 = sorted((tmp_path / "run" / "frames").glob("*.vtu"))
    f3 = sorted((tmp_path / "run" / "frames3d").glob("*.vtu"))
    assert len(f2) == len(f3) >= 2 and (tmp_path / "run" / "particles3d.pvd").is_file()
    m2, m3 = meshio.read(f2[-1]), meshio.read(f3[-1])
    assert len(m3.points) == 12 * len(m2.points)
    r3 = np.hypot(m3.points[:, 0], m3.points[:, 1])
    assert np.allclose(np.sort(r3[:len(m2.points)]), np.sort(m2.points[:, 0]))
    v2, v3 = m2.point_data["velocity"], m3.point_data["velocity"]
    assert np.allclose(np.hypot(v3[:, 0], v3[:, 1]), np.tile(np.abs(v2[:, 0]), 12))
    assert np.allclose(v3[:, 2], np.tile(v2[:, 1], 12))
