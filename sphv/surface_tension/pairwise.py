"""A pairwise cohesive force calibrated to sigma (Tartakovsky & Meakin 2005, Phys. Rev. E 72, 026301;
Nair & Poeschel 2018, Chem. Eng. Sci. 176, 192; docs/references.md §10d).

Every pair (a, b) within R = the kernel's support (the neighbour lists' reach) with a melt particle
in it feels a central force derived from a pair potential,

    U_ab = s V_a V_b psi(r),   F_ab = -dU_ab/dr x_ab / r        (on a; x_ab = x_a - x_b, r = |x_ab|)

with V = m / rho_0 the particles' reference volumes (constant, so the force derives from U), of one
of two shapes (``shape``):

* ``cosine`` (Tartakovsky & Meakin): F = s V_a V_b cos(3 pi r / (2 R)), repulsive for r < R / 3,
  attractive beyond, zero at R; psi(r) = -(2 R / (3 pi)) (1 + sin(3 pi r / (2 R))), psi(R) = 0.  Its
  bulk cohesion is a large isotropic tension (the virial below, measured -45 x the Laplace pressure
  of an R = 4 um drop at 40 per diameter), which the EOS has to carry;
* ``balanced`` (the default): psi(r) = W(r, h) (a - r^2 / h^2), a repulsive core and an attractive
  tail on the kernel's own scale, with a chosen so that the bulk virial sum_l l . F(l) of the scene's
  lattice vanishes (``balanced_constant``; in the continuum a is the kernel's second moment / h^2):
  no bulk cohesive pressure.

The force is equal and opposite and central, so linear and angular momentum are exact, and kinetic +
internal + sum U is conserved by the pair term to the integrator's error (tests/test_surface_tension.py:
momentum, torque and F = -grad U on random clouds).

**Calibration (no fitting per run).**  Splitting a uniform body along a plane costs 2 sigma per
unit area of the two new faces; for the lattice at spacing dx on which the scene is built, the pairs
across the plane with lattice separation l (l_n > 0 its normal component) number l_n / dx^d per unit
area and lattice vector, each of energy s V^2 psi with V = dx^d, so

    sigma = s G,   G = -(1/2) dx^d sum_{l : l_n > 0} l_n psi(|l|)

summed over the square (2D) or cubic (3D) lattice: ``s = sigma / G`` for the kernel's R = support
h and the scene's h / dx.  Its continuum limit, G_inf = -int_0^R r^2 psi dr (2D),
-(pi / 2) int_0^R r^3 psi dr (3D) (the Kirkwood-Buff energy route for a uniform density), is kept
for the record: the lattice sum differs from it by the lattice's discreteness at R / dx = 3.

**Pressure.**  In the bulk the cohesion pulls as an isotropic tension, the virial pressure
P_vir,a = (1 / (2 d V_a)) sum_b F_ab . x_ab (negative: attraction), which the EOS balances by a
slight compression (P_EOS = -P_vir ~ sigma / h).  The mechanical pressure that jumps by sigma kappa
across the surface is P_EOS + P_vir; the model stores P_vir in ``P_st`` so T1 can read it.

The pair force is a sum over particle pairs, not rings: the model refuses an (r, z) scene.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange
from scipy.integrate import quad

from ..kernels import kernel_fac, kernel_w
from ..pairs import separation
from ..registry import Param, register
from . import SurfaceTension, lattice_spacing, material_sigma
from ..jit import INLINE

_K = 1.5 * np.pi
COSINE, BALANCED = 0, 1


@njit(cache=True, inline=INLINE)
def _psi(shape, kid, dim, r, R, h, norm, a):
    """The unit pair potential psi(r) (per unit strength and V_a V_b) of either shape; ``norm``: the
    kernel's sigma_d / h^d, ``a``: the balanced shape's constant."""
    if shape == COSINE:
        return -(R / _K) * (1.0 + np.sin(_K * r / R))
    q = r / h
    return norm * kernel_w(kid, dim, q) * (a - q * q)


@njit(cache=True, inline=INLINE)
def _force(shape, kid, dim, r, R, h, norm, a):
    """-(d psi / dr) / r: the pair force on a along x_ab is s V_a V_b times this times x_ab."""
    if shape == COSINE:
        return np.cos(_K * r / R) / r
    q = r / h
    # d/dr [W (a - q^2)] = (norm / h^2) fac r (a - q^2) - 2 W r / h^2
    return -(norm / (h * h)) * (kernel_fac(kid, dim, q) * (a - q * q) - 2.0 * kernel_w(kid, dim, q))


@njit(parallel=True, cache=True)
def cohesion_sweep(box, x, m, V0, strength, n_real, off, nbr, shape, kid, R, h, norm, ca, a_st, vir):
    """Per real particle: the cohesive acceleration sum_b F_ab / m_a and the virial sum_b F_ab . x_ab
    over neighbours within R, for pairs whose strength max(s_a, s_b) is positive (gather only)."""
    dim = len(box)
    for i in prange(n_real):
        a0 = a1 = a2 = 0.0
        w = 0.0
        si = strength[i]
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            s = max(si, strength[j])
            if s <= 0.0:
                continue
            d0, d1, d2, r2 = separation(x, i, j, box)
            if r2 >= R * R or r2 == 0.0:
                continue
            f = s * V0[i] * V0[j] * _force(shape, kid, dim, np.sqrt(r2), R, h, norm, ca)
            a0 += f * d0
            a1 += f * d1
            a2 += f * d2
            w += f * r2
        a_st[i, 0] = a0 / m[i]
        a_st[i, 1] = a1 / m[i]
        a_st[i, 2] = a2 / m[i]
        vir[i] = w


@njit(parallel=True, cache=True)
def cohesion_potential(box, x, V0, strength, n_real, off, nbr, shape, kid, R, h, norm, ca, u):
    """Per real particle: half its pairs' potential, 1/2 sum_b s V_a V_b psi(r_ab) (gather only)."""
    dim = len(box)
    for i in prange(n_real):
        acc = 0.0
        si = strength[i]
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            s = max(si, strength[j])
            if s <= 0.0:
                continue
            d0, d1, d2, r2 = separation(x, i, j, box)
            if r2 >= R * R or r2 == 0.0:
                continue
            acc += 0.5 * s * V0[i] * V0[j] * _psi(shape, kid, dim, np.sqrt(r2), R, h, norm, ca)
        u[i] = acc


def unit_potential(shape, kernel, dim, h, a=0.0):
    """psi(r) as a NumPy function (for the calibration)."""
    R = kernel.support * h
    if shape == COSINE:
        return lambda r: np.where(np.asarray(r) < R, -(R / _K) * (1.0 + np.sin(_K * np.asarray(r) / R)), 0.0)
    return lambda r: kernel.w(r, h, dim) * (a - (np.asarray(r) / h) ** 2)


def balanced_constant(kernel, dim: int, h: float, dx: float) -> float:
    """The constant a of psi = W(r, h) (a - (r / h)^2) for which the lattice's bulk virial
    sum_l l . F(l) vanishes: a = sum (r W' q^2 + 2 q^2 W) / sum r W' over the square / cubic lattice at
    spacing dx (in the continuum a = int q^2 W d^d r, the kernel's second moment / h^2)."""
    R = kernel.support * h
    n = int(np.ceil(R / dx)) + 1
    g = np.arange(-n, n + 1) * dx
    axes = np.meshgrid(*([g] * dim), indexing="ij")
    L = np.stack([x.ravel() for x in axes], axis=1)
    r = np.linalg.norm(L, axis=1)
    L, r = L[(r > 0) & (r < R)], r[(r > 0) & (r < R)]
    q = r / h
    W = kernel.w(r, h, dim)
    rW1 = np.sum(kernel.grad(L, h, dim) * L, axis=1)          # r dW/dr
    return float(np.sum(rW1 * q * q + 2.0 * q * q * W) / np.sum(rW1))


def lattice_constant(psi, dim: int, R: float, dx: float) -> float:
    """G of sigma = s G for the square / cubic lattice at spacing dx (see the module docstring)."""
    n = int(np.ceil(R / dx)) + 1
    g = np.arange(-n, n + 1) * dx
    axes = np.meshgrid(*([g] * dim), indexing="ij")
    L = np.stack([a.ravel() for a in axes], axis=1)
    r = np.linalg.norm(L, axis=1)
    ln = L[:, -1]
    keep = (ln > 0) & (r < R)
    return float(-0.5 * np.sum(ln[keep] * psi(r[keep])) * dx ** dim)


def continuum_constant(psi, dim: int, R: float) -> float:
    """The continuum limit of G (uniform density): -(1/2) int_{z > 0} z psi d^d r."""
    f = (lambda r: float(psi(r))) 
    if dim == 2:
        return -quad(lambda r: r * r * f(r), 0.0, R, limit=200)[0]
    if dim == 3:
        return -0.5 * np.pi * quad(lambda r: r ** 3 * f(r), 0.0, R, limit=200)[0]
    return -0.5 * quad(lambda r: r * f(r), 0.0, R, limit=200)[0]


def bulk_virial_integral(psi, dim: int, R: float) -> float:
    """int psi d^d r over the support (zero: no bulk cohesive pressure in the continuum)."""
    f = (lambda r: float(psi(r)))
    surf = {1: 2.0, 2: 2.0 * np.pi, 3: 4.0 * np.pi}[dim]
    return surf * quad(lambda r: r ** (dim - 1) * f(r), 0.0, R, limit=200)[0]


@register("surface_tension", "pairwise", params=[
    Param("shape", "balanced", "1", "the pair potential: balanced (W(r, h) (a - r^2/h^2), no bulk cohesive pressure) "
          "or cosine (Tartakovsky & Meakin 2005)", choices=("balanced", "cosine")),
    Param("calibration", "lattice", "1", "how s follows from sigma: the lattice sum at the scene's spacing "
          "(lattice) or its continuum limit (continuum)", choices=("lattice", "continuum")),
])
class Pairwise(SurfaceTension):
    """Cohesive pair force with its strength derived from sigma (no fitting)."""

    active = True
    geometries = ("cartesian",)
    name = "pairwise"
    #: the strength, derived at allocation from the particles' spacing then (restarts restore it)
    carried = ("dx", "a", "G_lattice", "G_continuum", "bulk_virial", "G", "s_mat")

    def __init__(self, shape="balanced", calibration="lattice"):
        self.shape_name = shape
        self.shape = COSINE if shape == "cosine" else BALANCED
        self.calibration = calibration
        self.G = self.G_lattice = self.G_continuum = None

    def setup(self, mech, materials):
        self.sigma = material_sigma(materials)
        self.rho0 = np.array([m.density for m in materials])
        self.R = mech.kernel.support * mech.h
        self.dim = mech.dim
        self.kernel, self.h = mech.kernel, mech.h
        self.norm = mech.kernel.norm(self.dim, mech.h)
        self.a = 0.0

    def allocate(self, p, mech):
        dx = lattice_spacing(p, mech)
        self.dx = dx
        if self.shape == BALANCED:
            self.a = balanced_constant(self.kernel, self.dim, self.h, dx)
        psi = unit_potential(self.shape, self.kernel, self.dim, self.h, self.a)
        self.G_lattice = lattice_constant(psi, self.dim, self.R, dx)
        self.G_continuum = continuum_constant(psi, self.dim, self.R)
        self.bulk_virial = bulk_virial_integral(psi, self.dim, self.R)
        self.G = self.G_lattice if self.calibration == "lattice" else self.G_continuum
        self.s_mat = self.sigma / self.G          # pair strength per material: sigma / G
        p.add("a_st", (3,))
        p.add("P_st")
        p.add("V0")
        p["V0"][:] = p.m / self.rho0[p.mat]

    def _strength(self, p, liquid):
        return np.where(liquid != 0, self.s_mat[p.mat], 0.0)

    def _args(self):
        return self.shape, self.kernel.kid, self.R, self.h, self.norm, self.a

    def apply(self, p, nl, mech, liquid):
        nr = p.n_real
        vir = np.empty(nr)
        cohesion_sweep(mech.box, p.x, p.m, p["V0"], self._strength(p, liquid), nr, nl.off, nl.nbr, *self._args(),
                       p["a_st"], vir)
        p["P_st"][:nr] = vir / (2.0 * self.dim * p["V0"][:nr])
        p["dvdt"][:nr] += p["a_st"][:nr]

    def describe(self) -> dict:
        return {"model": "pairwise", "shape": self.shape_name, "G_lattice": self.G_lattice,
                "G_continuum": self.G_continuum, "calibration": self.calibration, "range_m": self.R,
                "bulk_virial_integral": self.bulk_virial, "balanced_a": self.a}
