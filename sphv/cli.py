"""The ``sphv`` command line.

    sphv verify [--quick] [--case C1 --case C2 ...] [--out DIR]   run the verification harness
    sphv list [KIND]                                            registered plug-ins, parameters, units
    sphv explain FILE.yaml                                      validate a material or scene file, print it in SI
    sphv run MATERIAL.yaml [--velocity V,..] [--resolution N,..] [--scene FILE] [--out DIR] [--restart CKPT]
             [--stop-after STEPS]
                                                                the drop-impact study (sphv.impact)
    sphv sweep SWEEP.yaml [--scheduler ADDR] [--workers N] [--threads N] [--retry-failed] [--dry-run]
                                                                a resumable parameter sweep on Dask (sphv.sweep)
    sphv stress [--quick] [--out DIR] [--sweep NAME ...]        the numerical-stability map (verification.stress)
    sphv bench ceiling|conduction|stefan|mechanics|impact|bar|tgv|axisymmetric [--quick] [--out DIR]   benchmarks
    sphv bench report [--out DIR] [--docs]   collect them into one Markdown / JSON report (--docs: for the site)

Bad input gives one message (file, key, expected value and unit) and exit code 2, no traceback.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import InputError, SphvError


def _console(width=120):
    from rich.console import Console
    import shutil
    return Console(highlight=False, width=max(shutil.get_terminal_size((width, 40)).columns, width))


def cmd_list(args) -> int:
    from rich.markup import escape

    from verification.harness import load_cases

    from .registry import REGISTRY
    load_cases()              # the CLI, not the core, brings in the verification cases
    con = _console()
    kinds = [args.kind] if args.kind else REGISTRY.kinds()
    for kind in kinds:
        names = REGISTRY.names(kind)
        if not names:
            raise InputError(f"no plug-ins of kind '{kind}'; kinds are " + ", ".join(REGISTRY.kinds()))
        con.print(f"[bold]{kind}[/bold]")
        for name in names:
            pl = REGISTRY.plugin(kind, name)
            con.print(f"  [cyan]{name}[/cyan]  {pl.doc}")
            for p in pl.params:
                unit = "" if p.unit in ("1", "") else escape(f" [{p.unit}]")
                admits = escape(f"  [{p.expected()}]")
                con.print(f"      {p.name} = {p.default!r}{unit}{admits}  {p.doc}")
    return 0


def _is_scene(path) -> bool:
    from .inputs import read_yaml
    try:
        data = read_yaml(path)
    except InputError:          # reported by whichever loader reads it next, naming the file
        return False
    return isinstance(data, dict) and bool({"drop", "substrate", "geometry", "stop", "physics", "thermal_stage",
                                            "output", "tolerance"} & set(data))


def _print_scene(con, sc):
    from rich.markup import escape

    from .memory import fmt_bytes, machine_memory
    from .scene import _UNITS, explain
    ex = explain(sc)
    con.print(f"[bold]scene {sc.name}[/bold]  ({escape(sc.source)}, valid)")
    d = ex["scene"]
    for sec in ("drop", "substrate", "physics", "stop", "thermal_stage", "output"):
        items = []
        for k, v in d[sec].items():
            unit = _UNITS.get(f"{sec}.{k}")
            if isinstance(v, dict):
                v = "{" + ", ".join(f"{kk}: {vv:.4g} {_UNITS[f'{sec}.{k}.{kk}']}" if f"{sec}.{k}.{kk}" in _UNITS
                                    else f"{kk}: {vv}" for kk, vv in v.items()) + "}"
            items.append(f"{k} = {v:.4g} {unit}" if unit and v is not None else f"{k} = {v}")
        con.print(f"  {sec:14s} " + escape(", ".join(items)))
    con.print(f"  {'geometry':14s} {sc.geometry} ({sc.dim}D)")
    con.print(f"  spacing dx = {ex['dx_m']:.4g} m, h = {ex['h_m']:.4g} m; particles {ex['particles']} "
              f"(drop {ex['drop_particles']}, substrate {ex['substrate_particles']}); Re = {ex['reynolds']:.0f}")
    con.print(f"  estimates: time step {ex['time_step_s']:.3g} s, impact stage ~{ex['impact_time_estimate_s'] * 1e9:.0f} ns "
              f"= {ex['steps_estimate']} steps, ~{ex['cost_estimate_s']:.0f} s on this machine (rough)")
    have, where = machine_memory()
    con.print(f"  memory: ~{fmt_bytes(ex['memory_estimate_bytes'])} at the peak "
              f"(~{ex['memory_bytes_per_particle']:.0f} B a particle); this machine has {fmt_bytes(have)} ({where})")
    for w in ex["warnings"]:
        con.print(f"  [yellow]warning[/yellow]: {escape(w)}")


def cmd_explain(args) -> int:
    from rich.markup import escape

    from .materials import PROPERTIES, load_material
    from .units import ureg
    if _is_scene(args.file):
        from .scene import load_scene
        _print_scene(_console(), load_scene(args.file))
        return 0
    mat = load_material(args.file)
    con = _console()
    con.print(f"[bold]{mat.name}[/bold]  ({args.file}, valid)")
    for key, (val, unit) in mat.resolved().items():
        if val is None:
            continue
        ref = mat.references.get(key, "")
        u = format(ureg.Unit(unit), "~P")
        con.print(f"  {key:22s} {val:14.6g} {u:12s} {PROPERTIES[key].doc}" + (f"  [dim]({escape(ref)})[/dim]" if ref else ""))
    con.print(f"  {'thermal diffusivity':22s} {mat.diffusivity:14.6g} {'m²/s':12s} derived: k / (rho c_p)")
    return 0


def cmd_verify(args) -> int:
    from rich.markup import escape
    from rich.table import Table

    from verification.harness import QUICK_CASES, load_cases, run_cases, summary_rows
    from .registry import REGISTRY
    load_cases()
    con = _console()
    cases = args.case or (list(QUICK_CASES) if args.quick else REGISTRY.names("case"))
    for c in cases:
        REGISTRY.plugin("case", c, key="--case")
    out = Path(args.out)
    con.print(f"sphv verify: cases {', '.join(cases)} ({'quick' if args.quick else 'full'} set) -> {out}/")
    results = run_cases(cases, args.quick, out, echo=lambda text: con.print(escape(text)))
    tab = Table(title="sphv verify", show_lines=False)
    for col in ("case", "variant", "status", "levels", "L2 finest", "order", "wall s"):
        tab.add_column(col)
    colour = {"PASS": "green", "FAIL": "bold red", "XFAIL": "yellow", "XPASS": "magenta"}
    rows = summary_rows(results)
    for r in rows:
        tab.add_row(r["case"], r["variant"], f"[{colour[r['status']]}]{r['status']}[/]", r["levels"],
                    f"{r['L2']:.3g}", f"{r['order']:.2f}", f"{r['wall_s']:.1f}")
    con.print(tab)
    counts = {s: sum(r["status"] == s for r in rows) for s in colour}
    for res in results:
        if res.status == "PASS":
            continue
        con.print(f"[{colour[res.status]}]{res.status}[/] {res.case} {res.variant}"
                  + (f": {escape(res.expected_failure)}" if res.expected_failure else ""))
        for c in res.checks:
            mark = "ok " if c.passed else "MISS"
            con.print(f"    {mark} {c.name}: {c.value:.4g} {c.op} {c.tol:g}  ({escape(c.reason)})")
    con.print("  ".join(f"{k}: {v}" for k, v in counts.items()) + f"   report: {out / 'verification.json'}")
    return 1 if counts["FAIL"] else 0


def cmd_bench(args) -> int:
    import importlib
    try:
        mod = importlib.import_module(f"benchmarks.{args.name}")
    except ModuleNotFoundError:
        raise InputError(f"unknown benchmark '{args.name}'; available: ceiling, conduction, stefan, mechanics, impact, bar, tgv, axisymmetric, report", key="bench") from None
    if args.name == "report":
        mod.main(out=Path(args.out), docs=mod.DOCS if args.docs else None)
    else:
        from .jit import INLINE
        if INLINE != "always":       # the figures would not be the default build's
            print(f"sphv bench: SPHV_INLINE={INLINE}: the sweeps run 8-19 % slower than the default (always); "
                  "unset it for figures to quote", file=sys.stderr)
        mod.main(quick=args.quick, out=Path(args.out))
    return 0


def _list(text, unit, key):
    from .units import to_si
    out = []
    for part in str(text).split(","):
        part = part.strip()
        try:
            out.append(float(part) if unit is None else to_si(part if any(c.isalpha() for c in part) else f"{part} {unit}",
                                                                unit))
        except ValueError as exc:
            raise InputError(str(exc), key=key, unit=unit) from None
    return out


def cmd_run(args) -> int:
    import json

    from rich.markup import escape

    from .impact import resume, run_scene
    from .scene import load_scene, explain
    con = _console()
    echo = (lambda text: None) if args.quiet else (lambda text: con.print(text, highlight=False))
    if args.restart:              # into the checkpoint's own folder unless --out names another
        summ = resume(args.restart, out=args.out, quiet=args.quiet, echo=echo)
        _summary_table(con, [summ], args.quiet)
        return 0
    if args.target is None and args.scene is None:
        raise InputError("give a material file (sphv run materials/36NHTU.yaml) or --scene FILE")
    scene_file, material = args.scene, args.target
    if material is not None and _is_scene(material):
        scene_file, material = material, None
    over, tol_text, where = _numerics(args, load_scene(scene_file, material=material), scene_file is None, echo)
    base = load_scene(scene_file, material=material, overrides=over)
    vels = _list(args.velocity, "m/s", "--velocity") if args.velocity else [base.drop.velocity]
    ppds = [int(v) for v in _list(args.resolution, None, "--resolution")] if args.resolution else \
        [base.drop.particles_per_diameter]
    if args.converge is not None:
        ppds = _ladder(args.converge, args.resolution)
    plans = {}
    if tol_text is not None:
        tol = _fraction(tol_text, where)
        over["tolerance"] = tol
        for V in vels:
            plans[V] = _tolerance_plan(con, tol, V, scene_file, material, over, where)
    scenes = []
    for V in vels:
        for n in ([plans[V]] if plans else ppds):
            o = dict(over, **{"drop.velocity": f"{V!r} m/s", "drop.particles_per_diameter": n})
            sc = load_scene(scene_file, material=material, overrides=o)
            scenes.append(sc.model_copy(update={"name": f"{base.name}-v{V:g}-n{n}"}))
    if args.stop_after is not None and (len(scenes) > 1 or args.stop_after < 1):
        raise InputError("--stop-after pauses one run after a positive number of impact steps", key="--stop-after",
                         expected="a whole number >= 1, with one velocity and one resolution")
    if args.explain:
        for sc in scenes:
            _print_scene(con, sc)
        return 0
    out = Path(args.out or "runs/drop")
    if len(scenes) == 1:
        sc = scenes[0]
        ex = explain(sc)
        echo(f"{sc.name}: {ex['particles']} particles, dx = {sc.dx * 1e6:.3g} um, {sc.geometry} -> {out}/")
        for w in ex["warnings"]:          # what sphv explain would say: a scene outside the mapped region
            echo(f"[yellow]warning[/yellow]: {escape(w)}")
        if args.stop_after is not None:
            from .impact import Interrupted
            try:
                summ = run_scene(sc, out, quiet=args.quiet, echo=echo, interrupt_at=("impact", args.stop_after))
            except Interrupted as stop:         # asked for: a pause, not a failure
                con.print(f"stopped after {args.stop_after} impact steps as asked (--stop-after); checkpoint "
                          f"{stop.checkpoint}; resume with: sphv run --restart {stop.checkpoint}", highlight=False)
                return 0
        else:
            summ = run_scene(sc, out, quiet=args.quiet, echo=echo)
        _print_error_bars(con, summ)
        _summary_table(con, [summ], args.quiet)
        return 0
    # a study: the sweep machinery (sphv.sweep) on a local Dask cluster, one folder per point
    from .plots import study_figure
    from .sweep import run_points
    points_over = [dict(over, **{"drop.velocity": f"{V!r} m/s", "drop.particles_per_diameter": n})
                   for V in vels for n in ppds]
    points, counts, _ = run_points(points_over, scene=scene_file, material=material, out=out, name=base.name,
                                   store=args.store,
                                   scheduler=args.scheduler, workers=args.workers, threads=args.threads or 1,
                                   retry_failed=args.retry_failed, echo=echo, quiet=args.quiet)
    rows, finals = [], []
    for pt in points:
        if pt.status != "done":
            continue
        summ = dict(pt.summary, folder=str(pt.folder),
                    reynolds_per_velocity=explain(pt.scene)["reynolds"] / pt.scene.drop.velocity)
        rows.append(summ)
        finals.append((pt.folder, pt.scene))
    (out / "study.json").write_text(json.dumps(rows, indent=1, default=float))
    if rows:
        study_figure(rows, out, finals)
        _summary_table(con, rows, args.quiet)
        if args.converge is not None:
            _converge_report(con, rows, out)
    failed = [pt for pt in points if pt.status == "failed"]
    for pt in failed:
        con.print(f"failed: {pt.label} ({pt.folder}): {pt.error}", highlight=False)
    if not args.quiet:
        con.print(f"study: {out / 'study.json'}, {out / 'study.png'}, {out / 'sweep.csv'}")
    return 1 if failed else 0


def cmd_stress(args) -> int:
    from rich.markup import escape

    from verification.stress import SWEEPS, run
    for name in args.sweep or ():
        if name not in SWEEPS:
            raise InputError(f"unknown stress sweep '{name}'", key="--sweep", expected=", ".join(SWEEPS))
    con = _console()
    run(quick=args.quick, out=args.out, only=args.sweep, echo=lambda t: con.print(escape(t)))
    con.print((Path(args.out) / "stress.md").read_text(), highlight=False, markup=False)
    return 0


def cmd_sweep(args) -> int:
    from .sweep import print_table, rows, run_sweep
    con = _console()
    echo = (lambda text: None) if args.quiet else (lambda text: con.print(text, highlight=False))
    points, counts, out = run_sweep(args.file, scheduler=args.scheduler, workers=args.workers, threads=args.threads,
                                    retry_failed=args.retry_failed, out=args.out, echo=echo, quiet=args.quiet,
                                    dry_run=args.dry_run)
    table = rows(points)
    if args.dry_run:
        for p in points:
            con.print(f"{p.hash}  {p.status:8s} {p.label}  -> {p.folder}", highlight=False)
        con.print(f"{len(points)} point(s); {sum(p.status == 'done' for p in points)} done, "
                  f"{sum(p.status == 'failed' for p in points)} failed; nothing run (--dry-run)")
        return 0
    print_table(_console(150), table)
    con.print(f"{counts['run']} run, {counts.get('done', 0)} done, {counts.get('failed', 0)} failed, "
              f"{counts['total'] - counts['run']} skipped (already there) in {counts['wall_s']:.1f} s; "
              f"table {out / 'sweep.csv'}, study {out / 'study.json'}"
              + (", figures " + ", ".join(counts["figures"]) if counts.get("figures") else ""), highlight=False)
    return 1 if any(p.status == "failed" for p in points) else 0


def _fraction(text, key):
    """'5%', '5 %' or '0.05' as 0.05 (sphv.scene.relative_error), bad input naming the key."""
    from .scene import relative_error
    try:
        return relative_error(text)
    except ValueError as exc:
        raise InputError(str(exc), key=key) from None


def _tolerance_plan(con, tol, V, scene_file, material, over, where="--tolerance") -> int:
    """The resolution the error model (sphv.accuracy) chooses for ``tol`` at speed V, printed with each
    measure's error bar there; refused (exit 2, naming ``where`` the tolerance came from) when the spread is not
    converged or a converged measure needs more than 128/D."""
    from rich.table import Table

    from . import accuracy
    from .scene import load_scene
    model = accuracy.load()
    ch = accuracy.choose(model, tol, V)
    far = ch["too_fine"]
    if accuracy.PRIMARY in ch["cannot"] and accuracy.PRIMARY not in far:     # not converged: nothing to promise
        raise InputError(f"the error model cannot promise {accuracy.name(accuracy.PRIMARY)} to {tol:.2%}: it is "
                         f"{ch['cannot'][accuracy.PRIMARY]} at {ch['speed']:g} m/s (docs: Convergence of the drop "
                         f"study); a finer level in {accuracy.SWEEP_FILE} and a refit are needed", key=where,
                         expected="an error model whose ladder converges the spread (python -m sphv.accuracy fit)")
    if far or ch["n"] is None:
        m, need = next(iter(far.items())) if far else ("every measure", None)
        why = ch["cannot"][m] if far else "no converged measure"
        wall = accuracy.wall_estimate(model, V, need) if need else None
        raise InputError(f"a tolerance of {tol:.2%} for {accuracy.name(m)} {why}"
                         + (f" (about {wall / 3600:.1f} h on this machine, by the ladder's timing)" if wall else "")
                         + f"; the error model's finest affordable resolution is {accuracy.N_MAX}/D", key=where,
                         expected="a looser tolerance (sphv/data/error_model.json lists what each measure reaches)")
    n = ch["n"]
    sc = load_scene(scene_file, material=material, overrides=dict(over, **{"drop.velocity": f"{V!r} m/s",
                                                                           "drop.particles_per_diameter": n}))
    default = accuracy.is_default_scene(sc)
    wall = accuracy.wall_estimate(model, V, n)
    th = accuracy.wall_threads(model, V, n)
    tab = Table(title=f"--tolerance {tol:.2%} at {V:g} m/s: (r, z), {n} per diameter, about {wall:.0f} s on "
                      f"{th} thread{'s' if th > 1 else ''} by the ladder's timing (model fitted at {ch['speed']:g} m/s)")
    for c in ("measure", "error bar at this resolution", "resolution it needs"):
        tab.add_column(c)
    for m, e in ch["errors"].items():
        tab.add_row(accuracy.name(m), f"{e:.2%}", f"{ch['need'][m]}/D")
    for m, why in ch["cannot"].items():
        tab.add_row(accuracy.name(m), "[yellow]cannot be promised[/]", why)
    con.print(tab)
    if not default:
        con.print("[yellow]warning[/yellow]: this scene differs from the default one the error model was fitted "
                  "to (beyond its speed and resolution): the errors are a guide, not a measurement")
    return n


def _numerics(args, first, no_scene_file, echo):
    """Who chooses the geometry and the resolution: a tolerance (the flag, or the scene's ``tolerance:`` key:
    the error model, in (r, z)), the main job (only a material file: ``sphv.accuracy.MAIN_JOB``), or the flags
    and the scene.  Returns (overrides, the tolerance as given or None, the key it came from)."""
    from . import accuracy
    over = {"geometry": args.geometry} if args.geometry else {}
    tol_text = args.tolerance if args.tolerance is not None else first.tolerance
    where = "--tolerance" if args.tolerance is not None else "tolerance"
    if tol_text is not None:
        if args.resolution or args.geometry or args.converge:
            raise InputError("a tolerance chooses the geometry and the resolution itself", key=where,
                             expected="no --resolution, --geometry or --converge beside it")
        if args.tolerance is None and ("geometry" in first.model_fields_set and first.geometry != accuracy.GEOMETRY
                                       or "particles_per_diameter" in first.drop.model_fields_set):
            raise InputError("a tolerance chooses the geometry and the resolution itself", file=first.source,
                             key="tolerance", expected="no geometry or drop.particles_per_diameter beside it")
        over["geometry"] = accuracy.GEOMETRY
    elif no_scene_file and not (args.geometry or args.resolution):
        # the main job: (r, z) at the resolution whose answers the error model gives bars for in ~3 min
        over.update(accuracy.MAIN_JOB)
        echo(f"the main job: (r, z) at {accuracy.MAIN_JOB['drop.particles_per_diameter']}/D, the finest level of the "
             "error model's ladder in about three minutes on two cores, every answer with its error bar "
             "(--geometry quarter: the quarter-3D preview; --tolerance 5%: a resolution for an accuracy)")
    return over, tol_text, where


def _print_error_bars(con, summ):
    """Each measure of a run with its error bar (``summary['error_estimates']``, sphv.accuracy)."""
    from . import accuracy
    est = summ.get("error_estimates") or {}
    if not est.get("available"):
        con.print(f"no error bars: {est.get('why', 'no error model for this run')}", highlight=False)
        return
    con.print(f"answers with their error bars (sphv.accuracy, model fitted {est['model_fitted']}"
              + ("" if est["default_scene"] else "; [yellow]this scene differs from the default one the model was "
                                                 "fitted to: the bars are a guide, not a measurement[/]") + "):")
    for m, e in est["measures"].items():
        val = accuracy.value_of(summ, m)
        if val is None:
            continue
        if e["relative"] is None:
            bar = "  (no error bar: no model)"
        else:
            bar = f" +- {e['absolute']:.3g} ({e['relative']:.1%})"
            if not e["converged"]:
                bar += "  [yellow]not converged by the ladder: a first-order bar[/]"
        con.print(f"  {accuracy.name(m):45s} {val:.4g}{bar}", highlight=False)


def _converge_report(con, rows, out):
    """--converge: each measure extrapolated over the ladder (Richardson with the observed order, the GCI as its
    error bar; first order and a factor of safety of 3 where no order is observed, flagged), the finest level's
    error, ``converge.json`` and the run time against error figure ``converge.png``."""
    import json

    from rich.table import Table

    from . import accuracy
    from .plots import converge_figure
    # a point summarised before a fixed-moment measure existed: read from its history, as the run would
    speeds = accuracy.ladder([accuracy.with_history(r, Path(r["folder"])) for r in rows])
    (out / "converge.json").write_text(json.dumps({"speeds": speeds, "converged_below": accuracy.CONVERGED},
                                                  indent=1, default=float))
    converge_figure(speeds, out / "converge.png")
    for v, sp in speeds.items():
        tab = Table(title=f"--converge at {v} m/s: levels {', '.join(map(str, sp['resolutions']))}/D, "
                          f"{sum(sp['wall_s']):.0f} s of runs")
        for c in ("measure", "values", "extrapolated +- GCI", "order", "finest level's error"):
            tab.add_column(c)
        for m, e in sp["measures"].items():
            if e["value"] is None or len(e["levels"]) < 2:
                continue
            gci = e.get("gci")
            order = f"{e['order']:.2f} observed" if e["order_observed"] else "[yellow]1 assumed, Fs 3[/]"
            ext = f"{e['value']:.4g} +- {gci:.2g}" + (f" ({e['gci_relative']:.1%})" if e.get("gci_relative") else "")
            if not e.get("converged"):
                ext += " [yellow]not converged[/]"
            tab.add_row(accuracy.name(m), ", ".join(f"{f:.4g}" for f in e["values"]), ext, order,
                        "" if e.get("finest_error") is None else f"{e['finest_error']:.1%}")
        con.print(tab)
    con.print(f"converge: {out / 'converge.json'}, {out / 'converge.png'}", highlight=False)


def _ladder(text, resolution):
    """--converge's levels: the comma list given (or --resolution's), else accuracy.CONVERGE_LADDER."""
    from . import accuracy
    spec = text if text not in ("", "auto") else resolution
    ns = sorted({int(v) for v in _list(spec, None, "--converge")}) if spec else list(accuracy.CONVERGE_LADDER)
    if len(ns) < 3:
        raise InputError(f"got {len(ns)} level(s)", key="--converge",
                         expected="three or more resolutions (particles per diameter), e.g. 16,32,64")
    return ns


def _pm(r):
    """A table cell of a summary's measure with its error bar (``error_estimates``), '*' marking a bar of a
    measure the ladder does not converge."""
    est = ((r.get("error_estimates") or {}).get("measures") or {}) if (r.get("error_estimates") or {}).get(
        "available") else {}

    def cell(key, fmt):
        val = r.get(key)
        if val is None:
            return ""
        e = (est.get(key) or {}).get("absolute")
        if e is None:
            return format(val, fmt)
        return f"{val:{fmt}}\n+-{e:{fmt}}" + ("" if est[key]["converged"] else "*")
    return cell


def _summary_table(con, rows, quiet):
    from rich.table import Table
    con = _console(150)
    tab = Table(title="sphv run: drop impact", caption="+-: the error model's bar at this resolution (sphv.accuracy); "
                                                       "*: a measure the ladder does not converge (a first-order bar)")
    cols = ("V m/s", "n/D", "particles", "crystal-\nlized", "crystal-\nlized at\nD0/V", "detached",
            "melt\nleft", "D_max\n/D0", "D_rms\n/D0", "D_rms/D0\nat D0/V",
            "splat\nh um", "max\n|dE|", "impact\nns", "wall s")
    for c in cols:
        tab.add_column(c, no_wrap=True)
    for r in rows:
        pm = _pm(r)
        tab.add_row(f"{r['velocity_m_s']:g}", str(r["particles_per_diameter"]), str(r["particles"]),
                    pm("crystallized_fraction", ".3f"), pm("crystallized_fraction_at_tau", ".3f"),
                    f"{r['detached_fraction']:.3f}",
                    f"{r['melt_on_substrate_fraction']:.3f}", pm("spread_factor_max", ".2f"),
                    pm("spread_factor_rms_max", ".2f"), pm("spread_factor_rms_at_tau", ".3f"),
                    f"{r['splat_thickness_m'] * 1e6:.2f}", f"{r['energy_error_max']:.1e}",
                    f"{r['impact_time_s'] * 1e9:.1f}", f"{sum(r['wall_s'].values()):.1f}")
    con.print(tab)


def _dask_args(p):
    p.add_argument("--scheduler", help="an existing Dask cluster: tcp://HOST:PORT or a scheduler file "
                                       "(default: a local cluster on this machine)")
    p.add_argument("--workers", type=int, help="local cluster: worker processes (default: cores / threads)")
    p.add_argument("--threads", type=int, help="numba threads of each point (default 1)")
    p.add_argument("--retry-failed", action="store_true", help="rerun the points that failed before")


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="sphv", description="Verification-first SPH for thermo-mechanics with phase change")
    sub = ap.add_subparsers(dest="cmd", required=True)
    v = sub.add_parser("verify", help="run the verification harness")
    v.add_argument("--quick", action="store_true", help="the quick subset (about 2 minutes)")
    v.add_argument("--case", action="append", help="run only this case (repeatable), e.g. --case C1")
    v.add_argument("--out", default="reports/verify", help="report folder (JSON and PNG figures)")
    v.set_defaults(fn=cmd_verify)
    lst = sub.add_parser("list", help="list registered plug-ins with their parameters and units")
    lst.add_argument("kind", nargs="?", help="kernel, thermal, phase, integrator, case, ...")
    lst.set_defaults(fn=cmd_list)
    ex = sub.add_parser("explain", help="validate a material file and print its values in SI")
    ex.add_argument("file")
    ex.set_defaults(fn=cmd_explain)
    r = sub.add_parser("run", help="the drop-impact and crystallization study (default, with only a material file: "
                                   "the seed's case at 150 m/s in (r, z) at 48/D, every answer with its error bar)")
    r.add_argument("target", nargs="?", help="the drop's material file (materials/36NHTU.yaml) or a scene file")
    r.add_argument("--scene", help="scene YAML (see sphv/scene.py); default: the built-in seed scene")
    r.add_argument("--velocity", help="impact velocity, m/s; a comma list runs a study, e.g. 100,150,200")
    r.add_argument("--resolution", help="particles per drop diameter (even, >= 8); a comma list runs a study")
    r.add_argument("--geometry", choices=("quarter", "full", "2d", "axisymmetric"), help="override the scene's geometry")
    r.add_argument("--out", help="output folder (frames, checkpoint, summary, figures); default runs/drop, and "
                                 "with --restart the checkpoint's own folder, where the run's frames are")
    r.add_argument("--restart", help="resume from a checkpoint.npz")
    r.add_argument("--explain", action="store_true", help="print the resolved scene(s) and estimates; run nothing")
    r.add_argument("--tolerance", metavar="ERROR",
                   help="the relative error asked of the answers, e.g. 5%%: the error model (sphv.accuracy) chooses "
                        "the geometry ((r, z)) and the resolution, and each measure is printed with its error bar")
    r.add_argument("--converge", nargs="?", const="auto", metavar="LEVELS",
                   help="run a ladder of three or more resolutions (default 16,32,64, or --resolution's list; on the "
                        "sweep machinery: resumable, on Dask) and extrapolate each measure: the value, its GCI, the "
                        "observed order, the finest level's error and the run time against error figure")
    r.add_argument("--store", metavar="DIR",
                   help="a study's or --converge's point folders (default OUT/points); a sweep's store shares the "
                        "points it holds (the same resolved scene has the same hash: nothing is rerun)")
    r.add_argument("--stop-after", type=int, metavar="STEPS",
                   help="pause after this many impact steps: write the checkpoint and exit 0 (resume with --restart)")
    r.add_argument("--quiet", action="store_true", help="no progress bar or messages (the table still prints)")
    _dask_args(r)
    r.set_defaults(fn=cmd_run)
    sw = sub.add_parser("sweep", help="run a parameter sweep of the drop scene on Dask (resumable)")
    sw.add_argument("file", help="sweep YAML (see sphv/sweep.py): a base scene and the keys to vary")
    sw.add_argument("--out", help="output folder (default: the file's out, else runs/NAME)")
    sw.add_argument("--dry-run", action="store_true", help="list the points, their hashes and status; run nothing")
    sw.add_argument("--quiet", action="store_true")
    _dask_args(sw)
    sw.set_defaults(fn=cmd_sweep)
    stv = sub.add_parser("stress", help="map numerical stability: time-step factors, impact speed, disorder, long runs")
    stv.add_argument("--quick", action="store_true", help="the quick subset (a few minutes)")
    stv.add_argument("--out", default="reports/stress", help="report folder (stress.json, stress.md, PNG)")
    # the names are checked in cmd_stress, not as choices here: importing verification.stress to list them
    # would cost every sphv command about a second at start-up (it imports the verification cases)
    stv.add_argument("--sweep", action="append", help="run only this sweep (repeatable; default: all): time_step, "
                                                      "impact_speed, disorder, long_run, contrast, resolution")
    stv.set_defaults(fn=cmd_stress)
    b = sub.add_parser("bench", help="run a benchmark")
    b.add_argument("name", help="ceiling (the pair-loop bound the others are quoted against), conduction, stefan, "
                                "mechanics, impact, bar, tgv, axisymmetric; report: collect their last results into "
                                "OUT/report.md and .json")
    b.add_argument("--quick", action="store_true")
    b.add_argument("--out", default="reports/bench", help="results folder (report: where it reads them)")
    b.add_argument("--docs", action="store_true", help="report: also copy it and the figures to docs/data/bench/, "
                                                       "which the site's Benchmarks page is generated from")
    b.set_defaults(fn=cmd_bench)
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.fn(args)
    except SphvError as exc:
        print(f"sphv: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except Exception as exc:
        from .impact import Interrupted
        if isinstance(exc, Interrupted):
            print(f"sphv: {exc}", file=sys.stderr)
            return exc.exit_code
        raise
    except KeyboardInterrupt:
        print("sphv: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
