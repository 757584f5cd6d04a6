"""Particle state: plain float64 arrays in a dict (struct of arrays), real particles first, then
ghosts.  Nothing here is global: a run's whole state is one :class:`Particles`.

Fields every thermal scene has (SI units):

    x    (n, 3)  position, m (unused axes zero)         m     (n,)  mass, kg
    rho  (n,)    density, kg/m^3                       e     (n,)  specific internal energy, J/kg
    T    (n,)    temperature, K                        k     (n,)  conductivity, W/(m K)
    c    (n,)    heat capacity, J/(kg K)               mat   (n,)  material index (int32)

Modules add the fields they write (``dedt``, ...).  Ghost particles (mirror images behind walls)
are rebuilt from their sources by :mod:`sphv.boundaries`; they take part in sums but are never
updated themselves.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .neighbours import as3


@dataclass
class Particles:
    dim: int
    fields: dict[str, np.ndarray]
    n_real: int
    ghosts: object | None = None          # sphv.boundaries.GhostMap
    materials: list = field(default_factory=list)

    def __getattr__(self, name):
        f = self.__dict__.get("fields")
        if f is not None and name in f:
            return f[name]
        raise AttributeError(name)

    def __contains__(self, name):
        return name in self.fields

    def __getitem__(self, name):
        return self.fields[name]

    def __setitem__(self, name, value):
        self.fields[name] = value

    @property
    def n(self) -> int:
        return self.fields["x"].shape[0]

    def real(self, name) -> np.ndarray:
        return self.fields[name][:self.n_real]

    def add(self, name, shape=(), dtype=np.float64, fill=0.0) -> np.ndarray:
        """A new field over all particles (ghosts included), if it is not there yet."""
        if name not in self.fields:
            self.fields[name] = np.full((self.n, *shape), fill, dtype)
        return self.fields[name]

    def copy(self) -> "Particles":
        return Particles(self.dim, {k: v.copy() for k, v in self.fields.items()}, self.n_real,
                         self.ghosts, list(self.materials))


def make_particles(x, volume, materials, mat, T, dim: int) -> Particles:
    """Real particles at positions ``x`` ((n, d)) with per-particle ``volume`` (m^dim), material
    index ``mat`` into ``materials`` and initial temperature ``T``.  The energy e is left to the
    solver's phase model, which sets it from T (and from a liquid fraction field ``f`` where T is
    exactly the melting temperature) unless the particles already carry it (a restart)."""
    x3 = as3(x)
    n = x3.shape[0]
    mat = np.broadcast_to(np.asarray(mat, np.int32), (n,)).copy()
    rho = np.array([m.density for m in materials])[mat]
    k = np.array([m.conductivity for m in materials])[mat]
    c = np.array([m.heat_capacity for m in materials])[mat]
    vol = np.broadcast_to(np.asarray(volume, float), (n,))
    T = np.broadcast_to(np.asarray(T, float), (n,)).copy()
    f = {"x": x3, "m": rho * vol, "rho": rho.copy(), "k": k, "c": c, "T": T, "mat": mat}
    return Particles(dim, f, n, None, list(materials))


def lattice(lo, hi, dx) -> np.ndarray:
    """Cell-centred lattice points of spacing exactly dx from ``lo``: lo + (i + 1/2) dx.  Along each
    axis the cell count is (hi - lo)/dx when that is a whole number (to 1e-6), else it is rounded up,
    so the points may reach past ``hi`` by less than dx (callers then cut them to their shape)."""
    lo = np.atleast_1d(np.asarray(lo, float))
    hi = np.atleast_1d(np.asarray(hi, float))
    axes = []
    for a in range(lo.size):
        cells = (hi[a] - lo[a]) / dx
        nc = int(round(cells)) if abs(cells - round(cells)) < 1e-6 else int(np.ceil(cells))
        axes.append(lo[a] + dx * (np.arange(max(nc, 1)) + 0.5))
    grid = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grid], -1)
