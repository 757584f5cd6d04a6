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


def inside_body(x, y, R, yc, W, H, tol=0.0, half=False):
    block = (np.abs(x) <= W / 2 + tol) & (y <= tol) & (y >= -H - tol)
    disc = (y >= -tol) & (x ** 2 + (y - yc) ** 2 <= (R + tol) ** 2)
    body = block | disc
    return body & (x >= -tol) if half else body


def disc_on_block_mesh(R, yc, W, H, hm, half=False):
    """``half``: only x >= 0 (the symmetry plane x = 0 is then an insulated, natural boundary)."""
    nx = int(round(W / hm))
    ny = int(round(H / hm))
    gx = np.linspace(-W / 2, W / 2, nx + 1)
    if half:
        gx = gx[gx >= -1e-12 * W]
    gy_b = np.linspace(-H, 0.0, ny + 1)
    top = yc + R
    nt = int(np.ceil(top / (W / nx)))
    gy_d = np.arange(1, nt + 1) * (W / nx)
    X, Y = np.meshgrid(gx, np.concatenate([gy_b, gy_d]), indexing="ij")
    X, Y = X.ravel(), Y.ravel()
    keep = (Y <= 0) | ((X ** 2 + (Y - yc) ** 2) < (R - 0.5 * hm) ** 2)
    keep &= inside_body(X, Y, R, yc, W, H, half=half)
    pts = [np.c_[X[keep], Y[keep]]]
    th0 = np.arcsin(-yc / R)                       # arc from angle th0 to pi - th0 (y >= 0)
    arc_len = (np.pi - 2 * th0) * R
    na = max(8, int(np.ceil(arc_len / hm)))
    th = np.linspace(th0, np.pi - th0, na + 1)
    if half:
        th = np.linspace(th0, np.pi / 2, na // 2 + 1)
    arc = np.c_[R * np.cos(th), yc + R * np.sin(th)]
    arc[0, 1] = 0.0
    if half:
        arc[-1, 0] = 0.0
    else:
        arc[-1, 1] = 0.0
    pts.append(arc)
    P = np.concatenate(pts)
    P = np.unique(np.round(P / (1e-9 * hm)) * (1e-9 * hm), axis=0)
    tri = Delaunay(P).simplices
    c = P[tri].mean(axis=1)
    tri = tri[inside_body(c[:, 0], c[:, 1], R, yc, W, H, half=half)]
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
    from skfem import MeshLine, MeshTri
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


class NodalEnthalpy:
    """Lumped-mass enthalpy law at the nodes of a mesh whose elements carry materials.

    Node i holds the energy E_i = sum_a W_ai e_a(T_i), with W_ai = rho_a * (integral of phi_i over
    the elements of material a) and e_a the sharp (zero mushy range) law of material a: c_s T below
    T_m, a plateau of height L at T_m, then c_l.  E(T) is increasing and piecewise linear; its
    inverse T(E), the slope dT/dE (0 on a plateau) and each material's liquid fraction are computed
    segment by segment, vectorised over the nodes.
    """

    def __init__(self, W, cs, cl, Tm, L):
        self.W = np.asarray(W, float)                   # (nodes, nmat)
        self.cs, self.cl, self.Tm, self.L = (np.asarray(a, float) for a in (cs, cl, Tm, L))
        order = np.argsort(self.Tm)
        n = self.W.shape[0]
        # breakpoints: for each material in T_m order, the energy at the start and end of its plateau
        slope = self.W @ self.cs                        # (nodes,)
        E = np.zeros(n)
        T = 0.0
        self.segments = []                              # (T_start, E_start, slope, E_plateau_end, mat)
        for a in order:
            if not np.isfinite(self.Tm[a]):
                continue
            E_start_plateau = E + slope * (self.Tm[a] - T)
            self.segments.append((T, E.copy(), slope.copy(), E_start_plateau, a))
            E = E_start_plateau + self.W[:, a] * self.L[a]
            T = self.Tm[a]
            slope = slope + self.W[:, a] * (self.cl[a] - self.cs[a])
        self.tail = (T, E, slope)

    def energy(self, T, liquid=1.0):
        """E from T (a node exactly at a T_m takes liquid fraction ``liquid`` of that plateau)."""
        T = np.broadcast_to(np.asarray(T, float), (self.W.shape[0],))
        out = np.empty_like(T)
        done = np.zeros(T.shape, bool)
        for T0, E0, s, Ep, a in self.segments:
            below = ~done & (T < self.Tm[a])
            out[below] = (E0 + s * (T - T0))[below]
            at = ~done & (T == self.Tm[a])
            out[at] = (Ep + liquid * self.W[:, a] * self.L[a])[at]
            done |= below | at
        T0, E0, s = self.tail
        out[~done] = (E0 + s * (T - T0))[~done]
        return out

    def state(self, E):
        """(T, dT/dE, liquid fraction per material (nodes, nmat))."""
        n = E.shape[0]
        T = np.empty(n)
        d = np.empty(n)
        f = np.zeros((n, self.W.shape[1]))
        done = np.zeros(n, bool)
        for T0, E0, s, Ep, a in self.segments:
            sens = ~done & (E < Ep)
            T[sens] = T0 + (E[sens] - E0[sens]) / s[sens]
            d[sens] = 1.0 / s[sens]
            done |= sens
            top = Ep + self.W[:, a] * self.L[a]
            plat = ~done & (E < top)
            T[plat] = self.Tm[a]
            d[plat] = 0.0
            with np.errstate(invalid="ignore", divide="ignore"):
                f[plat, a] = (E[plat] - Ep[plat]) / (self.W[plat, a] * self.L[a])
            done |= plat
            f[~done, a] = 1.0
        T0, E0, s = self.tail
        rest = ~done
        T[rest] = T0 + (E[rest] - E0[rest]) / s[rest]
        d[rest] = 1.0 / s[rest]
        return T, d, f


def enthalpy_fem(mesh, element, mat_elem, materials, T0_elem, t_end, nsteps, dirichlet=None, samples=(),
                 callback=None, tol=1e-10, max_newton=60):
    """Transient conduction with phase change: lumped mass, sharp enthalpy law, backward Euler in
    time and a Newton iteration per step on the nodal energies (semismooth: dT/dE jumps at the
    plateau ends; the step is halved by line search when the residual does not fall).

    ``materials``: list of objects with density, heat_capacity(_liquid), conductivity,
    melting_temperature, latent_heat (SI); conductivity is the solid one in both phases (the cases
    here have k_s = k_l).  ``T0_elem``: element-wise initial T; nodal T0 is the element average of
    its neighbours, a melt at T_m is liquid.  ``dirichlet``: (node indices, values).
    ``callback(t, T, f)`` is called at the times in ``samples``.
    Returns (T, f, basis, newton iterations in all).
    """
    from scipy.sparse import diags
    basis = Basis(mesh, element)
    b0 = basis.with_element(ElementTriP0()) if mesh.dim() == 2 else None
    nmat = len(materials)
    W = np.zeros((basis.N, nmat))
    for a, m in enumerate(materials):
        ind = (mat_elem == a).astype(float)

        @LinearForm
        def lump(v, w):
            return w["ind"] * v
        indf = b0.interpolate(ind) if b0 is not None else basis.with_element(_p0_line()).interpolate(ind)
        W[:, a] = m.density * asm(lump, basis, ind=indf)
    kf = np.array([m.conductivity for m in materials])[mat_elem]
    kq = b0.interpolate(kf) if b0 is not None else basis.with_element(_p0_line()).interpolate(kf)

    @BilinearForm
    def stiff(u, v, w):
        return w["k"] * dot(grad(u), grad(v))

    K = asm(stiff, basis, k=kq).tocsr()
    law = NodalEnthalpy(W, [m.heat_capacity for m in materials],
                        [m.heat_capacity_liquid or m.heat_capacity for m in materials],
                        [m.melting_temperature if m.melting_temperature else np.inf for m in materials],
                        [m.latent_heat or 0.0 for m in materials])
    # nodal initial temperature: the mass-weighted mean of the adjacent elements' values
    Tn = np.zeros(basis.N)
    cnt = np.zeros(basis.N)
    for v in mesh.t:
        np.add.at(Tn, v, T0_elem)
        np.add.at(cnt, v, 1.0)
    Tn /= cnt
    free = np.ones(basis.N, bool)
    if dirichlet is not None:
        idx, val = dirichlet
        Tn[idx] = val
        free[idx] = False
    E = law.energy(Tn, liquid=1.0)
    I = np.flatnonzero(free)
    B = np.flatnonzero(~free)
    K_II = K[I][:, I].tocsc()
    KB = K[I][:, B] @ Tn[B] if B.size else 0.0
    dt = t_end / nsteps
    samples = sorted(samples)
    iters = 0
    t = 0.0
    from scipy.sparse.linalg import spsolve
    for step in range(nsteps):
        En = E[I].copy()
        EI = En.copy()
        for it in range(max_newton):
            E[I] = EI
            T, d, _ = law.state(E)
            R = (EI - En) / dt + K_II @ T[I] + KB
            scale = np.abs(EI - En).max() / dt + np.abs(K_II @ T[I]).max() + 1e-300
            if np.abs(R).max() <= tol * scale:
                break
            iters += 1
            J = (diags(np.full(I.size, 1.0 / dt)) + K_II @ diags(d[I])).tocsc()
            delta = spsolve(J, -R)
            lam = 1.0
            r0 = np.linalg.norm(R)
            for _ in range(20):
                E[I] = EI + lam * delta
                T2, _, _ = law.state(E)
                R2 = (E[I] - En) / dt + K_II @ T2[I] + KB
                if np.linalg.norm(R2) < r0:
                    break
                lam *= 0.5
            EI = E[I].copy()
        E[I] = EI
        t = (step + 1) * dt
        while samples and samples[0] <= t + 1e-12 * t_end:
            Ts, _, fs = law.state(E)
            if callback is not None:
                callback(samples.pop(0), Ts, fs)
            else:
                samples.pop(0)
    T, _, f = law.state(E)
    return T, f, basis, iters, law


def _p0_line():
    from skfem import ElementLineP0
    return ElementLineP0()
