"""Figures of a drop-impact run and of a study (matplotlib, Agg backend, PNG)."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def cross_section(ax, p, sc, title=""):
    """Mid-plane cross-section coloured as in the seed's Fig. 1: melt red, crystallized drop green,
    substrate grey (mushy particles orange).  Quarter scenes are mirrored about the axis."""
    nr = p.n_real
    x = p.fields["x"][:nr]
    dim, dx = sc.dim, sc.dx
    if dim == 3:
        sel = np.abs(x[:, 1]) < dx if sc.geometry == "full" else x[:, 1] < dx
    else:
        sel = np.ones(nr, bool)
    X, Z = x[sel, 0], x[sel, dim - 1]
    mat = p.fields["mat"][:nr][sel]
    f = p.fields["f"][:nr][sel] if "f" in p else np.zeros(sel.sum())
    col = np.where(mat == 1, "0.6", np.where(f >= 1.0, "tab:red", np.where(f > 0, "tab:orange", "tab:green")))
    if sc.geometry == "quarter":
        X, Z, col = np.r_[X, -X], np.r_[Z, Z], np.r_[col, col]
    um = 1e6
    s = max(0.5, (72 * 4.0 / (np.ptp(X) / dx + 1)) ** 2)
    ax.scatter(X * um, Z * um, c=list(col), s=s, marker="s", linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("z (µm)")
    ax.set_title(title, fontsize=9)


def run_figures(p, sc, history, out: Path):
    plt = _plt()
    out = Path(out)
    fig, ax = plt.subplots(figsize=(8, 3.2))
    cross_section(ax, p, sc, f"{sc.name}: V = {sc.drop.velocity:g} m/s, end of run "
                  "(red melt, orange mushy, green crystallized drop, grey substrate)")
    fig.tight_layout()
    fig.savefig(out / "cross_section.png", dpi=130)
    plt.close(fig)
    imp = [h for h in history if h["stage"] == "impact"]
    t = np.array([h["t"] for h in imp]) * 1e9
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(t, [h["energy_error"] * 100 for h in imp], label="(E - E0) / KE0")
    ax.plot(t, [h["ke_over_ke0"] * 100 for h in imp], label="KE / KE0")
    ax.axhline(4, ls=":", c="k", lw=0.8)
    ax.axhline(-4, ls=":", c="k", lw=0.8, label="seed's 4 % criterion")
    ax.set_xlabel("t (ns)")
    ax.set_ylabel("%")
    ax.legend(fontsize=8)
    ax.set_title("energy during the impact stage", fontsize=9)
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
    """Crystallized / detached fractions and spread factor against impact velocity (one line per
    resolution), with the zero-surface-tension Pasandideh-Fard limit 0.5 Re^0.25 for the spread."""
    plt = _plt()
    fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
    ppds = sorted({r["particles_per_diameter"] for r in rows})
    for ppd in ppds:
        rr = sorted((r for r in rows if r["particles_per_diameter"] == ppd), key=lambda r: r["velocity_m_s"])
        V = [r["velocity_m_s"] for r in rr]
        axs[0].plot(V, [r["crystallized_fraction"] for r in rr], "o-", label=f"crystallized on substrate, {ppd}/D")
        axs[0].plot(V, [r["detached_fraction"] for r in rr], "s--", label=f"detached, {ppd}/D")
        axs[1].plot(V, [r["spread_factor_max"] for r in rr], "o-", label=f"SPH max spread, {ppd}/D")
    Vs = np.linspace(min(r["velocity_m_s"] for r in rows), max(r["velocity_m_s"] for r in rows), 50)
    if rows and rows[0].get("reynolds_per_velocity"):
        Re = rows[0]["reynolds_per_velocity"] * Vs
        axs[1].plot(Vs, 0.5 * Re ** 0.25, "k:", label="Pasandideh-Fard, We → ∞: 0.5 Re^0.25")
    axs[0].axhline(0.2, c="0.5", lw=0.8, ls=":")
    axs[0].set_xlabel("impact velocity (m/s)")
    axs[0].set_ylabel("mass fraction of the drop")
    axs[0].legend(fontsize=7)
    axs[1].set_xlabel("impact velocity (m/s)")
    axs[1].set_ylabel("D_max / D0")
    axs[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(Path(out) / "study.png", dpi=130)
    plt.close(fig)
    if finals:
        fig, axs = plt.subplots(1, len(finals), figsize=(4.2 * len(finals), 2.8), squeeze=False)
        for ax, (p, sc) in zip(axs[0], finals):
            cross_section(ax, p, sc, f"V = {sc.drop.velocity:g} m/s, {sc.drop.particles_per_diameter}/D")
        fig.tight_layout()
        fig.savefig(Path(out) / "study_cross_sections.png", dpi=130)
        plt.close(fig)
