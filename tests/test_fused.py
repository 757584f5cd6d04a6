"""The fused thermo-mechanical sweep (conduction accumulated in the momentum pair loop) gives the
same run as the separate conduction module, to round-off, and the conduction module's own loop is
then skipped."""
import numpy as np

from sphv.boundaries import Symmetry
from sphv.kernels import KERNELS
from sphv.materials import load_material
from sphv.neighbours import Domain
from sphv.particles import lattice, make_particles
from sphv.registry import REGISTRY
from sphv.solver import Solver
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(fuse, steps=40):
    steel = load_material(ROOT / "materials" / "36NHTU.yaml")
    iron = load_material(ROOT / "materials" / "iron.yaml")
    R, dx = 4e-6, 1e-6
    blk = lattice([0, -3 * R, -2 * R], [3 * R, 3 * R, 0.0], dx)
    drop = lattice([0, -R, 0.0], [R, R, 2 * R], dx)
    drop = drop[np.linalg.norm(drop - [0, 0, R], axis=1) < R]
    x = np.concatenate([blk, drop])
    mat = np.r_[np.ones(len(blk), np.int32), np.zeros(len(drop), np.int32)]
    p = make_particles(x, dx ** 3, [steel, iron], mat, np.where(mat == 0, 1380.0, 300.0), 3)
    p["v"] = np.zeros((p.n, 3))
    p["v"][mat == 0, 2] = -150.0
    kern = KERNELS["quintic"]
    h = kern.h_factor * dx
    dom = Domain.open()
    mech = REGISTRY.get("mechanics", "seed")(kern, h, 3, dom, [steel, iron], eos="mie-gruneisen", balsara=True,
                                              fuse_conduction=fuse)
    cond = REGISTRY.get("thermal", "pairwise")(kern, h, 3, dom)
    s = Solver(p, [mech, cond], kernel=kern, h=h, domain=dom, phase="enthalpy", integrator="heun",
               symmetry=[Symmetry(0, 0.0, "lo")])
    s.run(steps * 2e-11, dt=2e-11)
    return s, mech, cond


def test_fused_equals_separate():
    a, ma, ca = _run(True)
    b, mb, cb = _run(False)
    assert ca.fused and ma.conduction is ca and not cb.fused and mb.conduction is None
    dT = np.abs(a.p.real("T") - 300.0).max()
    assert dT > 1.0                                       # heat did flow
    for k, scale in (("e", np.abs(b.p.real("e")).max()), ("T", 1000.0), ("v", 150.0), ("x", 1e-6)):
        assert np.abs(a.p.real(k) - b.p.real(k)).max() <= 1e-10 * scale, k
