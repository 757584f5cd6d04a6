"""Energy laws (registry kind ``phase``): temperature, liquid fraction, phase label and the
phase-dependent conductivity and heat capacity, all following from the specific internal energy e.

Energy is measured from 0 K, sensible plus latent:

    none       e = c T                                       (no phase change)
    enthalpy   the seed's "shock-capturing" method (zero mushy range):
                 e <= c_s T_m            solid,  T = e / c_s,                  f = 0
                 c_s T_m < e < e_l       mushy,  T = T_m,                      f = (e - c_s T_m) / L
                 e >= e_l = c_s T_m + L  liquid, T = T_m + (e - e_l) / c_l,    f = 1
    apparent   apparent heat capacity over a mushy range [T_m - dT/2, T_m + dT/2] that absorbs L
               (with the mean of c_s and c_l), f rising linearly across it.

Phase labels: 0 solid (f = 0), 1 mushy (0 < f < 1), 2 liquid (f = 1).  Conductivity in the mushy
state is k_s + f (k_l - k_s).  The field ``c`` holds the sensible heat capacity of the current state
(c_s or c_l), which is what the conduction schemes' stable-time-step bounds need: dT/de <= 1/c.

Both phase-change models also write the **Kirchhoff potential** ``kirchhoff`` (W/m),

    u(T) = integral from T_m to T of k(T') dT'     (T_m: the material's melting point; 0 K if none)

continuous and piecewise linear in T for the enthalpy model (slope k_s below T_m, k_l above),
with the linear k ramp integrated across the apparent model's mushy range.  Heat flux is
-grad u wherever k depends on the phase only, so the pairwise conduction scheme exchanges
(u_a - u_b) between two particles of one material instead of kbar (T_a - T_b): that pair flux is
exact for a piecewise-linear profile whatever the position of the front along the pair, where the
mean of the two end conductivities assumes the front half-way (verification case S2, unequal
properties).
A material with no melting_temperature never melts.  The maps are pure numba functions over
per-material tables (index ``mat``), so a phase update is one pass over the particles.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .errors import InputError
from .registry import Param, register
from .jit import INLINE

SOLID, MUSHY, LIQUID = 0, 1, 2


@register("phase", "none")
class NoPhase:
    """No phase change: sensible heat only, T = e / c."""

    reads = ("e", "c")
    writes = ("T",)
    changes_k = False

    def __init__(self, materials=None):
        pass

    def update(self, p):
        nr = p.n_real
        np.divide(p.e[:nr], p.c[:nr], out=p.T[:nr])

    def energy(self, p, liquid=None):
        """Set e from T (initial conditions)."""
        p.fields["e"] = p.c * p.T


def _tables(materials):
    """Per-material rows: c_s, c_l, T_m (inf: never melts), L, k_s, k_l."""
    n = len(materials)
    cs, cl, Tm, L, ks, kl = (np.empty(n) for _ in range(6))
    for i, m in enumerate(materials):
        cs[i] = m.heat_capacity
        cl[i] = m.heat_capacity_liquid or m.heat_capacity
        ks[i] = m.conductivity
        kl[i] = m.conductivity_liquid or m.conductivity
        Tm[i] = m.melting_temperature if m.melting_temperature is not None else np.inf
        L[i] = m.latent_heat if m.latent_heat is not None else 0.0
        if np.isfinite(Tm[i]) and m.latent_heat is None:
            raise InputError("a material with a melting_temperature needs a latent_heat for phase change",
                             file=getattr(m, "source", None), key="latent_heat", unit="J/kg")
    return cs, cl, Tm, L, ks, kl


@njit(cache=True, inline=INLINE)
def enthalpy_potential(T, m, Tm, ks, kl):
    """Kirchhoff potential of the enthalpy model, W/m: k_s (T - T_m) below T_m, k_l (T - T_m) above
    (k_s T for a material that never melts)."""
    if not np.isfinite(Tm[m]):
        return ks[m] * T
    d = T - Tm[m]
    return ks[m] * d if d <= 0.0 else kl[m] * d


@njit(parallel=True, cache=True)
def enthalpy_state(e, mat, n, cs, cl, Tm, L, ks, kl, T, f, k, c, phase, u):
    for i in prange(n):
        m = mat[i]
        es = cs[m] * Tm[m]
        ei = e[i]
        if ei <= es:
            T[i] = ei / cs[m]
            f[i] = 0.0
            k[i] = ks[m]
            c[i] = cs[m]
            phase[i] = SOLID
        elif ei < es + L[m]:
            fr = (ei - es) / L[m]
            T[i] = Tm[m]
            f[i] = fr
            k[i] = ks[m] + fr * (kl[m] - ks[m])
            c[i] = cs[m]
            phase[i] = MUSHY
        else:
            T[i] = Tm[m] + (ei - es - L[m]) / cl[m]
            f[i] = 1.0
            k[i] = kl[m]
            c[i] = cl[m]
            phase[i] = LIQUID
        u[i] = enthalpy_potential(T[i], m, Tm, ks, kl)


@njit(parallel=True, cache=True)
def enthalpy_potential_range(T, mat, lo, hi, Tm, ks, kl, u):
    """u(T) for particles lo..hi-1 (the wall ghosts, whose T follows the wall rule)."""
    for i in prange(lo, hi):
        u[i] = enthalpy_potential(T[i], mat[i], Tm, ks, kl)


@njit(cache=True)
def enthalpy_energy(T, liquid, m, cs, cl, Tm, L):
    """e(T); at T == T_m the liquid fraction ``liquid`` (0..1) decides."""
    es = cs[m] * Tm[m]
    if T < Tm[m]:
        return cs[m] * T
    if T > Tm[m]:
        return es + L[m] + cl[m] * (T - Tm[m])
    return es + liquid * L[m]


@njit(cache=True)
def enthalpy_energy_array(T, liquid, mat, cs, cl, Tm, L):
    out = np.empty(T.size)
    for i in range(T.size):
        out[i] = enthalpy_energy(T[i], liquid[i], mat[i], cs, cl, Tm, L)
    return out


@njit(cache=True, inline=INLINE)
def apparent_potential(T, m, Tm, ks, kl, dT):
    """Kirchhoff potential of the apparent model, W/m: the integral of k from T_m to T, with k
    rising linearly from k_s to k_l across [T_m - dT/2, T_m + dT/2]."""
    if not np.isfinite(Tm[m]):
        return ks[m] * T
    Ts = Tm[m] - 0.5 * dT
    dk = kl[m] - ks[m]
    mid = ks[m] * 0.5 * dT + dk * dT / 8.0          # integral from T_s to T_m
    tau = T - Ts
    if tau <= 0.0:
        return ks[m] * tau - mid
    if tau < dT:
        return ks[m] * tau + dk * tau * tau / (2.0 * dT) - mid
    return 0.5 * (ks[m] + kl[m]) * dT + kl[m] * (tau - dT) - mid


@njit(parallel=True, cache=True)
def apparent_potential_range(T, mat, lo, hi, Tm, ks, kl, dT, u):
    for i in prange(lo, hi):
        u[i] = apparent_potential(T[i], mat[i], Tm, ks, kl, dT)


@njit(parallel=True, cache=True)
def apparent_state(e, mat, n, cs, cl, Tm, L, ks, kl, dT, T, f, k, c, phase, u):
    for i in prange(n):
        m = mat[i]
        Ts = Tm[m] - 0.5 * dT
        es = cs[m] * Ts
        cm = 0.5 * (cs[m] + cl[m])
        capp = cm + L[m] / dT
        el = es + capp * dT
        ei = e[i]
        if ei <= es:
            T[i] = ei / cs[m]
            f[i] = 0.0
            k[i] = ks[m]
            c[i] = cs[m]
            phase[i] = SOLID
        elif ei < el:
            Ti = Ts + (ei - es) / capp
            fr = (Ti - Ts) / dT
            T[i] = Ti
            f[i] = fr
            k[i] = ks[m] + fr * (kl[m] - ks[m])
            c[i] = cs[m] if cs[m] < cl[m] else cl[m]
            phase[i] = MUSHY
        else:
            T[i] = Tm[m] + 0.5 * dT + (ei - el) / cl[m]
            f[i] = 1.0
            k[i] = kl[m]
            c[i] = cl[m]
            phase[i] = LIQUID
        u[i] = apparent_potential(T[i], m, Tm, ks, kl, dT)


@njit(cache=True)
def apparent_energy(T, liquid, m, cs, cl, Tm, L, dT):
    """e(T); a particle exactly at T_m is placed in the mushy range at liquid fraction ``liquid``
    (so 'melt at the melting point', liquid = 1, is fully liquid, as in the enthalpy model)."""
    Ts = Tm[m] - 0.5 * dT
    es = cs[m] * Ts
    capp = 0.5 * (cs[m] + cl[m]) + L[m] / dT
    if T == Tm[m]:
        return es + capp * dT * liquid
    if T <= Ts:
        return cs[m] * T
    if T < Ts + dT:
        return es + capp * (T - Ts)
    return es + capp * dT + cl[m] * (T - Ts - dT)


@njit(cache=True)
def apparent_energy_array(T, liquid, mat, cs, cl, Tm, L, dT):
    out = np.empty(T.size)
    for i in range(T.size):
        out[i] = apparent_energy(T[i], liquid[i], mat[i], cs, cl, Tm, L, dT)
    return out


class _PhaseBase:
    reads = ("e", "mat")
    writes = ("T", "f", "k", "c", "phase", "kirchhoff")
    changes_k = True

    def __init__(self, materials):
        self.tables = _tables(materials)

    def _fields(self, p):
        p.add("f")
        p.add("phase", dtype=np.int8)
        p.add("kirchhoff")
        return p.T, p["f"], p.k, p.c, p["phase"], p["kirchhoff"]


@register("phase", "enthalpy")
class Enthalpy(_PhaseBase):
    """The seed's enthalpy ('shock-capturing') Stefan model: T held at T_m while L is absorbed."""

    def update(self, p):
        enthalpy_state(p.e, p.mat, p.n_real, *self.tables, *self._fields(p))

    def potential(self, p, lo):
        """The Kirchhoff potential of particles lo.. (wall ghosts) from their temperatures."""
        _, _, Tm, _, ks, kl = self.tables
        enthalpy_potential_range(p.T, p.mat, lo, p.n, Tm, ks, kl, p["kirchhoff"])

    def energy(self, p, liquid=1.0):
        """e from T; particles exactly at T_m take liquid fraction ``liquid`` (scalar or array)."""
        lq = np.ascontiguousarray(np.broadcast_to(np.asarray(liquid, float), (p.n,)))
        cs, cl, Tm, L, _, _ = self.tables
        p.fields["e"] = enthalpy_energy_array(p.T, lq, p.mat, cs, cl, Tm, L)
        self.update(p)

    def temperature_of(self, e, mat):
        """Vectorised state of e for tests and plots: T, f, k, c, phase (and ``potential_of``)."""
        e = np.asarray(e, float)
        n = e.size
        out = [np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n, np.int8), np.empty(n)]
        enthalpy_state(e.ravel(), np.broadcast_to(np.asarray(mat, np.int32), (n,)).copy(), n, *self.tables, *out)
        return out[:5]


@register("phase", "apparent", params=[Param("dT", 10.0, "K", "width of the mushy range centred on T_m", low=0.0,
                                             low_open=True, why="the latent heat is spread over dT: a zero or "
                                             "negative width gives an infinite or negative heat capacity")])
class Apparent(_PhaseBase):
    """Apparent heat capacity: latent heat spread over a mushy range dT around T_m."""

    def __init__(self, materials, dT=10.0):
        super().__init__(materials)
        if not float(dT) > 0:
            raise InputError(f"mushy range dT must be positive, got {dT}", key="dT", unit="K")
        self.dT = float(dT)

    def update(self, p):
        apparent_state(p.e, p.mat, p.n_real, *self.tables, self.dT, *self._fields(p))

    def potential(self, p, lo):
        _, _, Tm, _, ks, kl = self.tables
        apparent_potential_range(p.T, p.mat, lo, p.n, Tm, ks, kl, self.dT, p["kirchhoff"])

    def energy(self, p, liquid=1.0):
        lq = np.ascontiguousarray(np.broadcast_to(np.asarray(liquid, float), (p.n,)))
        cs, cl, Tm, L, _, _ = self.tables
        p.fields["e"] = apparent_energy_array(p.T, lq, p.mat, cs, cl, Tm, L, self.dT)
        self.update(p)

    def temperature_of(self, e, mat):
        e = np.asarray(e, float)
        n = e.size
        out = [np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n, np.int8), np.empty(n)]
        apparent_state(e.ravel(), np.broadcast_to(np.asarray(mat, np.int32), (n,)).copy(), n, *self.tables,
                       self.dT, *out)
        return out[:5]
