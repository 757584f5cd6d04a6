"""scikit-fem reference solutions, computed by the harness (never stored).

``disc_on_block_mesh``: triangulation of a truncated disc (radius R, centre height yc above the
block's top y = 0) resting on a block [-W/2, W/2] x [-H, 0].  Points: a square grid of spacing hm
aligned with the block's faces and the interface, plus points along the arc; Delaunay; triangles
whose centroid lies outside the body are dropped.  Each element's material is read at its centroid
(drop above y = 0).

``transient_heat``: rho c dT/dt = div(k grad T), insulated (natural) boundary everywhere, P1
elements with element-wise constant rho c and k, consistent mass, BDF2 after one backward-Euler
step, one sparse LU factorisation per step size.  The initial field is the rho c-weighted L2
projection of the element-wise initial temperature, so the initial energy is exact.
"""
from __future__ import annotations

import numpy as np
from scipy.sparse.linalg import splu
from scipy.spatial import Delaunay
from skfem import Basis, BilinearForm, ElementTriP0, ElementTriP1, LinearForm, MeshTri, asm
from skfem.helpers import dot, grad


def inside_body(x, y, R, yc, W, H, tol=0.0):
    block = (np.abs(x) <= W / 2 + tol) & (y <= tol) & (y >= -H - tol)
    disc = (y >= -tol) & (x ** 2 + (y - yc) ** 2 <= (R + tol) ** 2)
    return block | disc


def disc_on_block_mesh(R, yc, W, H, hm):
    nx = int(round(W / hm))
    ny = int(round(H / hm))
    gx = np.linspace(-W / 2, W / 2, nx + 1)
    gy_b = np.linspace(-H, 0.0, ny + 1)
    top = yc + R
    nt = int(np.ceil(top / (W / nx)))
    gy_d = np.arange(1, nt + 1) * (W / nx)
    X, Y = np.meshgrid(gx, np.concatenate([gy_b, gy_d]), indexing="ij")
    X, Y = X.ravel(), Y.ravel()
    keep = (Y <= 0) | ((X ** 2 + (Y - yc) ** 2) < (R - 0.5 * hm) ** 2)
    keep &= inside_body(X, Y, R, yc, W, H)
    pts = [np.c_[X[keep], Y[keep]]]
    th0 = np.arcsin(-yc / R)                       # arc from angle th0 to pi - th0 (y >= 0)
    arc_len = (np.pi - 2 * th0) * R
    na = max(8, int(np.ceil(arc_len / hm)))
    th = np.linspace(th0, np.pi - th0, na + 1)
    arc = np.c_[R * np.cos(th), yc + R * np.sin(th)]
    arc[[0, -1], 1] = 0.0
    pts.append(arc)
    P = np.concatenate(pts)
    P = np.unique(np.round(P / (1e-9 * hm)) * (1e-9 * hm), axis=0)
    tri = Delaunay(P).simplices
    c = P[tri].mean(axis=1)
    tri = tri[inside_body(c[:, 0], c[:, 1], R, yc, W, H)]
    used = np.unique(tri)
    remap = -np.ones(len(P), int)
    remap[used] = np.arange(used.size)
    mesh = MeshTri(P[used].T.copy(), remap[tri].T.copy())
    cen = mesh.p[:, mesh.t].mean(axis=1)
    drop = cen[1] > 0.0
    return mesh, drop


def transient_heat(mesh, rc, k, T0, t_end, nsteps, probe_xy=None):
    """Element-wise rho*c, k, T0 (arrays over elements). Returns (nodal T at t_end, T at probes)."""
    basis = Basis(mesh, ElementTriP1())
    b0 = basis.with_element(ElementTriP0())
    rcf = b0.interpolate(rc)
    kf = b0.interpolate(k)
    T0f = b0.interpolate(T0)

    @BilinearForm
    def mass(u, v, w):
        return w["rc"] * u * v

    @BilinearForm
    def stiff(u, v, w):
        return w["k"] * dot(grad(u), grad(v))

    @LinearForm
    def load(v, w):
        return w["rc"] * w["T0"] * v

    M = asm(mass, basis, rc=rcf).tocsc()
    K = asm(stiff, basis, k=kf).tocsc()
    u = splu(M).solve(asm(load, basis, rc=rcf, T0=T0f))
    dt = t_end / nsteps
    be = splu((M + dt * K).tocsc())
    u_prev, u = u, be.solve(M @ u)                  # backward Euler start
    bdf2 = splu((1.5 * M + dt * K).tocsc())
    for _ in range(nsteps - 1):
        u_prev, u = u, bdf2.solve(M @ (2.0 * u - 0.5 * u_prev))
    vals = None
    if probe_xy is not None:
        vals = basis.probes(np.asarray(probe_xy).T) @ u
    return u, vals, basis


def body_energy(basis, rc, u):
    """Integral of rho c T over the body, J/m (for the energy check of the reference)."""
    b0 = basis.with_element(ElementTriP0())

    @LinearForm
    def e(v, w):
        return w["rc"] * w["u"] * v

    return float(asm(e, basis, rc=b0.interpolate(rc), u=basis.interpolate(u)).sum())


def slab_sine(dim, L, rho_c, k, amp, t_end, n, nsteps):
    """Sine mode in the slab/square [0, L]^dim with T - T_w = 0 on the boundary (P1, BDF2).
    Returns (relative RMS nodal error against the exact decay, nodes)."""
    from skfem import MeshLine, MeshTri, condense, solve
    if dim == 1:
        mesh = MeshLine(np.linspace(0.0, L, n + 1))
        from skfem import ElementLineP1 as E
    else:
        g = np.linspace(0.0, L, n + 1)
        mesh = MeshTri.init_tensor(g, g)
        E = ElementTriP1
    basis = Basis(mesh, E())

    @BilinearForm
    def mass(u, v, w):
        return rho_c * u * v

    @BilinearForm
    def stiff(u, v, w):
        return k * dot(grad(u), grad(v))

    M = asm(mass, basis)
    K = asm(stiff, basis)
    X = mesh.p
    mode = np.prod(np.sin(np.pi * X / L), axis=0)
    u = amp * mode
    D = basis.get_dofs().all()
    I = basis.complement_dofs(D)
    dt = t_end / nsteps
    A1 = (M + dt * K)[I][:, I].tocsc()
    A2 = (1.5 * M + dt * K)[I][:, I].tocsc()
    M_I = M[I][:, I]
    be, bdf2 = splu(A1), splu(A2)
    u_prev = u.copy()
    u = np.zeros_like(u)
    u[I] = be.solve(M_I @ u_prev[I])
    for _ in range(nsteps - 1):
        new = np.zeros_like(u)
        new[I] = bdf2.solve(M_I @ (2.0 * u[I] - 0.5 * u_prev[I]))
        u_prev, u = u, new
    alpha = k / rho_c
    exact = amp * mode * np.exp(-dim * np.pi ** 2 * alpha * t_end / L ** 2)
    return float(np.sqrt(np.mean((u - exact) ** 2)) / amp), mesh.p.shape[1]
