"""Where a drop run's substrate does its plastic work, and what a coarser substrate below a depth could save.

    python3 -m benchmarks.substrate_zone RUN_DIR [RUN_DIR ...]

Reads a finished ``sphv run``'s ``scene.json`` and ``frames/*.vtu`` (the substrate is the material with the
higher index, as every drop scene numbers it).  For each depth d (1 um steps) it prints the share of the
substrate's particles below d, the share of the substrate's plastic work done below d at the last frame
(plastic work per unit mass, weighted by the particle's mass: equal on a lattice in 2D and 3D, the ring radius
in (r, z)), and the most a substrate twice as coarse below d could save in particle-evaluations a step: the
particles' count over the count with the zone below d coarsened by 2 on each lattice axis (2^dim fewer there),
at the same time step (the step is set by the fine particles).  It is an upper bound: it leaves out the
interface's transition rows and the wider lists of the fine particles next to coarse ones.  Issue 14's
"coarser substrate with depth" is judged by it (README, "Where issue 14 stands").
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


def main(argv=None):
    for run in (argv if argv is not None else sys.argv[1:]):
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
