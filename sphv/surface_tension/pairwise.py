"""A pairwise cohesive force calibrated to sigma (Tartakovsky & Meakin 2005, Phys. Rev. E 72, 026301;
Nair & Poeschel 2018, Chem. Eng. Sci. 176, 192; REFERENCES.md 10d).

Every pair (a, b) within R = the kernel's support (the neighbour lists' reach) with a melt particle
in it feels the central force

    F_ab = s V_a V_b cos(3 pi r / (2 R)) x_ab / r        (on a; x_ab = x_a - x_b, r = |x_ab|)

with V = m / rho_0 the particles' reference volumes (constant, so the force derives from a
potential): repulsive for r < R / 3, attractive beyond, zero at R.  Its potential is

    U_ab = s V_a V_b psi(r),   psi(r) = -(2 R / (3 pi)) (1 + sin(3 pi r / (2 R)))    (psi(R) = 0)

and the force is equal and opposite, so linear and angular momentum are exact and kinetic +
internal + sum U is conserved by the pair term (T3 tests both to round-off / integrator error).

**Calibration (no fitting per run).**  Splitting a uniform body along a plane costs 2 sigma per
unit area of the two new faces; for the lattice at spacing dx on which the scene is built, the pairs
across the plane with lattice separation l (l_n > 0 its normal component) number l_n / dx^d per unit
area and lattice vector, so

    sigma = s G,   G = -(1/2) sum_{l : l_n > 0} l_n psi(|l|) / dx^d          (V = dx^d)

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

from ..pairs import separation
from ..registry import Param, register
from . import SurfaceTension, lattice_spacing, material_sigma

_K = 1.5 * np.pi


@njit(cache=True, inline="always")
def _psi(r, R):
    return -(R / _K) * (1.0 + np.sin(_K * r / R))


@njit(parallel=True, cache=True)
def cohesion_sweep(box, x, m, V0, strength, n_real, off, nbr, R, a_st, vir):
    """Per real particle: the cohesive acceleration sum_b F_ab / m_a and the virial sum_b F_ab . x_ab
    over neighbours within R, for pairs whose strength max(s_a, s_b) is positive (gather only)."""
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
            r = np.sqrt(r2)
            f = s * V0[i] * V0[j] * np.cos(_K * r / R) / r
            a0 += f * d0
            a1 += f * d1
            a2 += f * d2
            w += f * r2
        a_st[i, 0] = a0 / m[i]
        a_st[i, 1] = a1 / m[i]
        a_st[i, 2] = a2 / m[i]
        vir[i] = w


@njit(parallel=True, cache=True)
def cohesion_potential(box, x, V0, strength, n_real, off, nbr, R, u):
    """Per real particle: half its pairs' potential, 1/2 sum_b s V_a V_b psi(r_ab) (gather only)."""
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
            acc += 0.5 * s * V0[i] * V0[j] * _psi(np.sqrt(r2), R)
        u[i] = acc


def lattice_constant(dim: int, R: float, dx: float) -> float:
    """G of sigma = s G for the square / cubic lattice at spacing dx (see the module docstring)."""
    n = int(np.ceil(R / dx)) + 1
    g = np.arange(-n, n + 1) * dx
    axes = np.meshgrid(*([g] * dim), indexing="ij")
    L = np.stack([a.ravel() for a in axes], axis=1)
    r = np.linalg.norm(L, axis=1)
    ln = L[:, -1]
    keep = (ln > 0) & (r < R)
    psi = -(R / _K) * (1.0 + np.sin(_K * r[keep] / R))
    return float(-0.5 * np.sum(ln[keep] * psi) / dx ** dim)


def continuum_constant(dim: int, R: float) -> float:
    """The continuum limit of G (uniform density)."""
    def psi(r):
        return -(R / _K) * (1.0 + np.sin(_K * r / R))
    if dim == 2:
        return -quad(lambda r: r * r * psi(r), 0.0, R)[0]
    if dim == 3:
        return -0.5 * np.pi * quad(lambda r: r ** 3 * psi(r), 0.0, R)[0]
    return -0.5 * quad(lambda r: r * psi(r), 0.0, R)[0]


@register("surface_tension", "pairwise", params=[
    Param("calibration", "lattice", "1", "how s follows from sigma: the lattice sum at the scene's spacing "
          "(lattice) or its continuum limit (continuum)", choices=("lattice", "continuum")),
])
class Pairwise(SurfaceTension):
    """Cohesive pair force (Tartakovsky & Meakin 2005) with its strength derived from sigma."""

    active = True
    geometries = ("cartesian",)
    name = "pairwise"

    def __init__(self, calibration="lattice"):
        self.calibration = calibration
        self.G = self.G_lattice = self.G_continuum = None

    def setup(self, mech, materials):
        self.sigma = material_sigma(materials)
        self.rho0 = np.array([m.density for m in materials])
        self.R = mech.kernel.support * mech.h
        self.dim = mech.dim

    def allocate(self, p, mech):
        dx = lattice_spacing(p, mech)
        self.dx = dx
        self.G_lattice = lattice_constant(self.dim, self.R, dx)
        self.G_continuum = continuum_constant(self.dim, self.R)
        self.G = self.G_lattice if self.calibration == "lattice" else self.G_continuum
        self.s_mat = self.sigma / self.G          # pair strength per material (N m^-(2d+1) ...): sigma / G
        p.add("a_st", (3,))
        p.add("P_st")
        p.add("V0")
        p["V0"][:] = p.m / self.rho0[p.mat]

    def _strength(self, p, liquid):
        return np.where(liquid != 0, self.s_mat[p.mat], 0.0)

    def apply(self, p, nl, mech, liquid):
        nr = p.n_real
        strength = self._strength(p, liquid)
        vir = np.empty(nr)
        cohesion_sweep(mech.box, p.x, p.m, p["V0"], strength, nr, nl.off, nl.nbr, self.R, p["a_st"], vir)
        p["P_st"][:nr] = vir / (2.0 * self.dim * p["V0"][:nr])
        p["dvdt"][:nr] += p["a_st"][:nr]

    def potential(self, p, nl, mech, liquid):
        nr = p.n_real
        u = np.empty(nr)
        cohesion_potential(mech.box, p.x, p["V0"], self._strength(p, liquid), nr, nl.off, nl.nbr, self.R, u)
        return float(u.sum())

    def dt_parts(self, p, mech) -> dict:
        return {"capillary": capillary_dt(p, mech, self.sigma)}

    def describe(self) -> dict:
        return {"model": "pairwise", "G_lattice": self.G_lattice, "G_continuum": self.G_continuum,
                "calibration": self.calibration, "range_m": self.R}


def capillary_dt(p, mech, sigma) -> float:
    """Brackbill et al.'s (1992) capillary limit 0.25 sqrt(rho h^3 / (2 pi sigma)) (s), over the
    materials with a surface tension (the fastest capillary wave a spacing h can carry)."""
    nr = p.n_real
    sig = sigma[p.mat[:nr]]
    on = sig > 0
    if not on.any():
        return np.inf
    return 0.25 * float(np.sqrt(np.min(p.rho[:nr][on] / sig[on]) * mech.h ** 3 / (2.0 * np.pi)))
