"""The benchmark report (``sphv bench report``): every benchmark's last result (``OUT/NAME.json``,
written by ``sphv bench NAME``) collected into one Markdown and one JSON file with the date of each
run and the machine, and, with ``--docs``, the JSON and the benchmarks' figures copied to ``docs/data/bench/``,
from which the documentation site's Benchmarks page is generated (:func:`sphv.docgen.benchmarks_page`), so
that no figure there is typed by hand.

A benchmark without a result is listed as not run.  Each formatter below reads its benchmark's
record as that benchmark writes it; a ratio to the pair-loop ceiling is always one measured in the
same run (:mod:`benchmarks.ceiling`), since this machine is shared and noisy.
"""
from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

from sphv.provenance import machine

NAMES = ("ceiling", "bar", "mechanics", "impact", "axisymmetric", "conduction", "stefan", "tgv")
DOCS = Path(__file__).resolve().parents[1] / "docs" / "data" / "bench"


def _f(v, fmt=".3g"):
    return "-" if v is None else format(v, fmt)


def _bar(rec):
    rows = ["| threads | pair loop | wall, 2 000 steps | against PySPH 1.0b2 | particle-evaluations/s | of the ceiling | "
            "final height |", "|---|---|---|---|---|---|---|"]
    for r in rec["runs"]:
        vs = f"{r['speedup_vs_peer']:.2f}x its {r['peer_s']:.1f} s" if r.get("speedup_vs_peer") else "-"
        rows.append(f"| {r['threads']} | {r.get('pair_loop', 'gather')} | {r['wall_s']:.2f} s | {vs} | "
                    f"{_f(r.get('evaluations_per_s'))} | "
                    f"{_f(r.get('ratio_to_ceiling'))} | {r['final_height_mm']:.4f} mm |")
    peer = rec.get("peer_measured")
    head = (f"**2D Taylor bar** (`sphv bench bar`): PySPH's own elastic-plastic example rebuilt, {rec['particles']} "
            f"particles, {rec['steps']} steps of 1 ns, Heun. 'Against PySPH' divides the issue's measurement of the "
            f"peer on this machine (24.5-25.4 s, 14.1 s with 2 threads; another day)"
            + (", and the peer was also run in this run, alternating with sphv's half-pair bar (the table after)."
               if peer else "; no PySPH was at hand in this run."))
    out = [head, "", *rows]
    if peer:
        out += ["", "| threads | PySPH 1.0b2, its own example | sphv, half-pair | PySPH / sphv, median of the pairs |",
                "|---|---|---|---|"]
        for r in peer:
            out.append(f"| {r['threads']} | {' / '.join(f'{v:.1f}' for v in r['peer_s'])} s | "
                       f"{' / '.join(f'{v:.1f}' for v in r['sphv_half_s'])} s | **{r['ratio_median']:.2f}x** |")
    return out


def _mechanics(rec):
    kinds = [k for k in ("conduction", "fluid", "solid", "thermo-mechanics", "solid-riemann", "solid-half",
                         "thermo-mechanics-half") if k + "_step_s" in rec["runs"][0]]
    strict = "ceiling_strict_loops_per_s" in rec["runs"][0]
    rows = ["| threads | ceiling, loops/s | " + " | ".join(kinds) + " |", "|---" * (len(kinds) + 2) + "|"]
    for r in rec["runs"]:
        ceil = _f(r.get('ceiling_loops_per_s')) + (f" ({_f(r['ceiling_strict_loops_per_s'])})" if strict else "")
        rows.append(f"| {r['threads']} | {ceil} | "
                    + " | ".join(f"{r[k + '_step_s']:.3f} s ({_f(r.get(k + '_ratio'), '.2f')}"
                                 + (f"; {_f(r.get(k + '_ratio_strict'), '.2f')}" if strict else "") + ")"
                                 for k in kinds) + " |")
    return [f"**3D step** (`sphv bench mechanics`): {rec['particles']} particles of 36NHTU at 1380 K, cubic spline "
            f"h = 1.3 dx, lists with the 20 % skin, swept cut to 1.04 x the support; step time (particle-steps/s over the ceiling's loops/s"
            + ("; then over the same loop compiled without fastmath, as sphv's loops are, whose rate is the ceiling "
               "column's second figure" if strict else "") + "). "
            f"Neighbour rebuild {rec['neighbour_rebuild_s']:.2f} s.", "", *rows]


def _impact(rec):
    return [f"**Preview drop impact** (`sphv bench impact`, {rec['particles_per_diameter']} per diameter, quarter 3D, "
            f"{rec['particles']} particles): impact stage {rec['impact_steps']} steps ({rec['impact_simulated_ns']:.1f} ns) "
            f"in {rec['wall_impact_s']:.1f} s = {rec['impact_particle_evaluations_per_s']:.3g} particle-evaluations/s, "
            f"**{rec['ratio_evaluations_to_ceiling']:.3f}** of the ceiling's {rec['ceiling_particle_sweeps_per_s']:.3g} "
            f"sweeps/s (timed before and after the run)"
            + (f", **{rec['ratio_interleaved_median']:.3f}** interleaved (the median over {rec['interleaved_blocks']} blocks "
               f"of steps, each against a ceiling sweep timed just before it; range "
               f"{rec['ratio_interleaved_range'][0]:.3f}-{rec['ratio_interleaved_range'][1]:.3f})"
               if rec.get("interleaved_blocks") else "")
            + (f"; against the ceiling's sweep run on the preview's own lists ({rec['candidates_per_particle']:.0f} "
               f"candidates a particle, mirror ghosts among them, against the lattice's "
               f"{rec['ceiling_neighbours_per_particle']:.0f}), interleaved as well: **{rec['ratio_own_lists_median']:.3f}**"
               if math.isfinite(rec.get("ratio_own_lists_median", math.nan)) else "")
            + (f"; against the lattice ceiling's loop compiled without fastmath, as sphv's loops are, interleaved: "
               f"**{rec['ratio_strict_median']:.3f}**" if math.isfinite(rec.get("ratio_strict_median", math.nan)) else "")
            + (f"; its half-pair momentum sweep alone (one call's state, timed between the two ceilings' sweeps): "
               f"{rec['ratio_sweep_alone']:.3f} of the ceiling, {rec['ratio_sweep_alone_strict']:.3f} of the strict one"
               if math.isfinite(rec.get("ratio_sweep_alone", math.nan)) else "")
            + f"; thermal stage {rec['thermal_simulated_ns']:.0f} ns in {rec['wall_thermal_s']:.2f} s; "
            f"whole run {rec['wall_total_s']:.1f} s (`sphv run --explain` estimated {rec['estimate_s']:.0f} s); "
            f"largest energy error {rec['energy_error_max']:.2%}."]


def _axisymmetric(rec):
    a, b = rec["axisymmetric"], rec["2d"]
    c = rec.get("2d_equal_count")
    eq = "" if c is None else (
        f"2D at {c['particles_per_diameter']} per diameter, {c['particles']} particles (the (r, z) run's count), "
        f"{c['impact_steps']} steps, {c['wall_impact_s']:.1f} s; cost of a particle evaluation (r, z) / 2D at equal "
        f"particle count **{rec['cost_per_particle_evaluation_axisymmetric_over_2d_equal_count']:.2f}**, at equal spacing ")
    return [f"**(r, z) against 2D** (`sphv bench axisymmetric`, the seed's drop at 150 m/s, "
            f"{rec['particles_per_diameter']} per diameter, impact stage): (r, z) {a['particles']} particles, "
            f"{a['impact_steps']} steps, {a['wall_impact_s']:.1f} s; 2D at the same spacing {b['particles']} particles, "
            f"{b['impact_steps']} steps, {b['wall_impact_s']:.1f} s; " + (eq or "cost of a particle evaluation (r, z) / 2D ")
            + f"{rec['cost_per_particle_evaluation_axisymmetric_over_2d']:.2f}; of the 2D ceiling "
            f"{rec['axisymmetric_evaluations_to_ceiling']:.3f} / {rec['2d_evaluations_to_ceiling']:.3f}."]


def _conduction(rec):
    out = []
    st = rec.get("start")
    if st:
        out.append(f"**Start-up** (`sphv bench conduction`): {st['cold']['to_first_result_s']:.1f} s from a fresh "
                   f"interpreter to a finished small run with an empty numba cache (compilation), "
                   f"{st['warm']['to_first_result_s']:.2f} s with it filled ({st['warm']['import_s']:.2f} s of it imports).")
    tp = rec.get("throughput")
    if tp:
        cells = "; ".join(f"{r['threads']} thread(s): pairwise {_f(r.get('pairwise_ratio'), '.2f')}, seed "
                          f"{_f(r.get('seed_ratio'), '.2f')}" for r in tp["runs"])
        out.append(f"**3D conduction step**, {tp['particles']} particles, {tp['neighbours_per_particle']:.0f} neighbours, "
                   f"of the ceiling: {cells}.")
    for case, d in (rec.get("error_vs_time") or {}).items():
        fin = [r for r in d["sph"] if r["variant"] == "pairwise/cubic"][-1]
        fem = fin.get("fem_time_to_same_error_s")
        out.append(f"**Error against time, {case}**: SPH (pairwise, cubic) L2 {fin['L2']:.2g} in {fin['wall_s']:.3g} s; "
                   f"scikit-fem (P1, BDF2) reaches it in {_f(fem)} s.")
    return [" ".join(out)] if out else []


def _stefan(rec):
    out = []
    pc = rec.get("phase_cost")
    if pc:
        r = pc["runs"][0]
        out.append(f"**Phase update cost** (`sphv bench stefan`): enthalpy {r['enthalpy_update_over_sweep']:.1%}, "
                   f"apparent {r['apparent_update_over_sweep']:.1%} of one 3D conduction sweep.")
    fe = rec.get("front_error_vs_time")
    if fe:
        rows = [r for r in fe["sph"] if r["variant"] == "pairwise/enthalpy"]
        cells = "; ".join(f"N = {r['n']}: {r['front_err']:.1e} in {r['wall_s']:.2f} s (scikit-fem "
                          f"{_f(r['fem_time_to_same_error_s'], '.2f')} s)" for r in rows[-2:])
        out.append(f"**Stefan front** (S2, RMS relative front error), SPH enthalpy: {cells}.")
    return [" ".join(out)] if out else []


def _tgv(rec):
    rows = ["| combination | n | L1 | kinetic-energy ratio | step |", "|---|---|---|---|---|"]
    for r in rec["runs"]:
        rows.append(f"| {r['combination']} | {r['n']} | {r['L1']:.3g} | {r['kinetic_energy_ratio']:.3g} | "
                    f"{1e3 * r['step_s']:.2f} ms |")
    return [f"**Taylor-Green vortex** (`sphv bench tgv`, Re = 100, t = {rec['t_end']:g}): error and cost per "
            f"dissipation and regularisation.", "", *rows]


def _ceiling(rec):
    return [f"**The pair-loop ceiling** (`sphv bench ceiling`, `benchmarks/ceiling.py`): {rec['particles']} particles, "
            f"{rec['neighbours_per_particle']:.1f} neighbours each, {rec['threads']} thread(s): "
            f"{rec['particle_loops_per_s']:.3g} particle-loops/s as compiled (fastmath), "
            f"{rec['strict_particle_loops_per_s']:.3g} without fastmath, as sphv's loops are compiled. Each benchmark "
            f"below times it again in its own run; its ratios are to those."]


FORMAT = {"ceiling": _ceiling, "bar": _bar, "mechanics": _mechanics, "impact": _impact, "axisymmetric": _axisymmetric,
          "conduction": _conduction, "stefan": _stefan, "tgv": _tgv}


def _date(rec, path):
    return rec.get("date") or time.strftime("%Y-%m-%dT%H:%M:%S", time.localtime(path.stat().st_mtime))


def collect(src: Path) -> dict:
    """{"machine", "generated", "benchmarks": {name: {"date", "record"} or None}}."""
    out = {"generated": time.strftime("%Y-%m-%dT%H:%M:%S"), "machine": machine(), "benchmarks": {}}
    for name in NAMES:
        path = src / f"{name}.json"
        if path.is_file():
            rec = json.loads(path.read_text())
            out["benchmarks"][name] = {"date": _date(rec, path), "record": rec}
        else:
            out["benchmarks"][name] = None
    return out


def markdown(rep: dict) -> str:
    m = rep["machine"]
    lines = [f"Generated {rep['generated']} on {m['cpu']} ({m['cores']} cores; Python {m['python']}, numba "
             f"{m['numba']}), from each benchmark's last run (the date beside it). This machine is shared and noisy: "
             f"compare ratios measured in one run, not times across runs.", ""]
    for name in NAMES:
        ent = rep["benchmarks"].get(name)
        if ent is None:
            lines += [f"- `sphv bench {name}`: not run.", ""]
            continue
        try:
            body = FORMAT[name](ent["record"])
        except (KeyError, TypeError, ZeroDivisionError) as exc:      # a record from an older version
            body = [f"`sphv bench {name}`: its record lacks {exc} (rerun it)."]
        if not body:
            continue
        body[0] = f"- ({ent['date'][:10]}) " + body[0]
        lines += [body[0], *(("  " + b) if b else "" for b in body[1:]), ""]
    return "\n".join(lines).rstrip() + "\n"


def main(quick=False, out=Path("reports/bench"), docs=None):
    out = Path(out)
    rep = collect(out)
    md = markdown(rep)
    out.mkdir(parents=True, exist_ok=True)
    (out / "report.json").write_text(json.dumps(rep, indent=1))
    (out / "report.md").write_text("# sphv benchmark report\n\n" + md)
    print(md)
    print(f"written {out / 'report.md'}, {out / 'report.json'}")
    if docs:
        import shutil
        docs = Path(docs)
        docs.mkdir(parents=True, exist_ok=True)
        (docs / "report.json").write_text(json.dumps(rep, indent=1))
        for png in sorted(out.glob("*.png")):
            shutil.copy2(png, docs / png.name)
        print(f"copied the report and its figures to {docs} (the site's Benchmarks page)")
    return rep


if __name__ == "__main__":
    main(docs=sys.argv[1] if len(sys.argv) > 1 else None)
