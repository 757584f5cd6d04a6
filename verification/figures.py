"""PNG figures of a verification run: a profile against the reference and a log-log convergence plot
per case."""
from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np


def plot_results(results, out: Path) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    by_case = defaultdict(list)
    for r in results:
        by_case[r.case].append(r)
    files = []
    for case, rs in by_case.items():
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
        ref_drawn = False
        for r in rs:
            pr = r.profile
            if pr is not None:
                order = np.argsort(pr["x"])
                x = np.asarray(pr["x"])[order]
                if not ref_drawn and pr.get("ref") is not None:
                    a1.plot(x, np.asarray(pr["ref"])[order], "k-", lw=2, label="reference")
                    ref_drawn = True
                a1.plot(x, np.asarray(pr["sph"])[order], ".", ms=3, label=f"{r.variant} [{r.status}]")
                a1.set_xlabel(pr.get("xlabel", "x"))
                a1.set_ylabel(pr.get("ylabel", "T (K)"))
            if r.levels and "L2" in r.levels[0].errors:
                dx = [lv.dx for lv in r.levels]
                e = [lv.errors["L2"] for lv in r.levels]
                a2.loglog(dx, e, "o-", label=f"{r.variant} (p={r.order():.2f})")
        hist = [r for r in rs if r.metrics.get("front_history")]
        if hist:                                   # Stefan cases: the front against time
            a3 = a1.inset_axes([0.62, 0.1, 0.35, 0.35])
            for r in hist:
                h = r.metrics["front_history"]
                a3.plot(np.asarray(h["t"]) * 1e6, np.asarray(h["sph"]) * 1e6, ".", ms=2)
            h = hist[0].metrics["front_history"]
            a3.plot(np.asarray(h["t"]) * 1e6, np.asarray(h["exact"]) * 1e6, "k-", lw=1)
            a3.set_xlabel("t (us)", fontsize=6)
            a3.set_ylabel("front (um)", fontsize=6)
            a3.tick_params(labelsize=5)
        if a2.lines:
            d = np.array(a2.lines[0].get_xdata())
            e0 = np.array(a2.lines[0].get_ydata())[0]
            for p, style in ((1, ":"), (2, "--")):
                a2.loglog(d, e0 * (d / d[0]) ** p, "k" + style, lw=0.8, label=f"order {p}")
        a1.set_title(f"{case}: {rs[0].title}", fontsize=9)
        a2.set_xlabel("dx (m)")
        a2.set_ylabel("relative error (the case's L2 metric)")
        a2.set_title("convergence", fontsize=9)
        for a in (a1, a2):
            if a.lines:
                a.legend(fontsize=6)
        fig.tight_layout()
        f = Path(out) / f"{case}.png"
        fig.savefig(f, dpi=110)
        plt.close(fig)
        files.append(f)
    return files
