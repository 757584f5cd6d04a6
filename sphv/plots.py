"""Figures of a drop-impact run and of a study (matplotlib, Agg backend, PNG)."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def frame_at(out, t):
    """(x, material, liquid fraction) of the run's frame nearest to time t (s), read back with meshio."""
    import xml.etree.ElementTree as ET

    import meshio
    out = Path(out)
    sets = ET.parse(out / "particles.pvd").getroot().findall("./Collection/DataSet")
    best = min(sets, key=lambda d: abs(float(d.get("timestep")) - t))
    m = meshio.read(out / best.get("file"))
    return m.points, m.point_data["material"], m.point_data.get("liquid_fraction"), float(best.get("timestep"))


def cross_section(ax, x, mat, f, sc, title="", spread=None):
    """Mid-plane cross-section coloured as in the seed's Fig. 1: melt red, crystallized drop green,
    substrate grey (mushy particles orange).  Quarter scenes are mirrored about the axis."""
    dim, dx = sc.dim, sc.dx
    if dim == 3:
        sel = np.abs(x[:, 1]) < dx if sc.geometry == "full" else x[:, 1] < dx
    else:
        sel = np.ones(len(x), bool)
    X, Z = x[sel, 0], x[sel, dim - 1]
    mat = np.asarray(mat)[sel]
    f = np.asarray(f)[sel] if f is not None else np.zeros(sel.sum())
    col = np.where(mat == 1, "0.6", np.where(f >= 1.0, "tab:red", np.where(f > 0, "tab:orange", "tab:green")))
    if sc.geometry in ("quarter", "axisymmetric"):      # mirrored about the axis
        X, Z, col = np.r_[X, -X], np.r_[Z, Z], np.r_[col, col]
    um = 1e6
    half = (0.5 * (spread or 2.5) * sc.drop.diameter + 3 * dx) * um
    keep = np.abs(X * um) <= half
    ax.set_xlim(-half, half)
    ax.set_ylim(-min(sc.substrate.thickness * um, 3 * dx * um + 2), 1.2 * sc.drop.diameter * um)
    ax.set_aspect("equal")
    w_pt = ax.get_window_extent().width * 72.0 / ax.figure.dpi       # axes width in points
    side = 0.8 * dx * um * w_pt / (2 * half)                         # a particle's spacing, in points
    ax.scatter(X[keep] * um, Z[keep] * um, c=list(col[keep]), s=side ** 2, marker="s", linewidths=0)
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("z (µm)")
    ax.set_title(title, fontsize=8)


def budget_panel(ax, history):
    """Each channel of the impact energy (``budget_share`` of the history's measures) against time."""
    rows = [h for h in history if h.get("budget_share")]
    if not rows:
        ax.set_axis_off()
        return
    t = np.array([h["t"] for h in rows]) * 1e9
    for key, val in rows[-1]["budget_share"].items():
        if isinstance(val, dict):
            continue
        ax.plot(t, [h["budget_share"].get(key, np.nan) * 100 for h in rows], label=key.replace("_", " "))
    ax.set_xlabel("t (ns)")
    ax.set_ylabel("% of the impact energy")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=8)
    ax.set_title("where the impact energy goes (cumulative)", fontsize=9)


def run_figures(p, sc, history, out: Path):
    plt = _plt()
    out = Path(out)
    imp = [h for h in history if h["stage"] == "impact"]
    spread = max(h["spread_factor"] for h in imp) if imp else None
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.0))
    x, mat, f, t = frame_at(out, imp[-1]["t"] if imp else 0.0)
    cross_section(axs[0], x, mat, f, sc, f"end of impact, t = {t * 1e9:.1f} ns", spread)
    nr = p.n_real
    cross_section(axs[1], p.fields["x"][:nr], p.fields["mat"][:nr], p.fields["f"][:nr] if "f" in p else None, sc,
                  f"end of run, t = {history[-1]['t'] * 1e9:.0f} ns" if history else "end of run", spread)
    fig.suptitle(f"{sc.name}: V = {sc.drop.velocity:g} m/s (red melt, orange mushy, green crystallized drop, "
                 "grey substrate)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "cross_section.png", dpi=130)
    plt.close(fig)
    t = np.array([h["t"] for h in imp]) * 1e9
    fig, (ax, axb) = plt.subplots(1, 2, figsize=(11, 3.5))
    ax.plot(t, [h["energy_error"] * 100 for h in imp], label="(E - E0) / KE0")
    ax.plot(t, [h["ke_over_ke0"] * 100 for h in imp], label="KE / KE0")
    ax.axhline(4, ls=":", c="k", lw=0.8)
    ax.axhline(-4, ls=":", c="k", lw=0.8, label="seed's 4 % criterion")
    ax.set_xlabel("t (ns)")
    ax.set_ylabel("%")
    ax.legend(fontsize=8)
    ax.set_title("energy during the impact stage", fontsize=9)
    budget_panel(axb, imp)
    fig.tight_layout()
    fig.savefig(out / "energy.png", dpi=130)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ta = np.array([h["t"] for h in history]) * 1e9
    ax.plot(ta, [h["spread_factor"] for h in history], label="spread factor D/D0")
    ax2 = ax.twinx()
    ax2.plot(ta, [h["crystallized_fraction"] for h in history], "g--", label="crystallized fraction")
    ax2.plot(ta, [h["detached_fraction"] for h in history], "r:", label="detached fraction")
    ax2.set_ylim(0, 1)
    ax.set_xscale("symlog", linthresh=max(ta[-1] / 50, 1e-3) if len(ta) else 1)
    if len(ta):
        ax.set_xlim(0, ta.max())
    ax.set_xlabel("t (ns)")
    ax.set_ylabel("D / D0")
    ax2.set_ylabel("mass fraction of the drop")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="center right")
    fig.tight_layout()
    fig.savefig(out / "spread.png", dpi=130)
    plt.close(fig)


def study_figure(rows, out: Path, finals=()):
    """Crystallized (at the end of the impact stage and at the end of the run) and detached
    fractions, and the maximum spread factor (the largest distance and, dashed, the equivalent disc),
    against impact velocity (one line per resolution),
    beside the splat correlations of docs/references.md §4; and the end-of-impact cross-sections
    (rows: velocity, columns: resolution)."""
    plt = _plt()
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    ppds = sorted({r["particles_per_diameter"] for r in rows})
    for k, ppd in enumerate(ppds):
        rr = sorted((r for r in rows if r["particles_per_diameter"] == ppd), key=lambda r: r["velocity_m_s"])
        V = [r["velocity_m_s"] for r in rr]
        c = f"C{k}"
        axs[0].plot(V, [r["crystallized_fraction_end_of_impact"] for r in rr], "o-", c=c,
                    label=f"crystallized at end of impact, {ppd}/D")
        axs[0].plot(V, [r["crystallized_fraction"] for r in rr], "^:", c=c, label=f"crystallized at end of run, {ppd}/D")
        axs[0].plot(V, [r["detached_fraction"] for r in rr], "x--", c=c, label=f"detached, {ppd}/D")
        axs[1].plot(V, [r["spread_factor_max"] for r in rr], "o-", c=c, label=f"SPH, {ppd}/D")
        if all(r.get("spread_factor_rms_max") is not None for r in rr):
            axs[1].plot(V, [r["spread_factor_rms_max"] for r in rr], "s--", c=c, mfc="none", ms=4,
                        label=f"SPH, equivalent disc, {ppd}/D")
    Vs = np.linspace(min(r["velocity_m_s"] for r in rows), max(r["velocity_m_s"] for r in rows), 50)
    if rows and rows[0].get("reynolds_per_velocity"):
        Re = rows[0]["reynolds_per_velocity"] * Vs
        axs[1].plot(Vs, 0.5 * Re ** 0.25, "k:", label="Pasandideh-Fard et al. 1996, We → ∞: 0.5 Re^0.25")
        axs[1].plot(Vs, 1.16 * Re ** 0.125, "k-.", lw=0.8, label="Jones 1971: 1.16 Re^0.125")
    axs[1].plot([100, 150, 200], [1.79, 1.97, 2.12], "ks", mfc="none",
                label="Pasandideh-Fard et al. 1998 with solidification\n(recalled form, docs/references.md §4d, unverified)")
    axs[0].axhline(0.2, c="0.5", lw=0.8, ls=":")
    axs[0].text(Vs[0], 0.21, "seed: < 20 % above ~150 m/s", fontsize=7, color="0.4")
    axs[0].set_xlabel("impact velocity (m/s)")
    axs[0].set_ylabel("mass fraction of the drop")
    axs[0].set_ylim(-0.02, 1.02)
    axs[0].legend(fontsize=6, ncol=1)
    axs[1].set_xlabel("impact velocity (m/s)")
    axs[1].set_ylabel("D / D0")
    axs[1].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(Path(out) / "study.png", dpi=130)
    plt.close(fig)
    if finals:
        Vv = sorted({sc.drop.velocity for _, sc in finals})
        nn = sorted({sc.drop.particles_per_diameter for _, sc in finals})
        fig, axs = plt.subplots(len(Vv), len(nn), figsize=(3.6 * len(nn), 1.9 * len(Vv)), squeeze=False)
        for folder, sc in finals:
            r = next(r for r in rows if r["folder"] == str(folder))
            x, mat, f, t = frame_at(folder, r["impact_time_s"])
            ax = axs[Vv.index(sc.drop.velocity)][nn.index(sc.drop.particles_per_diameter)]
            cross_section(ax, x, mat, f, sc, f"V = {sc.drop.velocity:g} m/s, {sc.drop.particles_per_diameter}/D, "
                          f"t = {t * 1e9:.0f} ns", r["spread_factor_max"])
        fig.suptitle("end of the impact stage (red melt, green crystallized drop, grey substrate)", fontsize=9)
        fig.tight_layout()
        fig.savefig(Path(out) / "study_cross_sections.png", dpi=130)
        plt.close(fig)
