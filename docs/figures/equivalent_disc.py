"""The figure of the (r, z) resolution study to 128 per diameter (README, "To 128 per diameter").

    python3 docs/figures/equivalent_disc.py RUNS_DIR [OUT.png]

RUNS_DIR holds one folder per run named v{V}_{n} (V in m/s, n particles per diameter), each with the
``history.json`` and ``scene.json`` that ``sphv run`` (or a point of ``sphv sweep
docs/sweeps/equivalent_disc.yaml``) writes.  Plots the equivalent-disc spread and the crystallized
fraction at contact + D0/(2V) and + D0/V against the resolution, with the Richardson values and GCI
bars of ``sphv.sweep.extrapolate``."""
import json
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sphv.impact import at_time  # noqa: E402
from sphv.sweep import extrapolate  # noqa: E402


def load(runs: Path):
    out = {}
    for d in sorted(runs.glob("v*_*")):
        V, n = (float(s) for s in d.name[1:].split("_"))
        hist = json.loads((d / "history.json").read_text())
        drop = json.loads((d / "scene.json").read_text())["scene"]["drop"]        # SI values
        tau, t_c = drop["diameter"] / drop["velocity"], drop["gap"] / drop["velocity"]   # impact_time_scale
        imp = [h for h in hist if h["stage"] == "impact"]
        out.setdefault(V, {})[int(n)] = {
            "spread_factor_rms_max": max(h.get("spread_factor_rms") or 0.0 for h in imp),
            "c_half": at_time(hist, "crystallized_fraction", t_c + 0.5 * tau),
            "c_tau": at_time(hist, "crystallized_fraction", t_c + tau)}
    return out


def main(runs, png):
    data = load(Path(runs))
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    for ci, (V, rows) in enumerate(sorted(data.items())):
        ns = sorted(rows)
        for ax, key, mk, label in ((axs[0], "spread_factor_rms_max", "o-", ""),
                                   (axs[1], "c_half", "o--", "at D0/2V"), (axs[1], "c_tau", "s-", "at D0/V")):
            ys = [rows[n][key] for n in ns]
            ax.plot(ns, ys, mk, c=f"C{ci}", ms=4, label=f"{V:g} m/s {label}".strip())
            e = extrapolate(ns, ys)
            if e.get("error") is not None:
                ax.errorbar([ns[-1] * 1.5], [e["value"]], yerr=[e["error"]], fmt="D" if key == "c_half" else "s",
                            c=f"C{ci}", mec="k", capsize=3, lw=0.8)
    for ax in axs:
        ax.set_xscale("log", base=2)
        ax.set_xlabel("particles per diameter (Richardson value beside the finest level)")
        ax.legend(fontsize=7)
    axs[0].set_ylabel("equivalent-disc spread D_rms / D0 (largest)")
    axs[1].set_ylabel("crystallized fraction of the drop")
    axs[0].set_title("equivalent-disc spread, (r, z), Monaghan", fontsize=9)
    axs[1].set_title("crystallized at a fixed moment after contact", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(png)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "docs/figures/equivalent_disc.png")
