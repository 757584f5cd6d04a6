"""Energy balance of a plastic impact: two 36NHTU bars colliding head-on at +-200 m/s (a Taylor
impact on the symmetry plane), with plastic flow and artificial viscosity.  Kinetic plus internal
energy must be conserved up to the time-integration error (Heun, CFL 0.3): the plastic work must
not be counted twice."""
import numpy as np

from sphv.kernels import KERNELS
from sphv.materials import load_material
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY
from sphv.solver import Solver
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_plastic_impact_conserves_energy():
    mat = load_material(ROOT / "materials" / "36NHTU.yaml")
    W, L0, V = 7.6e-3, 25.4e-3, 200.0
    dx = L0 / 20
    xa = lattice([0.0, 0.0], [W, L0], dx)
    xa[:, 0] -= W / 2
    x = np.concatenate([xa, xa * [1, -1]])
    p = make_particles(x, dx * dx, [mat], 0, 300.0, 2)
    p["v"] = np.zeros((p.n, 3))
    p["v"][:, 1] = np.where(x[:, 1] > 0, -V, V)
    kern = KERNELS["quintic"]
    mech = REGISTRY.get("mechanics", "seed")(kern, kern.h_factor * dx, 2, Domain.open(), [mat],
                                              eos="mie-gruneisen", alpha=1.0, beta=2.0)
    s = Solver(p, [mech], kernel=kern, h=kern.h_factor * dx, integrator="heun")
    ke0 = mech.kinetic_energy(s.p)
    e0 = ke0 + float(np.sum(s.p.m * s.p.e))
    s.run(20e-6)
    ke = mech.kinetic_energy(s.p)
    e = ke + float(np.sum(s.p.m * s.p.e))
    assert s.p["eps_p"].max() > 0.1               # it did yield
    assert ke < 0.2 * ke0                        # most of the kinetic energy went into the bars
    assert abs(e - e0) <= 1e-3 * ke0             # measured 3e-4 at this resolution
    # the solver's logged diagnostic is the same number, and was logged through the run
    assert s.energy_error() == (e - s.E0) / s.KE0 and s.KE0 == ke0
    assert len(s.stats.history) >= s.stats.steps // 50
    assert max(abs(hh["energy_error"]) for hh in s.stats.history) <= 1e-3
    mom = np.sum(s.p.m[:, None] * s.p["v"], axis=0)
    assert np.all(np.abs(mom) <= 1e-9 * np.sum(s.p.m) * V)
    b = mech.energy_budget(s.p)
    assert b["kinetic_J"] == ke
    # the dissipation's heat split by material and phase state adds up to its total
    groups = b["dissipation_by_material_and_state_J"]
    assert set(groups) == {f"{m.name}/{st}" for m in s.p.materials for st in ("melt", "solid")}
    assert abs(sum(groups.values()) - b["artificial_viscosity_J"]) <= 1e-12 * abs(b["artificial_viscosity_J"])
    # the kinetic energy lost went into the bars: plastic work and the shock's artificial viscosity
    # are positive and together no more than the internal energy gained (the rest is elastic ringing)
    gained = b["internal_J"] - (e0 - ke0)
    assert b["plastic_J"] > 0.3 * ke0 and b["artificial_viscosity_J"] > 0
    assert b["plastic_J"] + b["artificial_viscosity_J"] <= 1.02 * gained
    assert b["viscous_J"] == 0.0                       # no melt here


def test_fixed_particles_stay_put():
    """Clamped ('fixed') particles keep zero velocity and their positions while the rest moves."""
    mat = load_material(ROOT / "materials" / "36NHTU.yaml")
    dx = 1e-6
    x = lattice([0.0, 0.0], [20e-6, 4e-6], dx)
    p = make_particles(x, dx * dx, [mat], 0, 300.0, 2)
    p["fixed"] = x[:, 0] < 4e-6
    p["v"] = np.zeros((p.n, 3))
    p["v"][~p["fixed"], 1] = 5.0
    kern = KERNELS["cubic"]
    mech = REGISTRY.get("mechanics", "seed")(kern, 1.3 * dx, 2, Domain.open(), [mat], eos="mie-gruneisen")
    s = Solver(p, [mech], kernel=kern, h=1.3 * dx, integrator="heun")
    s.run(2e-9)
    fx = s.p["fixed"][:s.p.n_real]
    assert np.all(s.p.real("v")[fx] == 0.0)
    assert np.array_equal(s.p.real("x")[fx], np.c_[x, np.zeros(len(x))][fx])
    assert np.abs(s.p.real("x")[~fx] - np.c_[x, np.zeros(len(x))][~fx]).max() > 0


def test_budget_splits_latent_heat():
    """A melt at 1380 K holds its full latent heat: latent_J = sum m L; the parts add up."""
    mat = load_material(ROOT / "materials" / "36NHTU.yaml")
    dx = 1e-6
    x = lattice([0.0, 0.0], [6e-6, 6e-6], dx)
    p = make_particles(x, dx * dx, [mat], 0, 1380.0, 2)
    p["v"] = np.zeros((p.n, 3))
    kern = KERNELS["quintic"]
    mech = REGISTRY.get("mechanics", "seed")(kern, dx, 2, Domain.open(), [mat], eos="mie-gruneisen")
    s = Solver(p, [mech], kernel=kern, h=dx, phase="enthalpy")
    b = mech.energy_budget(s.p)
    assert abs(b["latent_J"] - np.sum(s.p.m) * mat.latent_heat) <= 1e-14 * b["latent_J"]
    assert abs(b["thermal_J"] + b["latent_J"] + b["elastic_deviatoric_J"] - b["internal_J"]) <= 1e-14 * b["internal_J"]
    assert b["fixed_boundary_work_J"] == 0.0
