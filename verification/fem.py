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

Stefan references (sharp melting point, phase-dependent k and c, no stored solutions):
``enthalpy_fem``: the enthalpy-Kirchhoff scheme (Elliott 1987; Alexiades & Solomon 1993) with lumped
nodal energies (:class:`EnthalpyLaw`), P1 Kirchhoff potentials, BDF2 and Newton (S3, 1D).
``stefan_fem``: the same flux with nodal temperatures as unknowns and the latent heat integrated
exactly over each element (:func:`liquid_fraction_p1`): the front sweeps through elements instead
of jumping node to node, so its error is a smooth O(h) that Richardson extrapolation removes (S4).
``refined_disc_mesh``: nested refinements of the disc-on-block mesh for that extrapolation.
Both raise :class:`NewtonError` when a step's Newton iteration does not converge.
"""
from __future__ import annotations

import numpy as np
from numba import njit
from scipy.linalg import solve_banded
from scipy.sparse import csc_matrix, identity
from scipy.sparse.linalg import LinearOperator, gmres, splu
from scipy.spatial import Delaunay
from skfem import Basis, BilinearForm, ElementTriP0, ElementTriP1, LinearForm, MeshTri, asm
from skfem.helpers import dot, grad


def inside_body(x, y, R, yc, W, H, tol=0.0, half=False):
    block = (np.abs(x) <= W / 2 + tol) & (y <= tol) & (y >= -H - tol)
    disc = (y >= -tol) & (x ** 2 + (y - yc) ** 2 <= (R + tol) ** 2)
    body = block | disc
    return body & (x >= -tol) if half else body


def disc_on_block_mesh(R, yc, W, H, hm, half=False, jitter=0.0, seed=0):
    """``half``: only x >= 0 (the symmetry plane x = 0 is then an insulated, natural boundary).
    ``jitter``: the grid points off the block's faces, the symmetry plane and the contact plane
    y = 0 are moved by up to ``jitter`` * hm in each coordinate (seeded), so that a front does not
    cross whole rows of nodes at once (on the square grid it does, and the enthalpy plateau then
    makes a coherent one-row staircase of the solid fraction)."""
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
    if jitter:
        rng = np.random.default_rng(seed)
        tol = 1e-9 * hm
        on_line = (np.abs(Y) < tol) | (np.abs(Y + H) < tol) | (np.abs(np.abs(X) - W / 2) < tol) | (np.abs(X) < tol)
        dX, dY = rng.uniform(-jitter, jitter, (2, X.size)) * hm
        X = X + np.where(on_line, 0.0, dX)
        Y = Y + np.where(on_line, 0.0, dY)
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
    ys = mesh.p[1, mesh.t]
    if np.any((ys.max(axis=0) > 1e-9 * hm) & (ys.min(axis=0) < -1e-9 * hm)):
        raise RuntimeError("disc_on_block_mesh: an element straddles the contact plane y = 0")
    return mesh, drop


def half_disc_mesh(R, n):
    """Triangulation of the half disc x >= 0, x^2 + y^2 <= R^2 (a sphere's (r, z) section): a square
    grid of spacing R / n inside, n pi points on the arc, Delaunay, triangles with their centroid outside
    dropped."""
    hm = R / n
    g = np.arange(0, n + 1) * hm
    X, Y = np.meshgrid(g, np.r_[-g[::-1], g[1:]], indexing="ij")
    X, Y = X.ravel(), Y.ravel()
    keep = X ** 2 + Y ** 2 < (R - 0.5 * hm) ** 2
    na = int(np.ceil(np.pi * R / hm))
    th = np.linspace(-np.pi / 2, np.pi / 2, na + 1)
    arc = np.c_[R * np.cos(th), R * np.sin(th)]
    arc[[0, -1], 0] = 0.0
    P = np.r_[np.c_[X[keep], Y[keep]], arc]
    tri = Delaunay(P).simplices
    c = P[tri].mean(axis=1)
    tri = tri[(c[:, 0] ** 2 + c[:, 1] ** 2 < R ** 2) & (c[:, 0] > 0)]
    return MeshTri(P.T.copy(), tri.T.copy())


def refined_disc_mesh(mesh, R, yc, times=1):
    """Uniform refinement (each triangle into four) of a :func:`disc_on_block_mesh` mesh, the new
    nodes on the drop's arc moved radially onto the circle, so the levels are nested and the shapes of
    the elements repeat: the error expansion in h that Richardson extrapolation needs.  Returns
    (mesh, drop-element mask)."""
    for _ in range(times):
        h = float(np.max(np.linalg.norm(mesh.p[:, mesh.facets[0]] - mesh.p[:, mesh.facets[1]], axis=0)))
        old = mesh.p.shape[1]
        mesh = mesh.refined()
        bnd = mesh.boundary_nodes()
        bnd = bnd[bnd >= old]                          # new boundary nodes (edge midpoints)
        d = mesh.p[:, bnd] - np.array([[0.0], [yc]])
        r = np.linalg.norm(d, axis=0)
        arc = (mesh.p[1, bnd] > 1e-9 * R) & (r > R - 0.5 * h) & (mesh.p[0, bnd] > 1e-9 * R)
        p = mesh.p.copy()
        p[:, bnd[arc]] = np.array([[0.0], [yc]]) + d[:, arc] * (R / r[arc])
        mesh = MeshTri(p, mesh.t)
    cen = mesh.p[:, mesh.t].mean(axis=1)
    return mesh, cen[1] > 0.0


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


class NewtonError(RuntimeError):
    """The Newton iteration of an enthalpy step did not converge (names the step, time, residual)."""


class EnthalpyLaw:
    """Lumped-mass enthalpy law at the nodes of a mesh whose elements carry materials, and the
    materials' Kirchhoff potentials.

    Node i holds the energy E_i = sum_a W_ai e_a(T_i), with W_ai = rho_a * (integral of phi_i over
    the elements of material a) and e_a the sharp (zero mushy range) law of material a, from 0 K:
    c_s T below T_m, a plateau of height L at T_m, then T_m + (e - c_s T_m - L) / c_l above (the
    SPH's ``enthalpy`` model).  E(T) is increasing and piecewise linear; its inverse T(E), the slope
    dT/dE (0 on a plateau) and each material's liquid fraction are computed segment by segment,
    vectorised over the nodes.

    Kirchhoff potential of material a: u_a(T) = integral_0^T k_a, k_a = k_s below T_m and k_l above:
    u_a = k_s T for T <= T_m, k_s T_m + k_l (T - T_m) above (continuous, piecewise linear), so that
    div(k grad T) = div grad u_a inside material a, with the flux exact across the front.
    """

    def __init__(self, W, cs, cl, Tm, L, ks=None, kl=None):
        self.W = np.asarray(W, float)                   # (nodes, nmat)
        self.cs, self.cl, self.Tm, self.L = (np.asarray(a, float) for a in (cs, cl, Tm, L))
        self.ks = np.ones_like(self.cs) if ks is None else np.asarray(ks, float)
        self.kl = self.ks.copy() if kl is None else np.asarray(kl, float)
        order = np.argsort(self.Tm)
        n = self.W.shape[0]
        # breakpoints: for each material in T_m order, the energy at the start and end of its plateau
        slope = self.W @ self.cs                        # (nodes,)
        E = np.zeros(n)
        T = 0.0
        self.segments = []                              # (T_start, E_start, slope, E_plateau_start, mat)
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

    def _tables(self):
        if not hasattr(self, "_tab"):
            segs = self.segments
            n = self.W.shape[0]
            ns = len(segs)
            self._tab = (np.array([g[0] for g in segs], float), np.array([g[1] for g in segs]).reshape(ns, n),
                         np.array([g[2] for g in segs]).reshape(ns, n), np.array([g[3] for g in segs]).reshape(ns, n),
                         np.array([g[4] for g in segs], np.int64), np.ascontiguousarray(self.W * self.L),
                         float(self.tail[0]), self.tail[1], self.tail[2])
        return self._tab

    def state(self, E):
        """(T, dT/dE, liquid fraction per material (nodes, nmat))."""
        n = E.shape[0]
        T = np.empty(n)
        d = np.empty(n)
        f = np.zeros((n, self.W.shape[1]))
        _law_state(np.ascontiguousarray(E, float), *self._tables(), self.Tm, T, d, f)
        return T, d, f

    def kirchhoff(self, T):
        """(u_a(T), du_a/dT) at the nodes, each (nodes, nmat).  The slope is k_s below T_m and k_l
        at and above it (at T = T_m a node is on its plateau, where dT/dE = 0, or on the liquid side)."""
        T = np.ascontiguousarray(T, float)
        U = np.empty((T.size, self.W.shape[1]))
        S = np.empty_like(U)
        _kirchhoff(T, self.ks, self.kl, self.Tm, U, S)
        return U, S


@njit(cache=True)
def _law_state(E, segT0, segE0, segS, segEp, segMat, WL, tT0, tE0, tS, Tm, T, d, f):
    n = E.size
    for i in range(n):
        e = E[i]
        done = False
        for g in range(segT0.size):
            if e < segEp[g, i]:
                T[i] = segT0[g] + (e - segE0[g, i]) / segS[g, i]
                d[i] = 1.0 / segS[g, i]
                done = True
                break
            a = segMat[g]
            top = segEp[g, i] + WL[i, a]
            if e < top:
                T[i] = Tm[a]
                d[i] = 0.0
                f[i, a] = (e - segEp[g, i]) / WL[i, a]
                done = True
                break
            f[i, a] = 1.0
        if not done:
            T[i] = tT0 + (e - tE0[i]) / tS[i]
            d[i] = 1.0 / tS[i]


@njit(cache=True)
def _kirchhoff(T, ks, kl, Tm, U, S):
    for i in range(T.size):
        for a in range(ks.size):
            if T[i] < Tm[a]:
                U[i, a] = ks[a] * T[i]
                S[i, a] = ks[a]
            else:
                U[i, a] = ks[a] * Tm[a] + kl[a] * (T[i] - Tm[a])
                S[i, a] = kl[a]


NodalEnthalpy = EnthalpyLaw          # the former name


def material_energy(m, T, liquid=1.0):
    """Specific energy e(T) of one material under the sharp enthalpy law (J/kg, from 0 K)."""
    T = np.asarray(T, float)
    cs = m.heat_capacity
    cl = m.heat_capacity_liquid or cs
    if not m.melting_temperature:
        return cs * T
    Tm, L = m.melting_temperature, m.latent_heat or 0.0
    return np.where(T < Tm, cs * T, np.where(T > Tm, cs * Tm + L + cl * (T - Tm), cs * Tm + liquid * L))


def time_grid(t_end, nsteps, samples=(), grading=1.0):
    """Step times 0 = t_0 < ... < t_N = t_end: t_j = t_end (j/N)^grading (grading > 1 packs steps
    towards t = 0, where a discontinuous start makes the solution least smooth in time), with the
    sample times inserted (the grid point nearest a sample is dropped when closer than half a step)."""
    t = t_end * (np.arange(nsteps + 1) / nsteps) ** grading
    s = np.array(sorted(x for x in samples if 0.0 < x < t_end * (1 - 1e-12)))
    if s.size:
        keep = np.ones(t.size, bool)
        loc = np.gradient(t)
        for si in s:
            j = int(np.argmin(np.abs(t - si)))
            if 0 < j < t.size - 1 and abs(t[j] - si) < 0.5 * loc[j]:
                keep[j] = False
        t = np.union1d(t[keep], s)
    return t


class _Jacobian:
    """J = (a0/dt) I + sum_a K_a diag(k_a dT/dE) on the free nodes, on a fixed CSC pattern.

    The entries depend only on which linear piece of the law each node sits on (dT/dE and the
    Kirchhoff slopes are piecewise constant), so a factorisation stays exact until nodes change
    piece.  A solve uses the factorisation held when its column scales are those it was made with;
    when few columns changed, GMRES preconditioned by the held factorisation (converges in about one
    iteration per changed column); otherwise it refactorises (SuperLU, minimum degree on A^T + A).
    """

    def __init__(self, K_list, refactor_cols=8):
        n = K_list[0].shape[0]
        P = (sum(abs(K) for K in K_list) + identity(n)).tocsc()
        P.sort_indices()
        self.n = n
        self.indptr, self.indices = P.indptr, P.indices
        self.col = np.repeat(np.arange(n), np.diff(P.indptr))
        key = self.col.astype(np.int64) * n + self.indices
        self.diag = self.col == self.indices
        self.data_a = []
        for K in K_list:
            Kc = K.tocoo()
            pos = np.searchsorted(key, Kc.col.astype(np.int64) * n + Kc.row)
            d = np.zeros(key.size)
            np.add.at(d, pos, Kc.data)
            self.data_a.append(d)
        self.band = int(np.max(np.abs(self.indices - self.col))) if self.col.size else 0
        self.lu = None
        self.sig = None
        self.refactor_cols = refactor_cols
        self.factorisations = 0
        self.gmres_iterations = 0

    def matrix(self, diag, scales):
        return csc_matrix((self._data(diag, scales), self.indices, self.indptr), shape=(self.n, self.n))

    def _data(self, diag, scales):
        data = diag * self.diag.astype(float)
        for d, s in zip(self.data_a, scales):
            data = data + d * s[self.col]
        return data

    def solve(self, diag, scales, rhs):
        if self.band == 1:                  # 1D: tridiagonal, a banded solve
            ab = np.zeros((3, self.n))
            ab[1 + self.indices - self.col, self.col] = self._data(diag, scales)
            self.factorisations += 1
            return solve_banded((1, 1), ab, rhs)
        sig = np.concatenate([[diag], *scales])
        if self.lu is not None and self.sig.shape == sig.shape:
            changed = np.flatnonzero(self.sig != sig)
            if changed.size == 0:
                return self.lu.solve(rhs)
            if changed.size <= self.refactor_cols and self.sig[0] == sig[0]:
                J = self.matrix(diag, scales)
                M = LinearOperator(J.shape, matvec=self.lu.solve)
                count = [0]

                def cb(_):
                    count[0] += 1
                x, info = gmres(J, rhs, x0=self.lu.solve(rhs), rtol=1e-12, atol=0.0, restart=40, maxiter=1,
                                M=M, callback=cb, callback_type="pr_norm")
                self.gmres_iterations += count[0]
                if info == 0:
                    return x
        J = self.matrix(diag, scales)
        self.lu = splu(J, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.1, options={"SymmetricMode": True})
        self.sig = sig
        self.factorisations += 1
        return self.lu.solve(rhs)


def enthalpy_fem(mesh, element, mat_elem, materials, T0_elem, t_end, nsteps, dirichlet=None, samples=(),
                 callback=None, tol=1e-10, max_newton=40, time="bdf2", grading=1.0, stats=None, full_steps=12,
                 extrapolate=False):
    """Transient conduction with phase change, enthalpy-Kirchhoff form (Elliott 1987; Alexiades &
    Solomon 1993):  d(rho e)/dt = div grad u_a(T)  in each material a, with lumped (nodal) energies,
    P1 Kirchhoff potentials u_a(T_i) at the nodes and T continuous across material interfaces:

        dE_i/dt + sum_a sum_j K^a_ij u_a(T_j) = 0,   K^a_ij = integral over material a of grad phi_i . grad phi_j,

    so phase-dependent k (k_s, k_l) and c (c_s, c_l) are both exact in the law.  Time: ``time``
    'bdf2' (variable-step BDF2 after one backward-Euler step; second order, L-stable) or 'euler'
    (backward Euler), on the grid of :func:`time_grid` (``nsteps``, ``grading``, the ``samples``
    inserted).  Each step solves its nonlinear system by semismooth Newton on the free nodal
    energies (dT/dE jumps at the plateau ends): ``full_steps`` plain iterations, then with
    backtracking on |R| (guards against cycling), from the previous energies or, ``extrapolate``,
    their linear extrapolation; the Jacobian (a0/dt) I + sum_a K^a diag(k_a dT/dE) is kept
    factorised while nodes stay on their linear pieces (:class:`_Jacobian`; 1D: a banded solve).
    Newton converges in a few iterations while the front crosses less than about one element per
    step; a step whose Newton does not converge in ``max_newton`` iterations raises
    :class:`NewtonError` (step, time, step size, residual).

    ``materials``: objects with density, heat_capacity(_liquid), conductivity(_liquid),
    melting_temperature, latent_heat (SI).  ``T0_elem``: element-wise initial T; the nodal initial
    energies are the lumped projection of the element energies rho e_a(T0) (exact total energy; a
    melt at T_m is liquid).  ``dirichlet``: (node indices, values).  ``callback(t, T, f)`` is called
    at the times in ``samples``.  ``stats``: a dict to fill (steps, Newton iterations, largest
    per step, factorisations, GMRES iterations, energy at start and end).
    Returns (T, f, basis, Newton iterations in all, law).
    """
    basis = Basis(mesh, element)
    b0 = basis.with_element(ElementTriP0() if mesh.dim() == 2 else _p0_line())
    nmat = len(materials)
    mat_elem = np.asarray(mat_elem, int)
    T0_elem = np.broadcast_to(np.asarray(T0_elem, float), mat_elem.shape)

    @LinearForm
    def lump(v, w):
        return w["g"] * v

    @BilinearForm
    def stiff(u, v, w):
        return w["g"] * dot(grad(u), grad(v))

    W = np.zeros((basis.N, nmat))
    Ks = []
    e_elem = np.zeros(mat_elem.shape)
    for a, m in enumerate(materials):
        ind = (mat_elem == a).astype(float)
        indq = b0.interpolate(ind)
        W[:, a] = m.density * asm(lump, basis, g=indq)
        Ks.append(asm(stiff, basis, g=indq).tocsr())
        sel = mat_elem == a
        e_elem[sel] = m.density * material_energy(m, T0_elem[sel])
    law = EnthalpyLaw(W, [m.heat_capacity for m in materials],
                      [m.heat_capacity_liquid or m.heat_capacity for m in materials],
                      [m.melting_temperature if m.melting_temperature else np.inf for m in materials],
                      [m.latent_heat or 0.0 for m in materials],
                      [m.conductivity for m in materials],
                      [m.conductivity_liquid or m.conductivity for m in materials])
    E = asm(lump, basis, g=b0.interpolate(e_elem))          # lumped projection of rho e(T0)
    free = np.ones(basis.N, bool)
    TB = None
    if dirichlet is not None:
        idx, val = dirichlet
        free[idx] = False
        TB = (np.asarray(idx), np.asarray(val, float))
        Tfix = np.zeros(basis.N)
        Tfix[TB[0]] = TB[1]
        E[TB[0]] = law.energy(Tfix)[TB[0]]
    I = np.flatnonzero(free)
    jac = _Jacobian([K[I][:, I] for K in Ks])

    def evaluate(E):
        T, d, f = law.state(E)
        if TB is not None:
            T[TB[0]] = TB[1]
        U, kslope = law.kirchhoff(T)
        flux = sum(K @ U[:, a] for a, K in enumerate(Ks))[I]
        return T, d, f, flux, kslope

    grid = time_grid(t_end, nsteps, samples, grading)
    pending = sorted(samples)
    iters = 0
    worst = 0
    E0_total = float(E.sum())
    E_prev = None
    dt_prev = None
    for step in range(grid.size - 1):
        t = grid[step + 1]
        dt = t - grid[step]
        En = E[I].copy()
        if time == "bdf2" and E_prev is not None:
            om = dt / dt_prev
            a0 = (1 + 2 * om) / (1 + om)
            hist = (1 + om) * En - om * om / (1 + om) * E_prev
        else:
            a0, hist = 1.0, En
        EI = En + (dt / dt_prev) * (En - E_prev) if (extrapolate and E_prev is not None) else En.copy()
        for it in range(max_newton + 1):
            E[I] = EI
            T, d, _, flux, ks = evaluate(E)
            rate = (a0 * EI - hist) / dt
            R = rate + flux
            scale = np.abs(rate).max() + np.abs(flux).max() + 1e-300
            res = np.abs(R).max() / scale
            if res <= tol:
                break
            if it == max_newton:
                raise NewtonError(f"enthalpy FEM: Newton did not converge at step {step + 1} of {grid.size - 1} "
                                  f"(t = {t:.6g} s, dt = {dt:.3g} s) after {max_newton} iterations: relative "
                                  f"residual {res:.3g} > {tol:g}")
            iters += 1
            dI = d[I]
            delta = jac.solve(a0 / dt, [ks[I, a] * dI for a in range(nmat)], -R)
            if it < full_steps:               # plain semismooth Newton first: fastest where it converges
                EI = EI + delta
                continue
            lam = 1.0                         # then backtracking on |R| (guards against cycling)
            r0 = np.linalg.norm(R)
            for _ in range(30):
                E[I] = EI + lam * delta
                _, _, _, flux2, _ = evaluate(E)
                if np.linalg.norm((a0 * E[I] - hist) / dt + flux2) < r0:
                    break
                lam *= 0.5
            EI = E[I].copy()
        worst = max(worst, it)
        E[I] = EI
        E_prev, dt_prev = En, dt
        while pending and pending[0] <= t + 1e-9 * dt:
            Ts, _, fs = law.state(E)
            if TB is not None:
                Ts[TB[0]] = TB[1]
            if callback is not None:
                callback(pending[0], Ts, fs)
            pending.pop(0)
    T, _, f = law.state(E)
    if TB is not None:
        T[TB[0]] = TB[1]
    if stats is not None:
        stats.update({"steps": int(grid.size - 1), "newton": iters, "newton_max_per_step": worst,
                      "factorisations": jac.factorisations, "gmres_iterations": jac.gmres_iterations,
                      "energy_start": E0_total, "energy_end": float(E.sum()), "nodes": int(basis.N)})
    return T, f, basis, iters, law


def _p0_line():
    from skfem import ElementLineP0
    return ElementLineP0()


def _element_measure(mesh):
    p, t = mesh.p, mesh.t
    if mesh.dim() == 1:
        return np.abs(p[0, t[1]] - p[0, t[0]])
    a, b, c = p[:, t[0]], p[:, t[1]], p[:, t[2]]
    return 0.5 * np.abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]))


def liquid_fraction_p1(Tv, Tm):
    """Liquid (T > T_m) measure fraction of simplices on which T is linear, exactly, and its gradient
    with respect to the vertex temperatures.  ``Tv``: (d + 1, elements) vertex temperatures (d = 1, 2);
    ``Tm``: (elements,).  A vertex at exactly T_m counts as liquid (fraction continuous there).
    Returns (fraction (elements,), d fraction / d T_vertex (d + 1, elements))."""
    nv, ne = Tv.shape
    up = Tv >= Tm
    nup = up.sum(axis=0)
    frac = (nup == nv).astype(float)
    grad = np.zeros_like(Tv)
    if nv == 2:
        mix = (nup == 1)
        hi = np.where(up[0], 0, 1)
        lo = 1 - hi
        e = np.flatnonzero(mix)
        Th, Tl, tm = Tv[hi[e], e], Tv[lo[e], e], Tm[e]
        den = Th - Tl
        frac[e] = (Th - tm) / den
        grad[hi[e], e] = (tm - Tl) / den ** 2
        grad[lo[e], e] = (Th - tm) / den ** 2
        return frac, grad
    for k, sign in ((1, 1.0), (2, -1.0)):
        # k = 1: one vertex a liquid, frac = g; k = 2: one vertex a solid, frac = 1 - g, with
        # g = p^2 / (q r), p = |T_a - T_m|, q, r = |T_a - T_b|, |T_a - T_c|
        e = np.flatnonzero(nup == k)
        if e.size == 0:
            continue
        odd = up[:, e] if k == 1 else ~up[:, e]
        a = np.argmax(odd, axis=0)
        b = (a + 1) % 3
        c = (a + 2) % 3
        Ta, Tb, Tc = Tv[a, e], Tv[b, e], Tv[c, e]
        p, q, r = sign * (Ta - Tm[e]), sign * (Ta - Tb), sign * (Ta - Tc)
        g = p * p / (q * r)
        dg_da = sign * (2 * p / (q * r) - g / q - g / r)      # d g / d T_a
        dg_db = sign * g / q
        dg_dc = sign * g / r
        s = 1.0 if k == 1 else -1.0
        frac[e] = g if k == 1 else 1.0 - g
        grad[a, e] = s * dg_da
        grad[b, e] = s * dg_db
        grad[c, e] = s * dg_dc
    return frac, grad


class _Pattern:
    """A fixed CSC sparsity pattern (the union of the stiffness matrices' and the diagonal) with the
    stiffness matrices' entries aligned to it, so a Jacobian is assembled as one data array."""

    def __init__(self, K_list, pairs=None):
        n = K_list[0].shape[0]
        P = sum(abs(K) for K in K_list) + identity(n)
        if pairs is not None:                        # element pairs whose stiffness entry may be zero
            P = P + csc_matrix((np.ones(pairs[0].size), pairs), shape=(n, n))
        P = P.tocsc()
        P.sort_indices()
        self.n, self.nnz = n, P.nnz
        self.indptr, self.indices = P.indptr, P.indices
        self.col = np.repeat(np.arange(n), np.diff(P.indptr))
        self._key = self.col.astype(np.int64) * n + self.indices
        self.diag_pos = self.position(np.arange(n), np.arange(n))
        self.data_a = []
        for K in K_list:
            Kc = K.tocoo()
            self.data_a.append(np.bincount(self.position(Kc.row, Kc.col), weights=Kc.data, minlength=self.nnz))

    def position(self, row, col):
        key = np.asarray(col, np.int64) * self.n + np.asarray(row, np.int64)
        at = np.searchsorted(self._key, key)
        if np.any(self._key[np.minimum(at, self.nnz - 1)] != key):
            raise ValueError("entry outside the pattern")
        return at

    def matrix(self, data):
        return csc_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))


def stefan_fem(mesh, mat_elem, materials, T0_elem, t_end, nsteps, dirichlet=None, samples=(), callback=None,
               tol=1e-10, max_newton=40, full_steps=12, time="bdf2", grading=1.0, stats=None, gmres_max=20,
               axisymmetric=False):
    """Sharp-interface enthalpy FEM with the latent heat integrated exactly over each element.

    Unknowns: nodal temperatures, P1.  Energy of node i:

        E_i(T) = sum_a W_ai s_a(T_i) + sum_{elements e of a melting material, e containing i}
                 rho L |e| phi_e(T_h) / (d + 1),

    with W_ai the lumped masses of material a, s_a the sensible energy (c_s T below T_m,
    c_s T_m + c_l (T - T_m) above), and phi_e the liquid measure fraction of element e under the
    linear T_h (:func:`liquid_fraction_p1`, exact).  The latent heat of an element is released as
    the T_m isoline sweeps across it, not at a node at once, so the front moves smoothly through the
    mesh instead of node by node (no temperature plateau, no staircase).  Flux: the Kirchhoff form of
    :func:`enthalpy_fem` (P1 potentials u_a(T_i), exact phase-dependent k).  Time: variable-step BDF2
    (first step backward Euler) on :func:`time_grid`.  Each step: Newton on T with the exact
    Jacobian (a0/dt) dE/dT + sum_a K^a diag(k_a), plain first, then with backtracking;
    :class:`NewtonError` when it does not converge.  Initial state: nodal T chosen (Newton) so that
    each node's energy is the lumped projection of rho e_a(T0) of the element-wise initial field.

    ``axisymmetric``: the mesh is the (r, z) half-plane x = r >= 0 and every integral carries the ring
    weight 2 pi r (the r-weighted weak form of (1/r) d/dr (r k dT/dr) + d/dz (k dT/dz)): the lumped
    masses and the stiffness exactly (their integrands stay polynomial), the element measure as
    2 pi r_centroid |e| (exact for a triangle).  The axis r = 0 needs no condition (the weight
    vanishes there).  One approximation: an element's liquid fraction stays its area fraction of the
    linear T_h, not its r-weighted one; the two differ by O(h / r) on the elements the front crosses, a
    strip of width h, so the latent heat's error is O(h^2) globally and smooth in h.

    ``callback(t, T, phi)`` at the ``samples`` (phi: element liquid fractions).  Returns
    (T, phi, info) with info the lumped masses W (nodes, materials), element measures and stats.
    """
    basis = Basis(mesh, ElementTriP1() if mesh.dim() == 2 else _p1_line())
    b0 = basis.with_element(ElementTriP0() if mesh.dim() == 2 else _p0_line())
    nmat = len(materials)
    mat_elem = np.asarray(mat_elem, int)
    T0_elem = np.broadcast_to(np.asarray(T0_elem, float), mat_elem.shape)
    meas = _element_measure(mesh)
    nv = mesh.t.shape[0]
    if axisymmetric:
        if mesh.dim() != 2 or mesh.p[0].min() < -1e-12 * np.ptp(mesh.p[0]):
            raise ValueError("stefan_fem(axisymmetric=True) needs a 2D mesh of the half-plane r = x >= 0")
        meas = meas * 2.0 * np.pi * mesh.p[0, mesh.t].mean(axis=0)

    def ring(w):
        return 2.0 * np.pi * w.x[0] if axisymmetric else 1.0

    @LinearForm
    def lump(v, w):
        return w["g"] * v * ring(w)

    @BilinearForm
    def stiff(u, v, w):
        return w["g"] * dot(grad(u), grad(v)) * ring(w)

    W = np.zeros((basis.N, nmat))
    Ks = []
    e_elem = np.zeros(mat_elem.shape)
    for a, m in enumerate(materials):
        indq = b0.interpolate((mat_elem == a).astype(float))
        W[:, a] = m.density * asm(lump, basis, g=indq)
        Ks.append(asm(stiff, basis, g=indq).tocsr())
        sel = mat_elem == a
        e_elem[sel] = m.density * material_energy(m, T0_elem[sel])
    cs = np.array([m.heat_capacity for m in materials])
    cl = np.array([m.heat_capacity_liquid or m.heat_capacity for m in materials])
    Tm = np.array([m.melting_temperature if m.melting_temperature else np.inf for m in materials])
    Lh = np.array([m.latent_heat or 0.0 for m in materials])
    ks = np.array([m.conductivity for m in materials])
    kl = np.array([m.conductivity_liquid or m.conductivity for m in materials])
    rho = np.array([m.density for m in materials])
    kir = EnthalpyLaw(W, cs, cl, Tm, Lh, ks, kl)
    melt = np.isfinite(Tm[mat_elem]) & (Lh[mat_elem] > 0)
    el = np.flatnonzero(melt)
    Tm_e = Tm[mat_elem[el]]
    lat_w = rho[mat_elem[el]] * Lh[mat_elem[el]] * meas[el] / nv           # latent heat per vertex share
    tv = mesh.t[:, el]
    rows = np.repeat(tv, nv, axis=0).ravel()                                # (i, j) pairs of each element
    colsj = np.tile(tv, (nv, 1)).ravel()
    Tm_n = Tm[None, :]

    def sensible(T):
        Tc = np.minimum(T[:, None], Tm_n)
        s = cs * Tc + np.where(T[:, None] < Tm_n, 0.0, cl * (T[:, None] - Tm_n))
        ds = np.where(T[:, None] < Tm_n, cs, cl)
        return (W * s).sum(axis=1), (W * ds).sum(axis=1)

    def energy(T, jac=True):
        S, dS = sensible(T)
        phi, g = liquid_fraction_p1(T[tv], Tm_e)
        E = S + np.bincount(tv.ravel(), weights=np.tile(lat_w * phi, nv), minlength=T.size)
        if not jac:
            return E, phi
        vals = (g * lat_w)[None, :, :].repeat(nv, axis=0).reshape(nv * nv, -1)  # d E_i / d T_j = lat_w g_j
        return E, phi, dS, vals

    def full_phi(phi_el):
        out = np.zeros(mat_elem.size)
        out[el] = phi_el
        return out

    n = basis.N
    free = np.ones(n, bool)
    T = np.zeros(n)
    cnt = np.zeros(n)
    for v in mesh.t:
        np.add.at(T, v, T0_elem)
        np.add.at(cnt, v, 1.0)
    T /= cnt
    TB = None
    if dirichlet is not None:
        idx, val = dirichlet
        free[idx] = False
        TB = (np.asarray(idx), np.asarray(val, float))
        T[TB[0]] = TB[1]
    I = np.flatnonzero(free)
    pos = -np.ones(n, int)
    pos[I] = np.arange(I.size)
    keep = (pos[rows] >= 0) & (pos[colsj] >= 0)
    pat = _Pattern([K[I][:, I] for K in Ks], (pos[rows[keep]], pos[colsj[keep]]))
    lat_pos = pat.position(pos[rows[keep]], pos[colsj[keep]])          # element pairs -> pattern entries

    def jacobian(a0_dt, dS, vals, kslope):
        data = np.bincount(lat_pos, weights=vals.ravel()[keep], minlength=pat.nnz)
        data[pat.diag_pos] += dS[I]
        data *= a0_dt
        for d, a in zip(pat.data_a, range(nmat)):
            data += d * kslope[I, a][pat.col]
        return pat.matrix(data)

    # initial state: E(T) = E_target (lumped projection of the element energies)
    E_target = asm(lump, basis, g=b0.interpolate(e_elem))
    if TB is not None:
        E_target[TB[0]] = energy(T, jac=False)[0][TB[0]]
    for it in range(max_newton + 1):
        E, phi, dS, vals = energy(T)
        R = (E - E_target)[I]
        res = np.abs(R).max() / np.abs(E_target[I]).max()
        if res <= 1e-13:
            break
        if it == max_newton:
            raise NewtonError(f"stefan_fem: initial state did not converge (relative residual {res:.3g})")
        J = jacobian(1.0, dS, vals, np.zeros((n, nmat)))
        T[I] -= splu(J, permc_spec="MMD_AT_PLUS_A").solve(R)

    def residual(T, a0, hist, dt):
        E, phi = energy(T, jac=False)
        U, _ = kir.kirchhoff(T)
        flux = sum(K @ U[:, a] for a, K in enumerate(Ks))[I]
        rate = (a0 * E[I] - hist) / dt
        return rate + flux, rate, flux

    grid = time_grid(t_end, nsteps, samples, grading)
    pending = sorted(samples)
    E, phi = energy(T, jac=False)
    E0_total = float(E.sum())
    iters = worst = n_fact = n_gmres = 0
    E_prev = dt_prev = T_prev = lu = None
    for step in range(grid.size - 1):
        t = grid[step + 1]
        dt = t - grid[step]
        En = E[I].copy()
        if time == "bdf2" and E_prev is not None:
            om = dt / dt_prev
            a0 = (1 + 2 * om) / (1 + om)
            hist = (1 + om) * En - om * om / (1 + om) * E_prev
            Tn = T.copy()
            T[I] = T[I] + om * (T[I] - T_prev[I])                    # extrapolated first guess
            T_prev = Tn
        else:
            a0, hist = 1.0, En
            T_prev = T.copy()
        for it in range(max_newton + 1):
            R, rate, flux = residual(T, a0, hist, dt)
            res = np.abs(R).max() / (np.abs(rate).max() + np.abs(flux).max() + 1e-300)
            if res <= tol:
                break
            if it == max_newton:
                raise NewtonError(f"stefan_fem: Newton did not converge at step {step + 1} of {grid.size - 1} "
                                  f"(t = {t:.6g} s, dt = {dt:.3g} s) after {max_newton} iterations: relative "
                                  f"residual {res:.3g} > {tol:g}")
            iters += 1
            _, _, dS, vals = energy(T)
            _, kslope = kir.kirchhoff(T)
            J = jacobian(a0 / dt, dS, vals, kslope)
            delta = None
            if lu is not None:                 # a held factorisation preconditions GMRES
                count = [0]
                x, fl = gmres(J, -R, x0=lu.solve(-R), rtol=1e-10, atol=0.0, restart=gmres_max, maxiter=1,
                              M=LinearOperator(J.shape, matvec=lu.solve),
                              callback=lambda _: count.__setitem__(0, count[0] + 1), callback_type="pr_norm")
                n_gmres += count[0]
                if fl == 0:
                    delta = x
            if delta is None:                  # refactorise (diagonal pivots: the Jacobian is diagonally dominant)
                lu = splu(J, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
                n_fact += 1
                delta = lu.solve(-R)
            if it < full_steps:
                T[I] += delta
                continue
            lam, r0, T0v = 1.0, np.linalg.norm(R), T[I].copy()
            for _ in range(30):
                T[I] = T0v + lam * delta
                if np.linalg.norm(residual(T, a0, hist, dt)[0]) < r0:
                    break
                lam *= 0.5
        worst = max(worst, it)
        E, phi = energy(T, jac=False)
        E_prev, dt_prev = En, dt
        while pending and pending[0] <= t + 1e-9 * dt:
            if callback is not None:
                callback(pending[0], T.copy(), full_phi(phi))
            pending.pop(0)
    info = {"W": W, "measure": meas, "basis": basis, "steps": int(grid.size - 1), "newton": iters,
            "newton_max_per_step": worst, "factorisations": n_fact, "gmres_iterations": n_gmres, "energy_start": E0_total, "energy_end": float(E.sum()), "nodes": int(n)}
    if stats is not None:
        stats.update({k: v for k, v in info.items() if k not in ("W", "measure", "basis")})
    return T, full_phi(phi), info


def _p1_line():
    from skfem import ElementLineP1
    return ElementLineP1()
