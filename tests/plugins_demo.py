"""Plug-ins from outside sphv: a kernel, an EOS, a dissipation model and a verification case, each
registered from this test module through the public API (sphv.kernels.new_kernel, the registry,
numba overloads of sphv.eos.pressure / sound_speed, sphv.dissipation.pair_model), with no
edit of sphv, and each checked against an independent expectation."""
from collections import namedtuple
from pathlib import Path

import numpy as np
import pytest
from numba import njit, types
from numba.extending import overload
from scipy.integrate import quad

from sphv.dissipation import Dissipation, pair_model
from sphv.eos import EOS, pressure, sound_speed
from sphv.jit import INLINE
from sphv.kernels import KERNELS, new_kernel
from sphv.registry import REGISTRY, Param, register

ROOT = Path(__file__).resolve().parents[1]

# --- a kernel: the Gaussian truncated at 3h, q = r/h (Monaghan 1992, his eq. 2.6 without the cut) ---------
GaussKid = namedtuple("GaussKid", ())
_GAUSS_CUT = np.exp(-9.0)


@njit(inline=INLINE)
def _gauss_w(dim, q):
    return np.exp(-q * q) - _GAUSS_CUT if q < 3.0 else 0.0


@njit(inline=INLINE)
def _gauss_fac(dim, q):
    return -2.0 * np.exp(-q * q) if q < 3.0 else 0.0


def _gauss_sigma(dim):
    """1 / integral of w over R^dim (the truncated, shifted Gaussian), by quadrature."""
    surf = {1: 2.0, 2: 2.0 * np.pi, 3: 4.0 * np.pi}[dim]
    return 1.0 / (surf * quad(lambda q: q ** (dim - 1) * (np.exp(-q * q) - _GAUSS_CUT), 0.0, 3.0)[0])


GAUSS = new_kernel("test-gauss", _gauss_w, _gauss_fac, kid_type=GaussKid, support=3.0,
                   sigma=tuple(_gauss_sigma(d) for d in (1, 2, 3)), h_factor=1.0,
                   doc="truncated Gaussian (test plug-in)")


# --- an EOS: Murnaghan, P = K/n ((rho/rho0)^n - 1), c^2 = (K/rho0) (rho/rho0)^(n-1) ---------------------
MurnaghanModel = namedtuple("MurnaghanModel", "n")


@overload(pressure, inline=INLINE)
def _murnaghan_p(model, c, rho, de):
    if isinstance(model, types.BaseNamedTuple) and model.instance_class is MurnaghanModel:
        return lambda model, c, rho, de: c[2] / model.n * ((rho / c[1]) ** model.n - 1.0)


@overload(sound_speed, inline=INLINE)
def _murnaghan_c(model, c, rho, de):
    if isinstance(model, types.BaseNamedTuple) and model.instance_class is MurnaghanModel:
        return lambda model, c, rho, de: np.sqrt(c[2] / c[1] * (rho / c[1]) ** (model.n - 1.0))


@register("eos", "test-murnaghan", params=[Param("n", 4.0, "1", "pressure derivative of the bulk modulus", low=0.0,
                                                 low_open=True, why="P must rise with density")])
class Murnaghan(EOS):
    """Murnaghan (1944) EOS (test plug-in)."""

    def __init__(self, n=4.0):
        self.model = MurnaghanModel(float(n))

    def constants(self, m):
        return np.array([0.0, m.density, m.bulk_modulus or 160e9, 0.0, 0.0])


# --- a dissipation model: the linear (von Neumann-Richtmyer-like) term of Monaghan's alone ----------------
LinearAVModel = namedtuple("LinearAVModel", "alpha h cs")


@pair_model(LinearAVModel)
def _linear_pair(model, i, j, d0, d1, d2, r2, w0, w1, w2, u0, u1, u2, m, rho):
    vr = -(u0 * d0 + u1 * d1 + u2 * d2)
    if vr >= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    mu = model.h * vr / (r2 + 0.01 * model.h * model.h)
    pi = -model.alpha * 0.5 * (model.cs[i] + model.cs[j]) * mu / (0.5 * (rho[i] + rho[j]))
    uw = u0 * w0 + u1 * w1 + u2 * w2
    return -m[j] * pi * w0, -m[j] * pi * w1, -m[j] * pi * w2, -0.5 * m[j] * pi * uw


@register("dissipation", "test-linear", params=[Param("alpha", 1.0, "1", "linear coefficient", low=0.0,
                                                                  why="a negative viscosity is anti-dissipation")])
class LinearAV(Dissipation):
    """Monaghan's linear term alone (test plug-in)."""

    def __init__(self, alpha=1.0):
        self.alpha = float(alpha)

    def term(self, p, h, ring=None):
        return LinearAVModel(self.alpha, float(h), p["cs"])


# --- a verification case ----------------------------------------------------------------------------------
def _case_gauss_norm(quick=False):
    """The plug-in kernel's integral over the plane, by quadrature, against 1 (its normalisation)."""
    from verification.harness import Check, Result
    r = Result("T-plugin", "gauss-2d", "plug-in kernel normalisation", "integral of W over R^2 = 1")
    total = quad(lambda q: 2.0 * np.pi * q * GAUSS.w(np.array([q]), 1.0, 2)[0], 0.0, 3.0)[0]
    r.checks.append(Check("|integral - 1|", abs(total - 1.0), "<=", 1e-10,
                          "adaptive quadrature of a smooth integrand on [0, 3] converges to ~1e-14; "
                          "a wrong sigma_2 is off by O(1)"))
    return [r]


def test_kernel_plugin_is_normalised_and_used_by_the_sweeps():
    assert "test-gauss" in REGISTRY.names("kernel") and REGISTRY.get("kernel", "test-gauss") is GAUSS
    for dim in (1, 2, 3):                                     # integral of W over R^dim = 1
        surf = {1: 2.0, 2: 2.0 * np.pi, 3: 4.0 * np.pi}[dim]
        total = quad(lambda r: surf * r ** (dim - 1) * GAUSS.w(np.array([r]), 0.7, dim)[0], 0.0, 2.1)[0]
        assert abs(total - 1.0) <= 1e-10
    # grad W = fac x / h^2 sigma / h^d: the radial derivative of W by central differences
    r, h, eps = 1.3, 1.0, 1e-6
    dW = (GAUSS.w(np.array([r + eps]), h, 3) - GAUSS.w(np.array([r - eps]), h, 3))[0] / (2 * eps)
    g = GAUSS.grad(np.array([[r, 0.0, 0.0]]), h, 3)[0, 0]
    assert abs(g - dW) <= 1e-7 * abs(dW)
    # a conduction run with it: a sine mode decays at the rate of the continuum operator to O(h^2)
    from sphv.neighbours import Domain
    from sphv.particles import lattice, make_particles
    from sphv.solver import Solver
    from verification.cases.common import seed_material
    mat, _ = seed_material()
    L, dx = 20e-6, 0.5e-6
    x = lattice([0.0], [L], dx)
    k = 2 * np.pi / L
    T0 = 1000.0 + 100.0 * np.sin(k * x[:, 0])
    p = make_particles(x, dx, [mat], 0, T0, 1)
    dom = Domain.box([0.0], [L], [True])
    cond = REGISTRY.get("thermal", "pairwise")(GAUSS, dx, 1, dom)
    s = Solver(p, [cond], kernel=GAUSS, h=dx, domain=dom)
    t = 0.2 / (mat.diffusivity * k * k)
    s.run(t)
    amp = 2.0 / len(x) * np.sum((s.p.real("T") - 1000.0) * np.sin(k * x[:, 0]))
    exact = 100.0 * np.exp(-mat.diffusivity * k * k * t)
    # measured amp/exact - 1: -2.9e-4, -9.2e-5, -3.1e-5 at dx = 1, 0.5, 0.25 um (space and forward-Euler time
    # error, order ~1.6); 1e-3 is ten times the figure at this dx, and a kernel the sweep did not use errors out
    assert abs(amp - exact) <= 1e-3 * exact


def test_eos_plugin_pressure_in_a_run():
    from sphv.kernels import KERNELS
    from sphv.neighbours import Domain
    from sphv.particles import lattice, make_particles
    from sphv.solver import Solver
    from verification.cases.common import seed_material
    steel, _ = seed_material()
    eos = REGISTRY.get("eos", "test-murnaghan")(n=4.0)
    K = eos.constants(steel)[2]
    rho = np.array([7000.0, steel.density, 8000.0])
    P = eos.pressure(steel, rho)
    np.testing.assert_allclose(P, K / 4.0 * ((rho / steel.density) ** 4 - 1.0), rtol=1e-14)
    np.testing.assert_allclose(eos.sound_speed(steel, rho), np.sqrt(K / steel.density * (rho / steel.density) ** 3),
                               rtol=1e-14)
    dx = 1e-6
    x = lattice([0.0], [40e-6], dx)
    p = make_particles(x, dx, [steel], 0, 1380.0, 1)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 0] = 20.0 * np.sin(2 * np.pi * x[:, 0] / 40e-6)
    kern = KERNELS["cubic"]
    dom = Domain.box([0.0], [40e-6], [True])
    mech = REGISTRY.get("mechanics", "seed")(kern, 1.3 * dx, 1, dom, [steel], eos="test-murnaghan")
    s = Solver(p, [mech], kernel=kern, h=1.3 * dx, domain=dom, integrator="heun")
    s.run(2e-10, dt=1e-11)
    r = s.p.real("rho")
    assert np.ptp(r) > 0                               # the density moved: the pressure is not trivially 0
    np.testing.assert_allclose(s.p.real("P"), K / 4.0 * ((r / steel.density) ** 4 - 1.0), rtol=1e-12, atol=1e-6 * K)


def _cloud(seed, n=150, dim=3):
    rng = np.random.default_rng(seed)
    dx = 1e-6
    x = np.zeros((n, 3))
    x[:, :dim] = rng.uniform(0, 6 * dx, (n, dim))
    v = np.zeros((n, 3))
    v[:, :dim] = rng.normal(0, 30.0, (n, dim))
    m = rng.uniform(0.8, 1.2, n) * 7800 * dx ** dim
    rho = rng.uniform(7500, 8100, n)
    cs = rng.uniform(3000, 6000, n)
    return x, v, m, rho, cs, 1.3 * dx


@pytest.mark.parametrize("dim", [1, 2, 3])
def test_dissipation_plugin_matches_monaghan_linear_term_and_conserves(dim):
    """The plug-in's sweep equals Monaghan's with beta = 0 (an independent transcription of the same
    pair term) to round-off, and conserves momentum and energy to round-off."""
    from sphv.dissipation.monaghan import MonaghanAV
    from sphv.mechanics.momentum import momentum_sweep
    from sphv.neighbours import Domain, build
    from sphv.pairs import box_of
    x, v, m, rho, cs, h = _cloud(11 + dim, dim=dim)
    n = len(m)
    k = KERNELS["cubic"]
    nl = build(x, k.support * h)
    s = k.norm(dim, h) / h ** 2
    sig = np.zeros((n, 6))
    box = box_of(Domain.open().length, dim)
    out = {}
    for name, model in (("plugin", LinearAVModel(1.0, h, cs)),
                        ("monaghan", MonaghanAV(1.0, 0.0, h, 0.01 * h * h, cs, np.ones(n)))):
        dvdt, L, eav = np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n)
        momentum_sweep(box, x, v, m, rho, sig, None, n, nl.off, nl.nbr, k.kid, h, s, model, None, None, None,
                       dvdt, L, eav, None, None)
        out[name] = (dvdt, eav)
    a, e = out["plugin"]
    assert np.abs(a).max() > 0
    np.testing.assert_allclose(a, out["monaghan"][0], rtol=1e-13, atol=1e-13 * np.abs(a).max())
    np.testing.assert_allclose(e, out["monaghan"][1], rtol=1e-13, atol=1e-13 * np.abs(e).max())
    f = m[:, None] * a
    assert np.abs(f.sum(0)).max() <= 1e-13 * np.abs(f).sum()
    work = np.sum(m[:, None] * v * a)                       # kinetic power of the term
    assert abs(work + np.sum(m * e)) <= 1e-12 * (np.abs(m[:, None] * v * a).sum())


def test_dissipation_plugin_chosen_by_name_in_a_scene(tmp_path):
    """physics.dissipation selects the plug-in by kind and name; its options are checked; the preset's
    own Monaghan options alongside it are refused."""
    from sphv.errors import InputError
    from sphv.scene import build, load_scene
    scene = tmp_path / "s.yaml"
    scene.write_text("drop: {particles_per_diameter: 8}\nphysics:\n  mechanics: {eos: mie-gruneisen}\n"
                     "  dissipation: {model: test-linear, alpha: 0.7}\n")
    sc = load_scene(scene)
    _, modules, _, _ = build(sc)
    d = modules[0].dissipation
    assert isinstance(d, LinearAV) and d.alpha == 0.7
    scene.write_text("physics:\n  dissipation: test-linear\n")        # a bare name: the model's defaults
    assert isinstance(build(load_scene(scene))[1][0].dissipation, LinearAV)
    scene.write_text("physics:\n  dissipation: {model: test-linear, alpha: -1.0}\n")
    with pytest.raises(InputError, match="physics.dissipation.alpha"):
        build(load_scene(scene))
    scene.write_text("physics:\n  mechanics: {alpha: 0.5}\n  dissipation: {model: test-linear}\n")
    with pytest.raises(InputError, match="given twice"):
        load_scene(scene)


def test_case_plugin_runs_in_the_harness(tmp_path):
    from verification.harness import load_cases, run_cases
    load_cases()
    if "T-plugin" not in REGISTRY.names("case"):
        register("case", "T-plugin", doc="plug-in kernel normalisation (test)")(_case_gauss_norm)
    rs = run_cases(["T-plugin"], quick=True, out=None, echo=lambda *a: None)
    assert [r.status for r in rs] == ["PASS"] and rs[0].checks[0].value <= 1e-10
