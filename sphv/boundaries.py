"""Boundaries: periodic axes (minimum image, in the neighbour search and pair loops), free surfaces
(nothing: the pairwise operators then exchange no heat across them, an insulated surface), and
planar walls made of mirror ghost particles.

A wall at ``x[axis] = position`` mirrors every particle within the kernel support of it.  The
ghost's temperature is

    dirichlet:  T_g = 2 T_w - T_src      (antisymmetric: T = T_w on the wall, to second order)
    insulated:  T_g = T_src              (symmetric: zero normal gradient)

and a temperature-gradient vector at the ghost is the source's with the normal component kept
(dirichlet) or flipped (insulated), the tangential ones flipped (dirichlet) or kept (insulated).
Walls are applied one after the other to real particles and earlier ghosts, so corners get their
ghosts-of-ghosts; every ghost is stored relative to its real root as T_g = a T_root + b.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from .errors import InputError
from .particles import Particles


@dataclass(frozen=True)
class Wall:
    axis: int
    position: float
    side: str               # 'lo' (particles at x > position) or 'hi' (x < position)
    kind: str               # 'dirichlet' or 'insulated'
    value: float = 0.0      # wall temperature, K (dirichlet)

    def __post_init__(self):
        if self.kind not in ("dirichlet", "insulated"):
            raise InputError(f"unknown wall kind '{self.kind}'", key="kind", expected="dirichlet or insulated")
        if self.side not in ("lo", "hi"):
            raise InputError(f"unknown wall side '{self.side}'", key="side", expected="lo or hi")


@dataclass
class GhostMap:
    src: np.ndarray      # (ng,) real root of each ghost
    a: np.ndarray        # (ng,) T_g = a T_src + b
    b: np.ndarray
    vsign: np.ndarray    # (ng, 3) sign of each component of a gradient vector

    @property
    def n(self) -> int:
        return self.src.size


def add_ghosts(p: Particles, walls: list[Wall], radius: float) -> Particles:
    """A new Particles with mirror ghosts behind ``walls`` for kernel support ``radius``."""
    nr = p.n_real
    x = p.fields["x"][:nr]
    pos = [x]
    src = [np.arange(nr)]
    a = [np.ones(nr)]
    b = [np.zeros(nr)]
    vs = [np.ones((nr, 3))]
    for w in walls:
        X = np.concatenate(pos)
        d = X[:, w.axis] - w.position
        inside = d >= 0 if w.side == "lo" else d <= 0
        near = inside & (np.abs(d) < radius)
        xg = X[near].copy()
        xg[:, w.axis] = 2.0 * w.position - xg[:, w.axis]
        A = np.concatenate(a)[near]
        B = np.concatenate(b)[near]
        V = np.concatenate(vs)[near].copy()
        if w.kind == "dirichlet":
            A, B = -A, 2.0 * w.value - B
            V = -V
            V[:, w.axis] *= -1.0
        else:
            V[:, w.axis] *= -1.0
        pos.append(xg)
        src.append(np.concatenate(src)[near])
        a.append(A)
        b.append(B)
        vs.append(V)
    gm = GhostMap(np.concatenate(src[1:]).astype(np.int64) if len(src) > 1 else np.zeros(0, np.int64),
                  np.concatenate(a[1:]) if len(a) > 1 else np.zeros(0),
                  np.concatenate(b[1:]) if len(b) > 1 else np.zeros(0),
                  np.concatenate(vs[1:]) if len(vs) > 1 else np.zeros((0, 3)))
    fields = {}
    for k, v in p.fields.items():
        vr = v[:nr]
        fields[k] = np.concatenate([vr, vr[gm.src]]) if k != "x" else np.concatenate(pos)
    return Particles(p.dim, fields, nr, gm, list(p.materials))


def update_scalar(p: Particles, name: str, mirrored: bool) -> None:
    """Refresh a scalar field at the ghosts: the wall rule (``mirrored``, for T) or a plain copy."""
    g = p.ghosts
    if g is None or g.n == 0:
        return
    f = p.fields[name]
    nr = p.n_real
    if mirrored:
        f[nr:] = g.a * f[g.src] + g.b
    else:
        f[nr:] = f[g.src]


def update_gradient(p: Particles, name: str) -> None:
    """Refresh a temperature-gradient-like (n, 3) field at the ghosts."""
    g = p.ghosts
    if g is None or g.n == 0:
        return
    f = p.fields[name]
    f[p.n_real:] = g.vsign * f[g.src]


@dataclass(frozen=True)
class Symmetry:
    """A mirror symmetry plane x[axis] = position for moving particles (a quarter of an axisymmetric
    impact with two of them).  ``side``: 'lo' keeps the particles at x > position, 'hi' those below.
    The solver re-creates the mirror ghosts at each neighbour rebuild (every particle within the
    list's reach of the plane, and ghosts of ghosts at the corner of two planes) and refreshes them
    from their sources at each evaluation: scalars copied, the normal component of vectors flipped,
    tensor component ij multiplied by s_i s_j.  Across the plane the normal velocity is then
    antisymmetric and the shear stress on it zero: a frictionless, insulated, impermeable wall."""
    axis: int
    position: float = 0.0
    side: str = "lo"

    def __post_init__(self):
        if self.side not in ("lo", "hi"):
            raise InputError(f"unknown symmetry side '{self.side}'", key="side", expected="lo or hi")
        if self.axis not in (0, 1, 2):
            raise InputError(f"symmetry axis {self.axis}", key="axis", expected="0, 1 or 2")


@dataclass
class MirrorMap(GhostMap):
    """A GhostMap (a = 1, b = 0, vsign = the reflection) with the position offset of each ghost:
    x_g = vsign * x_src + offset, and the sign of each component of a field of 3, 6 (symmetric tensor,
    xx yy zz xy xz yz) or 9 columns (``signs``, made from vsign)."""
    offset: np.ndarray = None
    signs: dict = None

    def __post_init__(self):
        s = self.vsign
        self.signs = {3: s, 6: np.c_[np.ones((self.n, 3)), s[:, 0] * s[:, 1], s[:, 0] * s[:, 2], s[:, 1] * s[:, 2]],
                      9: (s[:, :, None] * s[:, None, :]).reshape(-1, 9)}


def add_mirrors(p: Particles, planes, reach: float) -> None:
    """Replace ``p``'s ghosts (in place) by the mirror images of its real particles behind ``planes``
    within ``reach``, and fill their fields with :func:`sync_mirrors`."""
    nr = p.n_real
    x = p.fields["x"][:nr]
    src = [np.arange(nr)]
    sign = [np.ones((nr, 3))]
    off = [np.zeros((nr, 3))]
    for pl in planes:
        S = np.concatenate(sign)
        O = np.concatenate(off)
        I = np.concatenate(src)
        X = S * x[I] + O
        d = X[:, pl.axis] - pl.position
        near = (np.abs(d) < reach) & ((d >= 0) if pl.side == "lo" else (d <= 0))
        s2 = S[near].copy()
        o2 = O[near].copy()
        s2[:, pl.axis] *= -1.0
        o2[:, pl.axis] = 2.0 * pl.position - o2[:, pl.axis]
        src.append(I[near])
        sign.append(s2)
        off.append(o2)
    g_src = np.concatenate(src[1:]).astype(np.int64)
    ng = g_src.size
    gm = MirrorMap(g_src, np.ones(ng), np.zeros(ng), np.concatenate(sign[1:]), np.concatenate(off[1:]))
    for k, v in p.fields.items():
        p.fields[k] = np.concatenate([v[:nr], v[:nr][g_src]])
    p.ghosts = gm
    sync_mirrors(p)


#: fields handed to one call of the compiled mirror sync (a fixed tuple length: one compiled signature)
_SYNC_BATCH = 48
_SYNC_PAD = np.zeros((0, 1))           # fills a batch's unused slots


@njit(parallel=True, cache=True)
def _sync_rows(fields, count, src, nr, s3, s6, s9, xi, offset):
    """For the first ``count`` fields (each (n, c) float64): ghost row nr + g = its source's row times the
    sign of each column (3, 6 or 9 columns; other widths copied), ``offset`` added to field ``xi`` (the
    positions; -1: none).  The same products as the NumPy form, so the same bits."""
    ng = src.size
    for g in prange(ng):          # one parallel region; each ghost row written by one thread
        r = src[g]
        d = nr + g
        for a in range(count):
            f = fields[a]
            c = f.shape[1]
            if c == 3:
                for k in range(3):
                    f[d, k] = f[r, k] * s3[g, k]
                if a == xi:
                    for k in range(3):
                        f[d, k] += offset[g, k]
            elif c == 6:
                for k in range(6):
                    f[d, k] = f[r, k] * s6[g, k]
            elif c == 9:
                for k in range(9):
                    f[d, k] = f[r, k] * s9[g, k]
            else:
                for k in range(c):
                    f[d, k] = f[r, k]


def sync_mirrors(p: Particles, names=None, skip=()) -> None:
    """Refresh the mirror ghosts' fields from their sources: positions reflected, vectors (n, 3) by
    the sign, symmetric tensors (n, 6: xx yy zz xy xz yz) and full tensors (n, 9) by s_i s_j.  The
    ghosts' rows are filled in place, with the signs made once per mirror map (``MirrorMap.signs``).
    An evaluation syncs every field but ``skip`` (31 fields in the preview drop; the solver skips the
    integrator's rates, which no sum reads at a ghost), so the float fields go through one compiled,
    parallel gather (:func:`_sync_rows`) instead of a NumPy call per field; other fields (material
    index, phase, flags) and non-contiguous ones by ``np.take``."""
    g = p.ghosts
    if not isinstance(g, MirrorMap) or g.n == 0:
        return
    nr = p.n_real
    n = p.n
    signs = g.signs
    batch, xi = [], -1
    for k in (names or p.fields):
        if k in skip:
            continue
        f = p.fields[k]
        if f.shape[0] != n:
            continue
        if f.dtype == np.float64 and f.ndim <= 2 and f.flags.c_contiguous:
            if k == "x":
                xi = len(batch)
            batch.append(f.reshape(n, -1))
            continue
        dst = f[nr:]
        if dst.flags.c_contiguous:
            np.take(f[:nr], g.src, axis=0, out=dst)
        else:
            dst[...] = f[g.src]
        if f.ndim == 2 and f.shape[1] in signs:
            dst *= signs[f.shape[1]]
            if k == "x":
                dst += g.offset
    while batch:
        part, batch = batch[:_SYNC_BATCH], batch[_SYNC_BATCH:]
        count = len(part)
        part = tuple(part + [_SYNC_PAD] * (_SYNC_BATCH - count))
        _sync_rows(part, count, g.src, nr, signs[3], signs[6], signs[9], xi, g.offset)
        xi -= _SYNC_BATCH


#: rows of the absorbing layer and the exponent of its ramp: measured on the plane P wave of case B1
#: (80 rows; energy reflected 1.8 % with 4 rows and a quadratic ramp, 2.5 % with the one-row dashpot,
#: 3.7 % with 6 rows: thicker layers reflect at their own impedance step)
ABSORBING_ROWS, ABSORBING_RAMP = 4, 2


def elastic_wave_speeds(material, eos) -> tuple[float, float]:
    """(c_p, c_s), m/s: the P wave speed sqrt(c_b^2 + 4 G / (3 rho)) from the EOS's reference bulk
    sound speed c_b and the shear modulus G, and the S wave speed sqrt(G / rho)."""
    cb = float(eos.sound_speed(material, material.density))
    G = material.shear_modulus or 0.0
    return float(np.sqrt(cb ** 2 + 4.0 * G / (3.0 * material.density))), float(np.sqrt(G / material.density))


def absorbing_layer(x, bottom: float, dx: float, axis: int, c_normal, c_shear, rows: int = ABSORBING_ROWS,
                    ramp: float = ABSORBING_RAMP, facing: int = 1) -> np.ndarray:
    """Damping rates (n, 3), 1/s, of an absorbing boundary at ``x[axis] = bottom`` (the body above it;
    ``facing=-1``: below it, a face on the body's far side):
    the viscous boundary of Lysmer & Kuhlemeyer (1969, J. Eng. Mech. Div. ASCE 95), tractions
    t_n = -rho c_p v_n and t_t = -rho c_s v_t, which take a normally incident P or S wave out of the
    body without reflection, spread over the lowest ``rows`` particle rows as a drag dv/dt = -gamma v
    with a ramp (1 - (d - 1/2)/rows)^ramp normalised so that each column's rates sum to c / dx, i.e.
    the layer's drag integrates to the dashpot's rho c per unit area.  ``c_normal``, ``c_shear``: the
    P and S wave speeds per particle (or scalars), m/s."""
    x = np.asarray(x)
    depth = facing * (x[:, axis] - bottom) / dx            # 1/2, 3/2, ... inside the body
    layer = depth < rows
    shape = np.where(layer, np.clip(1.0 - (depth - 0.5) / rows, 0.0, None) ** ramp, 0.0)
    norm = np.sum(np.clip(1.0 - (np.arange(rows) + 0.5 - 0.5) / rows, 0.0, None) ** ramp)
    g = np.zeros((len(x), 3))
    cn = np.broadcast_to(np.asarray(c_normal, float), (len(x),))
    cs = np.broadcast_to(np.asarray(c_shear, float), (len(x),))
    for a in range(3):
        g[:, a] = (cn if a == axis else cs) / dx * shape / norm
    return g


#: the tangential spring of the viscous-spring boundary, K_T = alpha_T G / R: Liu, Du, Wang & Deng (2006,
#: Earthq. Eng. Eng. Vib. 5:93), their recommended 3D value (their range 0.5-1)
SPRING_ALPHA_T = 2.0 / 3.0


def poisson_ratio(material, eos) -> float:
    """nu = (3 K - 2 G) / (2 (3 K + G)) from the EOS's reference bulk modulus K = rho c_b^2 and G."""
    K = material.density * float(eos.sound_speed(material, material.density)) ** 2
    G = material.shear_modulus or 0.0
    return float((3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G)))


def boussinesq_stiffness(r, depth: float, G: float, nu: float) -> tuple[np.ndarray, np.ndarray]:
    """(K_N, K_T), Pa/m: the springs per unit area of a viscous-spring boundary on the plane ``depth``
    below a half-space's surface, at distance ``r`` from the axis of a load on that surface.

    K_N is the static ratio of the normal traction to the normal displacement on that plane in
    Boussinesq's solution for a point load on an elastic half-space (Johnson, Contact Mechanics,
    1985, eqs. 3.21-3.22: sigma_zz = -3 P z^3 / (2 pi R^5), u_z = P / (4 pi G R) (z^2 / R^2 + 2 (1 - nu))),
    so the iron below the plane carries the drop's quasi-static load by its stiffness:

        K_N = 6 G cos^3(theta) / (R (cos^2(theta) + 2 (1 - nu))),  R = sqrt(r^2 + depth^2), cos(theta) = depth / R

    (2.48 G / depth under the load for iron's nu = 0.29).  Boussinesq's tangential ratio is negative
    under the load (the iron below pushes outwards where the plane moves outwards), which no passive
    spring can be, so K_T = alpha_T G / R with Liu et al.'s (2006) alpha_T (SPRING_ALPHA_T)."""
    r = np.asarray(r, float)
    R = np.sqrt(r ** 2 + depth ** 2)
    c = depth / R
    return 6.0 * G * c ** 3 / (R * (c ** 2 + 2.0 * (1.0 - nu))), SPRING_ALPHA_T * G / R


def spring_layer(x, bottom: float, dx: float, axis: int, k_normal, k_shear, density,
                 rows: int = ABSORBING_ROWS, ramp: float = ABSORBING_RAMP) -> np.ndarray:
    """Spring rates (n, 3), 1/s^2, of a viscous-spring boundary at ``x[axis] = bottom``: the springs
    per unit area ``k_normal``, ``k_shear`` (Pa/m, per particle or scalars) spread over the absorbing
    layer's rows with its ramp (absorbing_layer), as an acceleration dv/dt = -kappa (x - x_anchor) on
    each particle: per column, sum rho kappa dx = K.  With absorbing_layer's dashpots this is the
    viscous-spring boundary (Deeks & Randolph 1994, J. Eng. Mech. 120:25; Liu et al. 2006): the
    dashpots take the waves out, the springs give the boundary the static stiffness of what it
    replaces."""
    x = np.asarray(x)
    n = len(x)
    unit = absorbing_layer(x, bottom, dx, axis, np.ones(n), np.ones(n), rows, ramp) * dx   # shape / norm per axis
    kn = np.broadcast_to(np.asarray(k_normal, float), (n,))
    ks = np.broadcast_to(np.asarray(k_shear, float), (n,))
    rho = np.broadcast_to(np.asarray(density, float), (n,))
    out = np.empty((n, 3))
    for a in range(3):
        out[:, a] = (kn if a == axis else ks) / (rho * dx) * unit[:, a]
    return out
