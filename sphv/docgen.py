"""The documentation site's generated pages: written from the code and from the records commands wrote,
so that they cannot drift from either.

Each function returns one page's Markdown.  ``docs/hooks/generate.py`` (an MkDocs hook) adds them to the
site at build time; nothing generated is committed.  The pages and their sources:

============================  =========================================================================
``reference/plugins.md``      the registry (:data:`sphv.registry.REGISTRY`): every kind, name and
                              :class:`~sphv.registry.Param` (unit, admitted values, default, reason)
``reference/scene.md``        the scene's pydantic models (:mod:`sphv.scene`), the units table and the
                              commented scene file in the module's docstring
``reference/materials.md``    :data:`sphv.materials.PROPERTIES` and the shipped material files
``reference/cli.md``          the argument parser (:func:`sphv.cli.build_parser`)
``reference/outputs.md``      :data:`sphv.impact.SUMMARY_FIELDS`, :data:`sphv.output.FRAME_FIELDS` and the
                              run folder's files
``verification/index.md``     the JSON report ``sphv verify`` wrote (``docs/data/verification``)
``benchmarks/index.md``       the JSON report ``sphv bench report`` wrote (``docs/data/bench``)
============================  =========================================================================

A missing description is an error here, not an empty cell: :func:`scene_key_docs` raises when a scene key
has no comment in the scene docstring, so adding a key without documenting it fails the docs build.
"""
from __future__ import annotations

import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data"


def _rel(path: Path) -> Path:
    """A path as the repository names it (relative to its root), else as given."""
    path = Path(path)
    return path.relative_to(ROOT) if path.is_relative_to(ROOT) else path


def _cell(text) -> str:
    """Text for one Markdown table cell: one line, pipes escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _code(text) -> str:
    return f"`{text}`" if text not in (None, "") else ""


# ----------------------------------------------------------------------------------------------------------
# plug-ins
# ----------------------------------------------------------------------------------------------------------
KIND_TEXT = {
    "kernel": "smoothing kernels $W(r, h)$ (`physics.kernel`)",
    "eos": "equations of state $P(\\rho, e)$ (`physics.eos`, or the seed preset's `eos` option)",
    "dissipation": "pair dissipation: artificial viscosity or Riemann solvers (`physics.dissipation`)",
    "density": "how density evolves (`physics.density`)",
    "constitutive": "the solid's deviatoric stress (`physics.constitutive`)",
    "viscosity": "the melt's viscous stress (`physics.viscosity`)",
    "regularisation": "particle regularisation, e.g. shifting (`physics.regularisation`)",
    "surface_tension": "surface tension of the melt (`physics.surface_tension`)",
    "mechanics": "the mechanics module: a preset over the kinds above (`physics.mechanics`)",
    "thermal": "heat conduction schemes (`physics.thermal`)",
    "phase": "phase-change (Stefan) models (`physics.phase`)",
    "integrator": "time integrators (`physics.integrator`)",
    "geometry": "geometries of the particle set (a scene's `geometry` chooses)",
    "case": "verification cases (`sphv verify --case NAME`)",
}


def _registry():
    from verification.harness import load_cases

    from .registry import REGISTRY
    load_cases()
    return REGISTRY


def plugins_page() -> str:
    reg = _registry()
    out = ["# Plug-ins and their parameters", "",
           "Generated from the registry (`sphv.registry.REGISTRY`) at build time: every registered plug-in, by "
           "kind, with each parameter's unit, the values it admits, its default and the reason for its range. "
           "`sphv list [KIND]` prints the same in a terminal. A scene chooses a plug-in by name, e.g. "
           "`physics: {dissipation: {model: riemann}}`; an option is given beside `model`.", ""]
    kinds = reg.kinds()
    out += ["| kind | what it is | names |", "|---|---|---|"]
    for kind in kinds:
        out.append(f"| [`{kind}`](#kind-{kind}) | {_cell(KIND_TEXT.get(kind, ''))} | "
                   + ", ".join(f"`{n}`" for n in reg.names(kind)) + " |")
    out.append("")
    for kind in kinds:
        out += [f"## `{kind}` {{ #kind-{kind} }}", "", KIND_TEXT.get(kind, "") + ".", ""]
        for name in reg.names(kind):
            pl = reg.plugin(kind, name)
            out += [f"### `{kind}: {name}` {{ #{kind}-{name.lower().replace('_', '-')} }}", "",
                    (pl.doc or "(no description)") + f" *Module:* `{pl.module}`.", ""]
            if not pl.params:
                out += ["No parameters.", ""]
                continue
            out += ["| parameter | default | unit | admits | meaning | why this range |", "|---|---|---|---|---|---|"]
            for p in pl.params:
                out.append(f"| `{p.name}` | `{p.default!r}` | {_cell(p.unit)} | {_cell(p.expected())} | "
                           f"{_cell(p.doc)} | {_cell(p.why)} |")
            out.append("")
    return "\n".join(out) + "\n"


# ----------------------------------------------------------------------------------------------------------
# scene keys
# ----------------------------------------------------------------------------------------------------------
def _scene_yaml_block() -> list[str]:
    """The commented scene file in :mod:`sphv.scene`'s docstring (its indented block)."""
    from . import scene
    lines = (scene.__doc__ or "").splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("    name:"))
    block = []
    for ln in lines[start:]:
        if ln.strip() and not ln.startswith("    "):
            break
        block.append(ln[4:])
    while block and not block[-1].strip():
        block.pop()
    return block


def scene_key_docs() -> dict[str, str]:
    """Dotted scene key -> its comment in the scene docstring (continuation lines joined)."""
    docs: dict[str, str] = {}
    stack: list[tuple[int, str]] = []
    last = None
    for ln in _scene_yaml_block():
        if not ln.strip():
            continue
        code, _, comment = ln.partition("#")
        if not code.strip():                       # a comment line: continues the key above it
            if last is not None and comment.strip():
                docs[last] = (docs[last] + " " + comment.strip()).strip()
            continue
        indent = len(code) - len(code.lstrip())
        key = code.strip().split(":", 1)[0].strip()
        while stack and stack[-1][0] >= indent:
            stack.pop()
        dotted = ".".join([s for _, s in stack] + [key])
        stack.append((indent, key))
        docs[dotted] = comment.strip()
        last = dotted
    return docs


def scene_fields() -> list[tuple[str, object, str, str | None]]:
    """(dotted key, default, type text, the field's own description) for every field of the scene's models, nested models expanded."""
    import typing

    from pydantic import BaseModel

    from .scene import Scene
    rows = []

    def walk(model, prefix):
        for name, f in model.model_fields.items():
            if prefix == "" and name in ("source", "base_dir"):
                continue                        # set by the loader, not by a scene file
            key = f"{prefix}{name}"
            ann = f.annotation
            subs = [a for a in typing.get_args(ann) if isinstance(a, type) and issubclass(a, BaseModel)]
            if isinstance(ann, type) and issubclass(ann, BaseModel):
                subs = [ann]
            default = f.default if f.default_factory is None else f.default_factory()
            if isinstance(default, BaseModel):
                default = None
            elif f.is_required():
                default = "(required)"
            rows.append((key, default, _type_text(ann), f.description))
            for sub in subs:
                walk(sub, key + ".")
    walk(Scene, "")
    return rows


def _type_text(ann) -> str:
    import typing
    if typing.get_origin(ann) is typing.Literal:
        return "one of " + ", ".join(str(a) for a in typing.get_args(ann))
    text = getattr(ann, "__name__", None) or str(ann)
    return text.replace("typing.", "").replace("sphv.scene.", "")


def scene_page() -> str:
    from .scene import _UNITS
    docs = scene_key_docs()
    fields = scene_fields()
    for key, _, _, desc in fields:
        if desc:                              # a nested model's fields describe themselves (Field(description=))
            docs[key] = desc
    missing = [k for k, _, _, _ in fields if not docs.get(k)]
    if missing:
        raise ValueError("scene keys without a description in sphv/scene.py's docstring: " + ", ".join(missing))
    out = ["# Scene keys", "",
           "Generated from the scene's pydantic models (`sphv.scene.Scene`) and the commented scene file in "
           "`sphv/scene.py`, at build time. Every key is optional: a missing key takes the default, which is the "
           "seed's case at 150 m/s at the preview resolution. A dimensional value is written with its unit "
           "(`8 um`, `150 m/s`, `1380 K`) and converted to SI with pint; a bare number is read in the unit "
           "shown. `sphv explain SCENE.yaml` validates a file and prints it in SI with the run's estimates; "
           "a bad key or value stops with one message naming the file, the key, what was expected and the unit "
           "(exit code 2).", "",
           "The physics plug-ins a scene names under `physics:` and their options are on "
           "[Plug-ins](plugins.md).", ""]
    sections: dict[str, list] = {}
    for key, default, typ, _ in fields:
        sections.setdefault(key.split(".")[0] if "." in key else "(top level)", []).append((key, default, typ))
    for sec, rows in sections.items():
        out += [f"## `{sec}`" if sec != "(top level)" else "## Top level", "",
                "| key | default | unit | type | meaning |", "|---|---|---|---|---|"]
        for key, default, typ in rows:
            d = "" if default is None else f"`{default}`"
            out.append(f"| `{key}` | {d} | {_cell(_UNITS.get(key, ''))} | {_cell(typ)} | {_cell(docs[key])} |")
        out.append("")
    out += ["## A scene file with every key", "", "The scene file as `sphv/scene.py` documents it, every key at "
            "its default:", "", "```yaml", *_scene_yaml_block(), "```", ""]
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------------------
# materials
# ----------------------------------------------------------------------------------------------------------
def materials_page() -> str:
    from .materials import PROPERTIES, load_material
    out = ["# Material keys", "",
           "Generated from `sphv.materials.PROPERTIES` (the schema of a material file) and the files in "
           "`materials/`. A material file is a flat YAML mapping of these keys to quantities with units "
           "(`density: 7.87 g/cm^3`), plus `name`, `description` and `references` (key -> citation). "
           "`sphv explain FILE.yaml` prints a file in SI.", "",
           "| key | SI unit | required | meaning |", "|---|---|---|---|"]
    for key, p in PROPERTIES.items():
        out.append(f"| `{key}` | {_cell(p.unit)} | {'yes' if p.required else 'no'} | {_cell(p.doc)} |")
    out.append("")
    for path in sorted((ROOT / "materials").glob("*.yaml")):
        mat = load_material(path)
        out += [f"## `materials/{path.name}`: {mat.name}", "", _cell(getattr(mat, "description", "") or ""), "",
                "| key | value (SI) | unit | source |", "|---|---|---|---|"]
        for key, (val, unit) in mat.resolved().items():
            if val is None:
                continue
            out.append(f"| `{key}` | {val:.6g} | {_cell(unit)} | {_cell(mat.references.get(key, ''))} |")
        out.append("")
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------------------
# command line
# ----------------------------------------------------------------------------------------------------------
def cli_commands() -> dict:
    """{command: (help, [(flags, help, default, choices), ...])} from the argument parser."""
    import argparse

    from .cli import build_parser
    ap = build_parser()
    sub = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))
    helps = {ca.dest: ca.help for ca in sub._choices_actions}
    out = {}
    for name, p in sub.choices.items():
        args = []
        for a in p._actions:
            if isinstance(a, argparse._HelpAction):
                continue
            flags = ", ".join(a.option_strings) or a.dest.upper()
            args.append((flags, a.help or "", a.default, a.choices, not a.option_strings))
        out[name] = (helps.get(name, ""), args, p.format_usage().strip())
    return out


def cli_page() -> str:
    out = ["# Command line", "",
           "Generated from `sphv.cli.build_parser()` at build time. Bad input stops with one message (file, key, "
           "expected value and unit) and exit code 2; an interrupted run writes a checkpoint and exits 130.", ""]
    for name, (help_, args, usage) in cli_commands().items():
        out += [f"## `sphv {name}` {{ #sphv-{name} }}", "", _cell(help_) + ".", "", "```text", usage, "```", "",
                "| argument | meaning | default | choices |", "|---|---|---|---|"]
        for flags, h, default, choices, positional in args:
            d = "" if default in (None, False) or positional else f"`{default}`"
            c = ", ".join(f"`{x}`" for x in choices) if choices else ""
            out.append(f"| `{flags}` | {_cell(h)} | {d} | {c} |")
        out.append("")
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------------------
# outputs
# ----------------------------------------------------------------------------------------------------------
RUN_FILES = {
    "summary.json": "the run's answers: one JSON object, the fields below",
    "history.json": "the measures every few steps (time, spread factors, fractions, energy error, budget shares)",
    "scene.json": "the resolved scene and its estimates, as `sphv explain` prints them",
    "particles.pvd": "ParaView's collection of the frames (open this one)",
    "frames/*.vtu": "one particle frame each (VTK XML unstructured grid of vertices), the fields below",
    "frames3d/*.vtu, particles3d.pvd": "(r, z) scenes with `output.revolve`: the frames revolved into 3D",
    "checkpoint.npz": "the last checkpoint (NumPy arrays and the run's metadata); `sphv run --restart` resumes it",
    "cross_section.png": "the cross-section at contact + D0/(2V), + D0/V, the end of the impact and of the run, "
                         "coloured by phase",
    "spread.png": "the spread factors and the crystallized and detached fractions against time, with the error "
                  "model's bands where it gives them",
    "energy.png": "the energy error and where the impact energy goes",
    "splat3d.png, splat3d.vtu": "(r, z) runs: the final splat revolved into 3D, a picture and a ParaView point cloud",
    "study.json, study.png, sweep.csv": "a study (a comma list of speeds or resolutions): every point's summary, its "
                                        "figure and table; `points/HASH/` holds each point's run folder",
    "converge.json, converge.png": "`--converge`: each measure extrapolated over the ladder (value, GCI, order, "
                                   "each level's error) and the run time against error figure",
}


def outputs_page() -> str:
    from .impact import SUMMARY_FIELDS
    from .output import FRAME_FIELDS
    out = ["# Outputs", "",
           "Generated from `sphv.impact.SUMMARY_FIELDS` and `sphv.output.FRAME_FIELDS` at build time; the "
           "test suite checks that a run writes no field these tables do not name. All values are SI.", "",
           "## The run folder", "", "| file | what it holds |", "|---|---|"]
    out += [f"| `{k}` | {_cell(v)} |" for k, v in RUN_FILES.items()]
    out += ["", "## `summary.json` { #summary-json }", "", "| field | unit | meaning |", "|---|---|---|"]
    out += [f"| `{k}` | {_cell(u)} | {_cell(d)} |" for k, (u, d) in SUMMARY_FIELDS.items()]
    out += ["", "## Frame fields (ParaView) { #frame-fields }", "",
            "Point data of every `frames/*.vtu`; the points are the particles' positions (m).", "",
            "| field | unit | meaning |", "|---|---|---|"]
    out += [f"| `{k}` | {_cell(u)} | {_cell(d)} |" for k, (u, d) in FRAME_FIELDS.items()]
    out.append("")
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------------------
# verification and benchmarks, from the records the commands wrote
# ----------------------------------------------------------------------------------------------------------
def _machine_line(m: dict | None) -> str:
    if not m:
        return "machine not recorded"
    return (f"{m.get('cpu', '?')}, {m.get('cores', '?')} cores, numba {m.get('numba', '?')} "
            f"({m.get('numba_threads', '?')} threads, compile flavour {m.get('inline', '?')}), Python "
            f"{m.get('python', '?')}, source revision `{m.get('revision') or 'unknown'}`")


def _num(v, fmt=".3g") -> str:
    try:
        return format(float(v), fmt)
    except (TypeError, ValueError):
        return "-"


def _base_case(name: str) -> str:
    """The registered case a result belongs to: 'C1' for the result 'C1.sine1d'."""
    return name.split(".")[0]


def verification_page(folder: Path = DATA / "verification") -> tuple[str, list[Path]]:
    """The page and the figure files it shows (to be copied beside it)."""
    reg = _registry()
    path = Path(folder) / "verification.json"
    out = ["# Verification results", ""]
    if not path.is_file():
        return "\n".join(out + [f"No report: run `sphv verify --quick --out {folder}`.", ""]), []
    rec = json.loads(path.read_text())
    results = rec["results"]
    counts = {}
    for r in results:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    out += [f"Generated from `{_rel(path)}`, which `sphv verify {'--quick ' if rec.get('quick') else ''}--out "
            f"{_rel(folder)}` "
            f"wrote on **{rec.get('date', '?')}**"
            + (f", started {rec['started']}" if rec.get("started") else "")
            + f" ({rec.get('threads', '?')} numba threads; "
            f"{_machine_line(rec.get('machine'))}). "
            f"It is the {'quick' if rec.get('quick') else 'full'} set: "
            + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) + " results.", "",
            "A result PASSes when every check holds; it is an expected failure (XFAIL) when the one check it "
            "declares waived fails for the mechanism named beside it, every other check still enforced; FAIL "
            "otherwise. Each check's tolerance is chosen from the numerics, and the reason is written beside it "
            "(the *why* column). How to run it: [Run and read the verification](../how-to/verification.md).",
            "", "## Summary", "", "| case | variant | status | levels | L2, finest | observed order (L2) | wall s |",
            "|---|---|---|---|---|---|---|"]
    by_case: dict[str, list] = {}
    for r in results:
        by_case.setdefault(_base_case(r["case"]), []).append(r)
    for r in results:
        lv = r.get("levels") or []
        l2 = lv[-1]["errors"].get("L2") if lv else None
        order = (r.get("orders") or {}).get("L2")
        levels = ", ".join(str(x["n"]) for x in lv)
        wall = sum(x.get("wall_s", 0.0) for x in lv)
        base = _base_case(r["case"])
        out.append(f"| [{r['case']}](#case-{base.lower()}) | {_cell(r['variant'])} | **{r['status']}** | "
                   f"{levels} | {_num(l2)} | {_num(order, '.2f')} | {wall:.2f} |")
    not_run = [c for c in reg.names("case") if c not in by_case]
    if not_run:
        out += ["", "Registered cases not in this record (the full set runs them: `sphv verify`): "
                + ", ".join(f"{c} ({_cell(reg.plugin('case', c).doc)})" for c in not_run) + "."]
    figs = []
    for case, rs in by_case.items():
        doc = reg.plugin("case", case).doc if case in reg.names("case") else ""
        out += ["", f"## {case} {{ #case-{case.lower()} }}", "", _cell(doc), ""]
        for r in rs:
            out += [f"### {r['case']} {_cell(r['variant'])}: {r['status']}", "", f"*{_cell(r['title'])}.* "
                    f"Reference: {_cell(r['reference'])}.", ""]
            if r.get("expected_failure"):
                out += ['!!! warning "Expected failure"', f"    {_cell(r['expected_failure'])}", ""]
            if r.get("levels"):
                norms = list(r["levels"][0]["errors"])
                out += ["| n | dx (m) | particles | " + " | ".join(norms) + " | wall s |",
                        "|---" * (4 + len(norms)) + "|"]
                for x in r["levels"]:
                    out.append(f"| {x['n']} | {_num(x['dx'])} | {x.get('particles', '')} | "
                               + " | ".join(_num(x["errors"][k]) for k in norms) + f" | {x.get('wall_s', 0):.2f} |")
                orders = r.get("orders") or {}
                if orders:
                    out += ["", "Observed orders (least squares over the levels): "
                            + ", ".join(f"{k} {_num(v, '.2f')}" for k, v in orders.items()) + "."]
                out.append("")
            out += ["| check | value | | tolerance | holds | why this tolerance |", "|---|---|---|---|---|---|"]
            for c in r["checks"]:
                mark = "yes" if c["passed"] else ("no (declared)" if c.get("expected_to_fail") else "**no**")
                out.append(f"| {_cell(c['name'])} | {_num(c['value'], '.4g')} | {c['op']} | {_num(c['tol'], 'g')} | "
                           f"{mark} | {_cell(c['reason'])} |")
            out.append("")
        for png in sorted(Path(folder).glob(f"{case}*.png")):
            figs.append(png)
            out += [f"![{case}: {png.stem}]({png.name})", ""]
    return "\n".join(out) + "\n", figs


def benchmarks_page(folder: Path = DATA / "bench") -> tuple[str, list[Path]]:
    from benchmarks.report import markdown
    path = Path(folder) / "report.json"
    out = ["# Benchmarks", "",
           "How fast sphv is, measured against a bound: the project's pair-loop ceiling (`benchmarks/ceiling.py`), "
           "a minimal numba loop over a prebuilt neighbour list with the arithmetic of one momentum and energy "
           "sweep and nothing else, which no solver step can beat. Every ratio below is one measured in the same "
           "run, since the machine is shared and noisy; compare ratios, not times across runs.", ""]
    if not path.is_file():
        return "\n".join(out + [f"No report: run the benchmarks, then `sphv bench report --docs`.", ""]), []
    rep = json.loads(path.read_text())
    out += [f"Generated from `{_rel(path)}`, which `sphv bench report` wrote on **{rep.get('generated', '?')}** "
            f"({_machine_line(rep.get('machine'))}); each benchmark's own date is beside it.", "",
            markdown(rep), ""]
    figs = sorted(Path(folder).glob("*.png"))
    for png in figs:
        out += [f"![{png.stem}]({png.name})", ""]
    return "\n".join(out), figs


def convergence_page() -> str:
    """The error model's ladder (sphv/data/error_model.json): each measure's levels, extrapolated value, GCI and
    order at each speed, and what ``sphv run --tolerance`` can promise for it."""
    from . import accuracy
    out = ["# Convergence of the drop study", ""]
    if not accuracy.MODEL_PATH.is_file():
        return "\n".join(out + ["No error model: run `" + accuracy.SWEEP_FILE + "`'s sweep and "
                                "`python -m sphv.accuracy fit runs/convergence-defaults`.", ""])
    model = accuracy.load()
    stamp_ok = model["stamp"] == accuracy.defaults_stamp()
    out += [f"Generated from `sphv/data/error_model.json`, fitted on **{model['generated']}** to the runs of "
            f"`{accuracy.SWEEP_FILE}` (today's default scene in (r, z) at each speed and resolution; a point whose "
            f"scene is not today's default is left out), by `{model['command']}`. "
            + ("Its stamp matches today's defaults." if stamp_ok else
               "**Its stamp does not match today's defaults: regenerate it.**"), "",
            "Each measure is Richardson-extrapolated over the three finest levels with the observed order, the GCI "
            "(Roache; safety factor 1.25 with an observed order in [0.5, 4], else first order assumed and 3) as its "
            "error bar. The bar at a resolution n, the one every (r, z) run prints beside the measure, is the finest "
            "level's distance from the extrapolated value scaled as (n_finest / n)^p, times the same factor of "
            f"safety. A measure whose GCI exceeds {model['converged_below']:.0%} of its value is **not converged**: "
            "its bar is flagged (a first-order bar says how far the answer may be, not that it is known), and "
            "`sphv run --tolerance` promises nothing for it.", ""]
    out += _tolerance_table(model)
    for v, sp in model["speeds"].items():
        ths = sp.get("threads") or [1] * len(sp["resolutions"])
        walls = ", ".join(f"{n}/D " + ("not finished: its fixed-moment measures only" if w is None else
                                       f"{w:.0f} s" + ("" if t == 1 else f" ({t} threads)"))
                          for n, w, t in zip(sp["resolutions"], sp["wall_s"], ths))
        out += [f"## {v} m/s", "", f"Wall time of each level (one thread unless said): {walls}.", "",
                "| measure | levels | values | extrapolated | GCI | order | finest level's error | converged |",
                "|---|---|---|---|---|---|---|---|"]
        for m, e in sp["measures"].items():
            vals = ", ".join(f"{x:.4g}" for x in e["values"])
            order = "-" if e["order"] is None else f"{e['order']:.2f}" + ("" if e["order_observed"] else " (assumed)")
            out.append(f"| {_cell(accuracy.name(m))} | {', '.join(map(str, e['levels']))} | {vals} | "
                       f"{_num(e['value'], '.4g')} | {_num(e['gci'], '.2g')} | {order} | "
                       f"{_num(e.get('finest_error'), '.2%') if e.get('finest_error') is not None else '-'} | "
                       f"{'yes' if e.get('converged') else '**no**'} |")
        out.append("")
    return "\n".join(out)


def _tolerance_table(model) -> list[str]:
    """What ``--tolerance`` chooses at each speed for a few tolerances, and the main job's bars."""
    from . import accuracy
    n_main = accuracy.MAIN_JOB["drop.particles_per_diameter"]
    out = ["## What a tolerance buys", "",
           "The resolution `sphv run --tolerance` chooses for the equivalent-disc spread and every other converged "
           "measure, and its wall time by the ladder's timing (the nearest level's, scaled as n^3, on that level's threads); "
           f"*refused* where the spread is not converged or needs more than {accuracy.N_MAX}/D.", "",
           "| tolerance | " + " | ".join(f"{v} m/s" for v in model["speeds"]) + " |",
           "|---|" + "---|" * len(model["speeds"])]
    for tol in (0.20, 0.10, 0.05, 0.02):
        cells = []
        for v in model["speeds"]:
            ch = accuracy.choose(model, tol, float(v))
            if accuracy.PRIMARY in ch["cannot"] or ch["n"] is None:
                cells.append("refused: " + _cell(ch["cannot"].get(accuracy.PRIMARY, "no converged measure")))
            else:
                w = accuracy.wall_estimate(model, float(v), ch["n"])
                th = accuracy.wall_threads(model, float(v), ch["n"])
                cells.append(f"{ch['n']}/D, about {w / 60:.0f} min on {th} thread{'s' if th > 1 else ''}; promised for "
                             + ", ".join(_cell(accuracy.name(m)) for m in ch["need"])
                             + f" ({len(ch['cannot'])} other measures cannot be promised)")
        out.append(f"| {tol:.0%} | " + " | ".join(cells) + " |")
    out += ["", f"## The main job's error bars ({n_main}/D)", "",
            "`sphv run materials/36NHTU.yaml` runs the seed's case in (r, z) at `sphv.accuracy.MAIN_JOB`'s "
            f"resolution, {n_main}/D; its bars are the model's at that level:", "",
            "| measure | " + " | ".join(f"{v} m/s" for v in model["speeds"]) + " |",
            "|---|" + "---|" * len(model["speeds"])]
    ests = {v: accuracy.estimates(model, float(v), n_main) for v in model["speeds"]}
    for m in next(iter(ests.values())):
        cells = []
        for v, est in ests.items():
            e = est[m]
            cells.append("-" if e["relative"] is None else f"{e['relative']:.1%}" + ("" if e["converged"] else
                                                                                     " (not converged)"))
        out.append(f"| {_cell(accuracy.name(m))} | " + " | ".join(cells) + " |")
    return out + [""]


#: page path -> function returning its Markdown (or (Markdown, figure files))
PAGES = {
    "reference/plugins.md": plugins_page,
    "reference/scene.md": scene_page,
    "reference/materials.md": materials_page,
    "reference/cli.md": cli_page,
    "reference/outputs.md": outputs_page,
    "verification/index.md": verification_page,
    "verification/convergence.md": convergence_page,
    "benchmarks/index.md": benchmarks_page,
}


def generate() -> dict[str, str | bytes]:
    """Every generated file of the site: {path under docs/: text or bytes}."""
    files: dict[str, str | bytes] = {}
    for page, fn in PAGES.items():
        res = fn()
        text, figs = res if isinstance(res, tuple) else (res, [])
        files[page] = text
        for png in figs:
            files[str(Path(page).parent / png.name)] = png.read_bytes()
    return files


if __name__ == "__main__":          # python -m sphv.docgen DIR: write the generated pages there, to read them
    import sys
    dest = Path(sys.argv[1] if len(sys.argv) > 1 else "build/generated")
    for rel, content in generate().items():
        f = dest / rel
        f.parent.mkdir(parents=True, exist_ok=True)
        (f.write_bytes if isinstance(content, bytes) else f.write_text)(content)
        print(f)
