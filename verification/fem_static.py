"""scikit-fem static axisymmetric elasticity: what a truncated substrate's bottom does to the
settlement under a surface load, the check of the viscous-spring boundary's static stiffness.

An elastic cylinder r < R_b, -d < z < 0 (shear modulus G, Poisson ratio nu) carries a uniform
pressure p on its top face over r < a; its side is traction free and the axis holds u_r = 0.  Its
bottom is either clamped (u = 0), or carries the springs of ``substrate.bottom: viscous-spring``
(sphv.boundaries.boussinesq_stiffness: traction -K_N u_z, -K_T u_r per unit area), the boundary
sphv's impact uses in place of the iron below.  For R_b, d -> infinity the centre settles as the
half-space does (Johnson, Contact Mechanics, 1985, sec. 3.4, uniform pressure on a circle):

    w(0) = 2 (1 - nu^2) p a / E = (1 - nu) p a / G,    mean over r < a: 16 (1 - nu^2) p a / (3 pi E)

The weak form is the r-weighted one: int (lambda tr(eps) tr(eps_v) + 2 G eps : eps_v) r dr dz with
eps_tt = u_r / r, on biquadratic quadrilaterals (ElementVector(ElementQuad2)) of a tensor mesh
graded towards the load's edge r = a (a grid line) and the surface.  Units: SI.
"""
from __future__ import annotations

import numpy as np
from skfem import (Basis, BilinearForm, ElementQuad2, ElementVector, FacetBasis, LinearForm, MeshQuad, asm,
                   condense, solve)
from skfem.helpers import ddot, sym_grad

from sphv.boundaries import boussinesq_stiffness


def _graded(lo, hi, first, n):
    """``n`` + 1 points from lo to hi, the first interval ``first`` long, geometric."""
    if n == 1:
        return np.array([lo, hi])
    from scipy.optimize import brentq
    L = hi - lo
    if first * n >= L:
        return np.linspace(lo, hi, n + 1)
    q = brentq(lambda q: first * (q ** n - 1) / (q - 1) - L, 1.0 + 1e-12, 10.0)
    out = lo + np.r_[0.0, first * np.cumsum(q ** np.arange(n))]
    out[-1] = hi                        # exactly: the boundary's facets are found by their coordinate
    return out


def cylinder_mesh(a, Rb, depth, n):
    """A tensor mesh of [0, Rb] x [-depth, 0]: r uniform on [0, a] (``n`` cells) and graded beyond;
    z graded from the surface; ``n`` sets the resolution (cells on the load's radius)."""
    h = a / n
    r = np.r_[np.linspace(0.0, a, n + 1), _graded(a, Rb, h, max(2, int(np.ceil(n * np.log1p(Rb / a)))))[1:]]
    z = -_graded(0.0, depth, h, max(2, int(np.ceil(n * np.log1p(depth / a)))))[::-1]
    return MeshQuad.init_tensor(r, z)


def settlement(G, nu, p, a, Rb, depth, bottom, n=8):
    """(centre settlement, mean settlement over r < a), m, of the loaded cylinder; ``bottom``: 'clamped'
    or 'spring' (sphv's viscous-spring stiffness on the plane z = -depth)."""
    mesh = cylinder_mesh(a, Rb, depth, n)
    lam = 2.0 * G * nu / (1.0 - 2.0 * nu)
    basis = Basis(mesh, ElementVector(ElementQuad2()), intorder=5)

    @BilinearForm
    def stiff(u, v, w):
        r = w.x[0]
        eu, ev = sym_grad(u), sym_grad(v)
        hu, hv = u[0] / r, v[0] / r
        tu, tv = eu[0, 0] + eu[1, 1] + hu, ev[0, 0] + ev[1, 1] + hv
        return (lam * tu * tv + 2.0 * G * (ddot(eu, ev) + hu * hv)) * r

    K = asm(stiff, basis)
    top = mesh.facets_satisfying(lambda x: np.abs(x[1]) < 1e-12 * depth)
    fb_top = FacetBasis(mesh, basis.elem, facets=top, intorder=5)

    @LinearForm
    def load(v, w):
        r = w.x[0]
        return -p * (r < a) * v[1] * r

    f = asm(load, fb_top)
    low = mesh.facets_satisfying(lambda x: np.abs(x[1] + depth) < 1e-12 * depth)
    axis = basis.get_dofs(lambda x: x[0] < 1e-12 * Rb).all("u^1")
    if bottom == "clamped":
        fixed = np.unique(np.r_[axis, basis.get_dofs(low).all()])
    elif bottom == "spring":
        fb_low = FacetBasis(mesh, basis.elem, facets=low, intorder=5)

        @BilinearForm
        def springs(u, v, w):
            r = w.x[0]
            kn, kt = boussinesq_stiffness(r, depth, G, nu)
            return (kn * u[1] * v[1] + kt * u[0] * v[0]) * r

        K = K + asm(springs, fb_low)
        fixed = axis
    else:
        raise ValueError(bottom)
    u = solve(*condense(K, f, D=fixed))
    uz = u[basis.nodal_dofs[1]]
    xr, xz = mesh.p
    surf = np.abs(xz) < 1e-12 * depth
    centre = float(-uz[surf & (xr < 1e-12 * Rb)][0])
    # the mean over r < a: the r-weighted trapezoid of the surface nodes' settlement (exact for P1,
    # converging at second order, with the nodes on r < a uniform)
    rs = xr[surf]
    order = np.argsort(rs)
    rs, ws = rs[order], -uz[surf][order]
    keep = rs <= a * (1 + 1e-12)
    rr, ww = rs[keep], ws[keep]
    mean = float(np.trapezoid(ww * rr, rr) / np.trapezoid(rr, rr))
    return centre, mean


def half_space(G, nu, p, a):
    """Johnson's (1985) half-space settlement under the uniform circular load: (centre, mean), m."""
    E = 2.0 * G * (1.0 + nu)
    return 2.0 * (1.0 - nu ** 2) * p * a / E, 16.0 * (1.0 - nu ** 2) * p * a / (3.0 * np.pi * E)
