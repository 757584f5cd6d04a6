"""The ``sphv`` command line.

    sphv verify [--quick] [--case C1 --case C2 ...] [--out DIR]   run the verification harness
    sphv list [KIND]                                            registered plug-ins, parameters, units
    sphv explain FILE.yaml                                      validate a material file, print it in SI
    sphv bench conduction|stefan [--quick] [--out DIR]          benchmarks

Bad input gives one message (file, key, expected value and unit) and exit code 2, no traceback.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .errors import InputError, SphvError


def _console():
    from rich.console import Console
    import shutil
    return Console(highlight=False, width=max(shutil.get_terminal_size((120, 40)).columns, 120))


def cmd_list(args) -> int:
    from rich.markup import escape

    from .registry import REGISTRY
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
                con.print(f"      {p.name} = {p.default!r}{unit}  {p.doc}")
    return 0


def cmd_explain(args) -> int:
    from rich.markup import escape

    from .materials import PROPERTIES, load_material
    from .units import ureg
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

    from verification.harness import QUICK_CASES, run_cases, summary_rows
    from .registry import REGISTRY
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
        raise InputError(f"unknown benchmark '{args.name}'; available: conduction, stefan, mechanics", key="bench") from None
    mod.main(quick=args.quick, out=Path(args.out))
    return 0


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
    b = sub.add_parser("bench", help="run a benchmark")
    b.add_argument("name", help="conduction, stefan or mechanics")
    b.add_argument("--quick", action="store_true")
    b.add_argument("--out", default="reports/bench")
    b.set_defaults(fn=cmd_bench)
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.fn(args)
    except SphvError as exc:
        print(f"sphv: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("sphv: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
