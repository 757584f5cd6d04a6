"""Markdown summary of a verification report: ``python -m verification.summary REPORT.json``;
``--expected``: every declared expected failure (XFAIL/XPASS) with its one check, value and mechanism;
``--failed``: every failing check."""
from __future__ import annotations

import json
import sys
from collections import Counter


def main(path):
    rec = json.load(open(path))
    rows = rec["results"]
    print("| case | variant | status | levels | L2 finest | order | other figures (finest level) |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        if not (r["variant"].startswith("pairwise/cubic") or r["variant"] in ("pairwise/enthalpy", "pairwise/apparent")
                or (r["variant"].startswith("seed/cubic") and r["case"].startswith("C"))):
            continue
        lv = r["levels"][-1]
        e = lv["errors"]
        other = []
        for k in ("Tc", "rate_ratio", "uniform_dev", "energy_drift", "front_rel", "front_dx", "staircase_dx",
                  "checkpoint_max_K", "solid_err", "front_err_dx", "front_vs_fem_dx"):
            if k in e:
                other.append(f"{k} {e[k]:.3g}")
        for k in ("fem_error_estimate", "fem_solid_err_estimate", "fem_observed_order"):
            if k in r["metrics"]:
                other.append(f"{k} {r['metrics'][k]:.3g}")
        L2 = f"{e['L2']:.3g}" if "L2" in e else ""
        o = r["orders"].get("L2")
        o = f"{o:.2f}" if o is not None and o == o else ""
        print(f"| {r['case']} | {r['variant']} | {r['status']} | {','.join(str(l['n']) for l in r['levels'])} | "
              f"{L2} | {o} | {'; '.join(other)} |")
    fam = Counter()
    for r in rows:
        fam[(r["variant"].split("/")[0], r["status"])] += 1
    print()
    print("| scheme | " + " | ".join(("PASS", "FAIL", "XFAIL", "XPASS")) + " |")
    print("|---|---|---|---|---|")
    for f in sorted({k[0] for k in fam}):
        print(f"| {f} | " + " | ".join(str(fam[(f, s)]) for s in ("PASS", "FAIL", "XFAIL", "XPASS")) + " |")


def expected(path):
    rec = json.load(open(path))
    print("| case | variant | status | declared check | value | tolerance | mechanism |")
    print("|---|---|---|---|---|---|---|")
    for r in rec["results"]:
        for c in r["checks"]:
            if c.get("expected_to_fail"):
                print(f"| {r['case']} | {r['variant']} | {r['status']} | {c['name']} | {c['value']:.3g} | "
                      f"{c['op']} {c['tol']:g} | {c['expected_to_fail']} |")


def failed(path):
    """Every failing (FAIL) check of a report, one line each: what to look at first after a red run."""
    rec = json.load(open(path))
    print("| case | variant | failing check | value | tolerance |")
    print("|---|---|---|---|---|")
    for r in rec["results"]:
        for c in r["checks"]:
            if not c["passed"] and not c.get("expected_to_fail"):
                print(f"| {r['case']} | {r['variant']} | {c['name']} | {c['value']:.3g} | {c['op']} {c['tol']:g} |")


if __name__ == "__main__":
    if "--expected" in sys.argv:
        expected(sys.argv[-1])
    elif "--failed" in sys.argv:
        failed(sys.argv[-1])
    else:
        main(sys.argv[1])
