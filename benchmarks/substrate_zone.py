"""Where a drop run's substrate does its plastic work, and what a coarser substrate below a depth could save.

    python3 -m benchmarks.substrate_zone RUN_DIR [RUN_DIR ...]
    python3 -m benchmarks.substrate_zone --interface

Reads a finished ``sphv run``'s ``scene.json`` and ``frames/*.vtu`` (the substrate is the material with the
higher index, as every drop scene numbers it).  For each depth d (1 um steps) it prints the share of the
substrate's particles below d, the share of the substrate's plastic work done below d at the last frame
(plastic work per unit mass, weighted by the particle's mass: equal on a lattice in 2D and 3D, the ring radius
in (r, z)), and the most a substrate twice as coarse below d could save in particle-evaluations a step: the
particles' count over the count with the zone below d coarsened by 2 on each lattice axis (2^dim fewer there),
at the same time step (the step is set by the fine particles).  It is an upper bound: it leaves out the
interface's transition rows and the wider lists of the fine particles next to coarse ones.  Issue 14's
"coarser substrate with depth" is judged by it (docs/journal, "A coarser substrate with depth").

``--interface``: what such a substrate's resolution interface does to the kernel's moments, on a 2D lattice
(fine spacing dx above z = 0, 2 dx below, periodic in x; the quintic at h = dx and 2 dx): for each row
near the interface the kernel-gradient sum g = sum_j V_j grad_i W_ij times h_i (zero on a uniform lattice; a
uniform stress sigma turns it into the force density 2 sigma g in the symmetric momentum equation) and the
first moment M_zz = -sum_j V_j z_ij d/dz_i W_ij (1 where the gradient is consistent), for the two symmetric
pairings: W at h_ij = (h_i + h_j) / 2, and the mean of W(h_i) and W(h_j).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np


def profile(run: Path, step: float = 1e-6) -> dict:
    """The depth table of one run folder (see the module's docstring)."""
    import meshio
    run = Path(run)
    if not (run / "scene.json").is_file():
        raise FileNotFoundError(f"{run / 'scene.json'}: not found (expected a finished `sphv run` output folder)")
    scene = json.loads((run / "scene.json").read_text())["scene"]
    geometry = scene.get("geometry", "quarter")
    frames = sorted((run / "frames").glob("*.vtu"))
    if not frames:
        raise FileNotFoundError(f"{run / 'frames'}: no *.vtu frames (expected a finished `sphv run` output folder)")
    first, last = meshio.read(frames[0]), meshio.read(frames[-1])
    mat = first.point_data["material"]
    sub = mat == mat.max()
    axis = 2 if geometry in ("quarter", "full") else 1          # the vertical axis
    lattice_dim = 3 if axis == 2 else 2
    depth = -first.points[:, axis]
    weight = np.abs(first.points[:, 0]) if geometry == "axisymmetric" else np.ones(len(mat))
    work = last.point_data["plastic_work"] * weight
    total = work[sub].sum()
    n, ns = len(mat), int(sub.sum())
    rows = []
    for k in range(1, int(np.ceil(depth[sub].max() / step))):
        below = sub & (depth >= k * step)
        nb = int(below.sum())
        rows.append({"depth_m": k * step, "substrate_below": nb / ns,
                     "plastic_work_below": float(work[below].sum() / total) if total > 0 else 0.0,
                     "saving_bound": n / (n - nb * (1.0 - 2.0 ** -lattice_dim))})
    return {"run": str(run), "geometry": geometry, "particles": n, "substrate": ns, "frames": len(frames),
            "rows": rows}


def interface(pairing: str = "h", fine_rows: int = 12, coarse_rows: int = 8, columns: int = 24) -> list:
    """(z / dx, g_z h_i, M_zz) per lattice row near a 2:1 interface (see the module's docstring)."""
    from sphv.kernels import quintic as kern
    dx = 1.0
    xf = np.array([((i + 0.5) * dx, (k + 0.5) * dx) for k in range(fine_rows) for i in range(columns)])
    xc = np.array([((i + 0.5) * 2 * dx, -(k + 0.5) * 2 * dx) for k in range(coarse_rows) for i in range(columns // 2)])
    x = np.vstack([xf, xc])
    vol = np.r_[np.full(len(xf), dx * dx), np.full(len(xc), 4 * dx * dx)]
    h = np.r_[np.full(len(xf), dx), np.full(len(xc), 2 * dx)]
    period = columns * dx
    g, mzz = np.zeros(len(x)), np.zeros(len(x))
    for i in range(len(x)):
        d = x[i] - x
        d[:, 0] -= period * np.round(d[:, 0] / period)
        if pairing == "h":
            dwdz = kern.grad(d, 0.5 * (h[i] + h), 2)[:, 1]
        else:
            dwdz = 0.5 * (kern.grad(d, h[i], 2)[:, 1] + kern.grad(d, h, 2)[:, 1])
        dwdz[i] = 0.0
        g[i] = (vol * dwdz).sum() * h[i]
        mzz[i] = -(vol * d[:, 1] * dwdz).sum()
    z = x[:, 1]
    rows = []
    for zr in np.unique(np.round(z, 9)):
        on = np.isclose(z, zr)
        if abs(zr) < 8 * dx:
            rows.append((float(zr), float(g[on].mean()), float(mzz[on].mean())))
    return rows


def main(argv=None):
    argv = list(argv if argv is not None else sys.argv[1:])
    if argv == ["--interface"]:
        for pairing, label in (("h", "W at h_ij = (h_i + h_j) / 2"), ("W", "(W(h_i) + W(h_j)) / 2")):
            print(f"{label}:\n| z / dx | g_z h_i | M_zz |\n|---|---|---|")
            for zr, gz, m in interface(pairing):
                print(f"| {zr:+.1f} | {gz:+.4f} | {m:.4f} |")
        return
    for run in argv:
        try:
            rec = profile(Path(run))
        except (FileNotFoundError, KeyError) as err:
            print(f"error: {err}", file=sys.stderr)
            raise SystemExit(2)
        print(f"{rec['run']}: {rec['geometry']}, {rec['particles']} particles, {rec['substrate']} of them "
              f"substrate, {rec['frames']} frames")
        print("| below | substrate particles | substrate's plastic work | particle-evaluations, at most |")
        print("|---|---|---|---|")
        for r in rec["rows"]:
            print(f"| {r['depth_m'] * 1e6:.0f} um | {r['substrate_below']:.2f} | {r['plastic_work_below']:.3f} "
                  f"| / {r['saving_bound']:.2f} |")


if __name__ == "__main__":
    main()
