"""The pair-loop ceiling: the fastest one SPH sweep can be on this machine, the bound every sphv benchmark
quotes its throughput against.

Why a ceiling.  Wall times on a shared machine move by factors from one hour to the next; a ratio to a
loop timed in the same run, on the same cores, does not.  The loop here is the least a momentum and energy
sweep must do and nothing more: for every particle, visit its neighbours in a prebuilt list, evaluate the
cubic spline's gradient, and accumulate the symmetrised stress divergence (six stress components) and a
heat-flux divergence.  No neighbour search, no equation of state, no branch on the pair, no integration: a
solver step, which does all of those and at least one such sweep, cannot beat it.  Its throughput is in
*particle-loops per second* (particles whose whole neighbour sum is done, per second).

The set-up fixes what the throughput depends on: a 3D lattice of ``nside``^3 particles jittered by 1 % of
the spacing, h = 1.3 dx, the cubic spline's support 2h (about 75 neighbours a particle), float64
struct-of-arrays, one particle writes only to itself (``prange`` over particles).

``sweep`` is compiled with ``fastmath=True``: the ceiling is the attainable speed, and fastmath's
``reassoc`` lets LLVM vectorise the neighbour sum.  sphv's own loops run without fastmath (under it a loop
loaded from numba's cache could differ by an ulp from the process that compiled it), so
:func:`benchmarks.conduction.strict_sweep` compiles this same loop without the flag: a ratio to that one is
the share of the attainable speed sphv reaches under its reproducibility rule, a ratio to ``sweep`` includes
the rule's price.

    sphv bench ceiling [--quick] [--out DIR]      (or python -m benchmarks.ceiling [nside=50] [repeats=5])

prints one JSON line: particles, neighbours per particle, threads, particle-loops per second (median), for the
loop as compiled here and without fastmath; ``sphv bench ceiling`` also writes ``OUT/ceiling.json``.
"""
from __future__ import annotations

import json
import sys
import time

import numba
import numpy as np
from numba import njit, prange


@njit(cache=True)
def _cell_index(x, lo, cs, m):
    """Each particle's cell (row-major over an m^3 grid of cells of size cs from the corner lo)."""
    n = x.shape[0]
    c = np.empty((n, 3), np.int64)
    flat = np.empty(n, np.int64)
    for i in range(n):
        for d in range(3):
            c[i, d] = min(max(int((x[i, d] - lo) / cs), 0), m - 1)
        flat[i] = (c[i, 0] * m + c[i, 1]) * m + c[i, 2]
    return c, flat


@njit(cache=True)
def _neighbours(x, h):
    """Neighbour lists within the support 2h, in CSR form (``off``, ``nbr``: particle i's neighbours are
    ``nbr[off[i]:off[i + 1]]``), from a cell-linked list with cells of 2h: two passes over the 27 cells
    around each particle, the first counting, the second filling."""
    n = x.shape[0]
    cs = 2.0 * h
    r2max = cs * cs
    lo = x.min()
    m = int(np.ceil((x.max() - lo) / cs)) + 1
    c, flat = _cell_index(x, lo, cs, m)
    head = np.zeros(m * m * m + 1, np.int64)          # counting sort of the particles by cell
    for i in range(n):
        head[flat[i] + 1] += 1
    for k in range(m * m * m):
        head[k + 1] += head[k]
    fill = head[:-1].copy()
    members = np.empty(n, np.int64)
    for i in range(n):
        members[fill[flat[i]]] = i
        fill[flat[i]] += 1
    off = np.zeros(n + 1, np.int64)
    nbr = np.empty(0, np.int64)
    for stage in range(2):
        if stage == 1:
            for i in range(n):
                off[i + 1] += off[i]
            nbr = np.empty(off[n], np.int64)
        for i in range(n):
            k = off[i]
            count = 0
            for a in range(max(c[i, 0] - 1, 0), min(c[i, 0] + 2, m)):
                for b in range(max(c[i, 1] - 1, 0), min(c[i, 1] + 2, m)):
                    for e in range(max(c[i, 2] - 1, 0), min(c[i, 2] + 2, m)):
                        cell = (a * m + b) * m + e
                        for p in range(head[cell], head[cell + 1]):
                            j = members[p]
                            if j == i:
                                continue
                            r2 = ((x[i, 0] - x[j, 0]) ** 2 + (x[i, 1] - x[j, 1]) ** 2 + (x[i, 2] - x[j, 2]) ** 2)
                            if r2 < r2max:
                                if stage == 0:
                                    count += 1
                                else:
                                    nbr[k] = j
                                    k += 1
            if stage == 0:
                off[i + 1] = count
    return off, nbr


@njit(parallel=True, fastmath=True, cache=True)
def sweep(x, m, rho, sig, q, off, nbr, h, acc, de):
    """One momentum and energy sweep: acc_i = sum_j m_j / (rho_i rho_j) (sigma_i + sigma_j) . grad W_ij and
    de_i = sum_j m_j / (rho_i rho_j) (q_i + q_j) . grad W_ij, with the cubic spline (3D normalisation
    1 / (pi h^3)); ``sig`` holds the symmetric stress as (xx, xy, xz, yy, yz, zz), ``q`` a vector per particle."""
    n = x.shape[0]
    norm = 1.0 / (np.pi * h ** 3)
    inv_h = 1.0 / h
    for i in prange(n):
        ax = 0.0
        ay = 0.0
        az = 0.0
        ei = 0.0
        for p in range(off[i], off[i + 1]):
            j = nbr[p]
            rx = x[i, 0] - x[j, 0]
            ry = x[i, 1] - x[j, 1]
            rz = x[i, 2] - x[j, 2]
            r = np.sqrt(rx * rx + ry * ry + rz * rz)
            s = r * inv_h
            if s < 1.0:                       # dW/dr / r of the cubic spline, inner and outer piece
                g = norm * (2.25 * s * s - 3.0 * s) * inv_h / r
            else:
                g = -0.75 * norm * (2.0 - s) * (2.0 - s) * inv_h / r
            gx = g * rx
            gy = g * ry
            gz = g * rz
            w = m[j] / (rho[i] * rho[j])
            sxx = sig[i, 0] + sig[j, 0]
            sxy = sig[i, 1] + sig[j, 1]
            sxz = sig[i, 2] + sig[j, 2]
            syy = sig[i, 3] + sig[j, 3]
            syz = sig[i, 4] + sig[j, 4]
            szz = sig[i, 5] + sig[j, 5]
            ax += w * (sxx * gx + sxy * gy + sxz * gz)
            ay += w * (sxy * gx + syy * gy + syz * gz)
            az += w * (sxz * gx + syz * gy + szz * gz)
            ei += w * ((q[i, 0] + q[j, 0]) * gx + (q[i, 1] + q[j, 1]) * gy + (q[i, 2] + q[j, 2]) * gz)
        acc[i, 0] = ax
        acc[i, 1] = ay
        acc[i, 2] = az
        de[i] = ei


def lattice_state(nside: int, seed: int = 0, h: float = 1.3):
    """The ceiling's particles: an nside^3 unit lattice jittered by 0.01, with random stresses and fluxes."""
    rng = np.random.default_rng(seed)
    g = np.arange(nside) + 0.5
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    x = x + 0.01 * rng.standard_normal(x.shape)
    n = x.shape[0]
    off, nbr = _neighbours(x, h)
    return dict(x=x, m=np.ones(n), rho=np.ones(n), sig=rng.random((n, 6)), q=rng.random((n, 3)), off=off, nbr=nbr,
                h=h, acc=np.zeros((n, 3)), de=np.zeros(n))


def measure(nside: int = 50, repeats: int = 5, fn=None) -> dict:
    """The median throughput of ``fn`` (default :func:`sweep`) over ``repeats`` timed calls after one warm-up."""
    fn = fn or sweep
    st = lattice_state(nside)
    args = (st["x"], st["m"], st["rho"], st["sig"], st["q"], st["off"], st["nbr"], st["h"], st["acc"], st["de"])
    fn(*args)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - t0)
    n = st["x"].shape[0]
    return {"particles": n, "neighbours_per_particle": float(st["off"][-1] / n),
            "threads": numba.get_num_threads(), "particle_loops_per_s": n / float(np.median(times))}


def main(quick: bool = False, out=None, nside: int | None = None, repeats: int = 5) -> dict:
    from benchmarks.conduction import strict_sweep
    nside = nside or (30 if quick else 50)
    rec = measure(nside, repeats)
    rec["strict_particle_loops_per_s"] = measure(nside, repeats, strict_sweep(sys.modules[__name__]))[
        "particle_loops_per_s"]
    rec["date"] = time.strftime("%Y-%m-%dT%H:%M:%S")
    print(json.dumps(rec))
    if out is not None:
        from pathlib import Path
        Path(out).mkdir(parents=True, exist_ok=True)
        (Path(out) / "ceiling.json").write_text(json.dumps(rec, indent=1))
    return rec


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    main(nside=args[0] if args else None, repeats=args[1] if len(args) > 1 else 5)
