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


def _band(est, keys_at, t):
    """The error bar of a time series (in its units), interpolated linearly in time between the moments the error
    model covers ((time, measure key) pairs); NaN (no band) where a moment's measure has no error bar."""
    pts = [(tm, (est.get(k) or {}).get("absolute")) for tm, k in keys_at if tm is not None]
    pts = [(tm, np.nan if e is None else e) for tm, e in sorted(pts)]
    if not pts:
        return np.full(len(t), np.nan)
    ts, es = np.array(pts, dtype=float).T
    return np.where((t >= ts[0]) & (t <= ts[-1]), np.interp(t, ts, es), np.nan)


def run_figures(p, sc, history, out: Path, summary=None):
    """A run's figures: its cross-section at contact + D0/(2V), + D0/V, the end of the impact and the end of the
    run (``cross_section.png``); the energy (``energy.png``); the spread and the crystallized fraction against
    time with the error model's band (``spread.png``); for (r, z) runs the splat revolved into 3D
    (``splat3d.png``, and ``splat3d.vtu`` for ParaView)."""
    from .impact import impact_time_scale
    plt = _plt()
    out = Path(out)
    summary = summary or {}
    imp = [h for h in history if h["stage"] == "impact"]
    spread = max(h["spread_factor"] for h in imp) if imp else None
    tau, t_c = impact_time_scale(sc)
    t_imp = imp[-1]["t"] if imp else 0.0
    panels = [(t_c + 0.5 * tau, "contact + D0/(2V)"), (t_c + tau, "contact + D0/V"), (t_imp, "end of impact")]
    fig, axs = plt.subplots(2, 2, figsize=(10, 5.6))
    axs = axs.ravel()
    for ax, (tw, what) in zip(axs, panels):
        x, mat, f, t = frame_at(out, tw)
        cross_section(ax, x, mat, f, sc, f"{what}: t = {t * 1e9:.1f} ns", spread)
    nr = p.n_real
    cross_section(axs[-1], p.fields["x"][:nr], p.fields["mat"][:nr], p.fields["f"][:nr] if "f" in p else None, sc,
                  f"end of run, t = {history[-1]['t'] * 1e9:.0f} ns" if history else "end of run", spread)
    fig.suptitle(f"{sc.name}: V = {sc.drop.velocity:g} m/s, {sc.drop.particles_per_diameter}/D, {sc.geometry} (red "
                 "melt, orange mushy, green crystallized drop, grey substrate)", fontsize=9)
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
    spread_figure(history, sc, summary, out / "spread.png")
    if sc.geometry == "axisymmetric":
        splat3d(p, sc, out, history)


def spread_figure(history, sc, summary, path):
    """The spread factors and the crystallized and detached fractions against time; where the run carries the
    error model's estimates (``summary['error_estimates']``) each with its error band: the spread's bar is its
    largest value's, the crystallized fraction's interpolated between contact + D0/(2V), + D0/V, + 2 D0/V and
    the end."""
    from .impact import impact_time_scale
    plt = _plt()
    est = ((summary or {}).get("error_estimates") or {}).get("measures") or {}
    tau, t_c = impact_time_scale(sc)
    fig, ax = plt.subplots(figsize=(7, 3.8))
    ta = np.array([h["t"] for h in history])
    tn = ta * 1e9
    ax2 = ax.twinx()
    series = [(ax, "spread_factor", "spread factor D_max/D0", "C0", "-",
               [(ta[0] if len(ta) else 0.0, "spread_factor_max"), (ta[-1] if len(ta) else 0.0, "spread_factor_max")]),
              (ax, "spread_factor_rms", "equivalent-disc spread D_rms/D0", "C1", "-",
               [(ta[0] if len(ta) else 0.0, "spread_factor_rms_max"), (ta[-1] if len(ta) else 0.0,
                                                                         "spread_factor_rms_max")]),
              (ax2, "crystallized_fraction", "crystallized fraction", "g", "--",
               [(t_c + 0.5 * tau, "crystallized_fraction_at_half_tau"), (t_c + tau, "crystallized_fraction_at_tau"),
                (t_c + 2 * tau, "crystallized_fraction_at_2tau"),
                (ta[-1] if len(ta) else None, "crystallized_fraction")]),
              (ax2, "detached_fraction", "detached fraction", "r", ":", [])]
    banded = False
    for axis, key, label, colour, ls, at in series:
        y = np.array([h.get(key, np.nan) if h.get(key) is not None else np.nan for h in history], dtype=float)
        if not np.isfinite(y).any():
            continue
        axis.plot(tn, y, ls, color=colour, label=label)
        if est and at:
            conv = {k: v for k, v in est.items() if v.get("converged")}     # a first-order bar is no band
            e = _band(conv, at, ta)
            ok = np.isfinite(e)
            if ok.any():
                axis.fill_between(tn, y - e, y + e, where=ok, color=colour, alpha=0.2, lw=0)
                banded = True
    sa = (est.get("spread_factor_rms_at_tau") or {})
    val = (summary or {}).get("spread_factor_rms_at_tau")
    if val is not None and sa.get("absolute") is not None:
        ax.errorbar([(t_c + tau) * 1e9], [val], yerr=[sa["absolute"]], fmt="D", color="C1", capsize=3, ms=4,
                    label="D_rms/D0 at contact + D0/V" + ("" if sa.get("converged") else " (not converged)"))
        banded = banded or bool(sa.get("converged"))
    ax2.set_ylim(0, 1)
    top = max((h.get("spread_factor") or 0.0) for h in history) if history else 1.0
    ax.set_ylim(0, 1.5 * max(top, 1.0))
    if len(tn):
        ax.set_xscale("symlog", linthresh=max(tn[-1] / 50, 1e-3))
        ax.set_xlim(0, tn.max())
    for frac, name in ((0.5, "D0/(2V)"), (1.0, "D0/V")):
        ax.axvline((t_c + frac * tau) * 1e9, c="0.7", lw=0.7, ls=":")
    ax.set_xlabel("t (ns)")
    ax.set_ylabel("D / D0")
    ax2.set_ylabel("mass fraction of the drop")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")
    how = ("bars and bands: the error model's at this resolution (sphv.accuracy); none for a measure its ladder "
           "does not converge"
           if banded else "no error bands: " + (((summary or {}).get("error_estimates") or {}).get("why")
                                               or "no converged error model for these measures"))
    ax.set_title(how, fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


#: azimuthal copies of a ring in the revolved view (ParaView file and picture)
REVOLVE_COPIES = 96


def splat3d(p, sc, out: Path, history=None):
    """An (r, z) run's splat revolved into 3D: the drop's rings at REVOLVE_COPIES azimuths at the end of the run
    (``splat3d.vtu``: a ParaView point cloud with the frame's fields) and a picture of it as the impact ends,
    from above at an angle, coloured by phase (``splat3d.png``)."""
    import meshio

    from .output import frame_data, revolve
    plt = _plt()
    out = Path(out)
    nr = p.n_real
    drop = p.fields["mat"][:nr] == 0
    pts = np.ascontiguousarray(p.fields["x"][:nr][drop], dtype=np.float64)
    data = {k: v[drop] for k, v in frame_data(p).items()}
    p3, d3 = revolve(pts, data, REVOLVE_COPIES)
    meshio.write(out / "splat3d.vtu", meshio.Mesh(p3, [("vertex", np.arange(len(p3), dtype=np.int64)[:, None])],
                                                  point_data=d3), binary=True)
    imp = [h for h in (history or []) if h.get("stage") == "impact"]
    shown = "the end"
    if imp:                                 # the picture: the splat as the impact ends (its melt still visible)
        x, mat, fl, t = frame_at(out, imp[-1]["t"])
        dm = np.asarray(mat) == 0
        fv = np.zeros(int(dm.sum())) if fl is None else np.asarray(fl)[dm]
        p3, d3 = revolve(np.ascontiguousarray(x[dm, :2]), {"liquid_fraction": fv}, REVOLVE_COPIES)
        shown = f"the end of the impact, t = {t * 1e9:.1f} ns"
    f = d3.get("liquid_fraction", np.zeros(len(p3)))
    col = np.where(f >= 1.0, "tab:red", np.where(f > 0, "tab:orange", "tab:green"))
    um = 1e6
    fig = plt.figure(figsize=(6, 4.5))
    ax = fig.add_subplot(projection="3d")
    rmax = float(np.abs(pts[:, 0]).max()) * um if len(pts) else 1.0
    th = np.linspace(0, 2 * np.pi, 145)
    for rr in (0.5 * rmax, rmax, 1.15 * rmax):          # the substrate's surface, as rings (a surface would hide the drop)
        ax.plot(rr * np.cos(th), rr * np.sin(th), 0.0 * th, color="0.6", lw=0.6)
    order = np.argsort(p3[:, 2])
    ax.scatter(p3[order, 0] * um, p3[order, 1] * um, p3[order, 2] * um, c=list(col[order]), s=1.5, depthshade=False,
               linewidths=0)
    ax.set_box_aspect((1, 1, max(0.3, float(np.ptp(p3[:, 2])) * um / (2 * rmax) if len(p3) else 0.3)))
    ax.set_zticks([0, round(float(p3[:, 2].max()) * um, 1)] if len(p3) else [0])
    ax.view_init(elev=18, azim=-60)
    ax.set_xlabel("x (µm)")
    ax.set_ylabel("y (µm)")
    ax.set_zlabel("z (µm)")
    ax.set_title(f"{sc.name}: the splat at {shown}, revolved ((r, z) run, {sc.drop.particles_per_diameter}/D)\n"
                 "red melt, orange mushy, green crystallized; grey rings: the substrate's surface", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "splat3d.png", dpi=130)
    plt.close(fig)


def _yerr(rows, key):
    """The error model's bars of a measure over a study's rows (``error_estimates``; None where a row has none)."""
    bars = [(((r.get("error_estimates") or {}).get("measures") or {}).get(key) or {}).get("absolute") for r in rows]
    return None if all(b is None for b in bars) else [np.nan if b is None else b for b in bars]


def study_figure(rows, out: Path, finals=()):
    """Crystallized (at the end of the impact stage and at the end of the run) and detached
    fractions, and the maximum spread factor (the largest distance and, dashed, the equivalent disc),
    against impact velocity (one line per resolution, with the error model's bars where the runs carry them),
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
        axs[0].errorbar(V, [r["crystallized_fraction"] for r in rr], yerr=_yerr(rr, "crystallized_fraction"),
                        fmt="^:", c=c, capsize=2, label=f"crystallized at end of run, {ppd}/D")
        axs[0].plot(V, [r["detached_fraction"] for r in rr], "x--", c=c, label=f"detached, {ppd}/D")
        axs[1].errorbar(V, [r["spread_factor_max"] for r in rr], yerr=_yerr(rr, "spread_factor_max"), fmt="o-", c=c,
                        capsize=2, label=f"SPH, {ppd}/D")
        if all(r.get("spread_factor_rms_max") is not None for r in rr):
            axs[1].errorbar(V, [r["spread_factor_rms_max"] for r in rr], yerr=_yerr(rr, "spread_factor_rms_max"),
                            fmt="s--", c=c, mfc="none", ms=4, capsize=2, label=f"SPH, equivalent disc, {ppd}/D")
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


def converge_figure(speeds: dict, path):
    """Run time against error of a ladder (``sphv run --converge``): each level's wall time and its relative
    distance from the extrapolated value, per measure, one panel per speed; the finest level's GCI as a bar."""
    from .accuracy import name
    plt = _plt()
    keys = ("spread_factor_rms_max", "spread_factor_max", "crystallized_fraction_at_half_tau",
            "crystallized_fraction_at_tau", "crystallized_fraction")
    fig, axs = plt.subplots(1, len(speeds), figsize=(5.2 * len(speeds), 3.8), squeeze=False)
    for ax, (v, sp) in zip(axs[0], speeds.items()):
        wall = np.array(sp["wall_s"], dtype=float)
        for k, m in enumerate(keys):
            e = sp["measures"].get(m)
            if not e or e.get("value") in (None, 0):
                continue
            err = np.array([np.nan if x is None else x for x in e["level_errors"]], dtype=float)
            ok = np.isfinite(err) & (err > 0)
            if not ok.any():
                continue
            lab = name(m) + ("" if e.get("converged") else " (not converged)")
            ax.loglog(wall[ok], err[ok], "o-" if e.get("converged") else "x:", color=f"C{k}", label=lab)
            if e.get("gci_relative"):
                ax.errorbar([wall[-1]], [e["gci_relative"]], fmt="_", color=f"C{k}", ms=12)
        for w, n in zip(wall, sp["resolutions"]):
            ax.annotate(f"{n}/D", (w, ax.get_ylim()[0]), fontsize=6, ha="center", va="bottom")
        ax.set_xlabel("wall time of the level (s)")
        ax.set_ylabel("|f(n) - f_extrapolated| / |f_extrapolated|")
        ax.set_title(f"{v} m/s (bar: the finest level's GCI)", fontsize=9)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
