"""The verification harness: cases, checks with reasons, observed orders, and the report.

A case is a function registered as ``@register("case", "C1", doc=...)`` that takes ``quick`` and
returns a list of :class:`Result` (one per scheme/kernel variant).  A result holds, for each
resolution level, the error norms and wall time; its :class:`Check` list says what is asserted,
against what tolerance and why.

An expected failure waives one named check, no more: ``result.expect_fail(check_name, mechanism)``
declares that this check of this result is expected to fail, and why.  Every other check of the
result is still enforced.  Status: FAIL if any undeclared check fails; otherwise XFAIL if a declared
check fails; otherwise XPASS if a check was declared (it passed anyway); otherwise PASS.  A
declaration naming a check the result does not have is an error (it would hide nothing, silently).
"""
from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class Check:
    name: str
    value: float
    op: str            # "<=" or ">="
    tol: float
    reason: str

    def __post_init__(self):
        if self.op not in ("<=", ">="):      # any other op would silently be read as ">="
            raise ValueError(f"check {self.name!r}: op must be '<=' or '>=', not {self.op!r}")

    @property
    def passed(self) -> bool:
        if not math.isfinite(self.value):
            return False
        return self.value <= self.tol if self.op == "<=" else self.value >= self.tol


@dataclass
class Level:
    n: int                      # particles per reference length (resolution label)
    dx: float
    errors: dict                # e.g. {"L2": ..., "Linf": ...} (relative)
    wall_s: float
    particles: int = 0
    steps: int = 0


@dataclass
class Result:
    case: str
    variant: str
    title: str
    reference: str
    levels: list = field(default_factory=list)
    checks: list = field(default_factory=list)
    expected: dict = field(default_factory=dict)   # check name -> mechanism of its expected failure
    metrics: dict = field(default_factory=dict)
    profile: dict | None = None     # finest level: {"x": ..., "sph": ..., "ref": ..., "xlabel": ...}

    def expect_fail(self, check: str, mechanism: str) -> "Result":
        """Declare that the check named ``check`` is expected to fail, by ``mechanism``: one check a
        result, no more (a second declaration is an error)."""
        if self.expected and check not in self.expected:
            raise ValueError(f"{self.case} {self.variant}: an expected failure waives one check; "
                             f"{next(iter(self.expected))!r} is declared already, not also {check!r}")
        self.expected[check] = mechanism
        return self

    def _validate(self):
        names = {c.name for c in self.checks}
        unknown = [k for k in self.expected if k not in names]
        if unknown:
            raise ValueError(f"{self.case} {self.variant}: expected failure declared for unknown check(s) {unknown}; "
                             f"the checks are {sorted(names)}")

    @property
    def passed(self) -> bool:
        return bool(self.checks) and all(c.passed for c in self.checks)

    @property
    def expected_failure(self) -> str | None:
        """The declared mechanisms, one line (for reports); None when nothing is declared."""
        if not self.expected:
            return None
        return "; ".join(f"[{k}] {v}" for k, v in self.expected.items())

    @property
    def status(self) -> str:
        self._validate()
        if not self.checks:
            return "FAIL"
        undeclared = [c for c in self.checks if c.name not in self.expected]
        if not all(c.passed for c in undeclared):
            return "FAIL"
        declared = [c for c in self.checks if c.name in self.expected]
        if any(not c.passed for c in declared):
            return "XFAIL"
        return "XPASS" if declared else "PASS"

    def order(self, norm="L2") -> float:
        return observed_order([lv.dx for lv in self.levels], [lv.errors[norm] for lv in self.levels])

    def to_json(self) -> dict:
        d = asdict(self)
        d["status"] = self.status
        d["expected_failure"] = self.expected_failure
        d["checks"] = [dict(asdict(c), passed=c.passed, expected_to_fail=self.expected.get(c.name))
                       for c in self.checks]
        d["orders"] = {k: self.order(k) for k in (self.levels[0].errors if self.levels else {})}
        if self.levels and "L2" in self.levels[0].errors:
            d["pairwise_orders_L2"] = pairwise_orders([lv.dx for lv in self.levels],
                                                      [lv.errors["L2"] for lv in self.levels])
        if self.profile is not None:
            d["profile"] = {k: (np.asarray(v).tolist() if not isinstance(v, str) else v)
                            for k, v in self.profile.items()}
        return d


def observed_order(dx, err) -> float:
    """Least-squares slope of log(err) against log(dx) over all levels (>= 3 required)."""
    dx = np.asarray(dx, float)
    err = np.asarray(err, float)
    if dx.size < 3 or np.any(err <= 0) or not np.all(np.isfinite(err)):
        return float("nan")
    return float(np.polyfit(np.log(dx), np.log(err), 1)[0])


def pairwise_orders(dx, err) -> list[float]:
    """Orders between consecutive levels (reported beside the least-squares one)."""
    dx, err = np.asarray(dx, float), np.asarray(err, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return [float(np.log(err[i] / err[i + 1]) / np.log(dx[i] / dx[i + 1])) for i in range(len(dx) - 1)]


#: The quick set (`sphv verify --quick`, the test suite): the cases that run in seconds to a minute each.  The
#: full set adds the long ones: S4 (a 2D scikit-fem Stefan reference), M4 (the plate), M7, M8, R2 (the
#: Taylor-Green vortex), A4-A6 and the surface-tension cases T1-T4.  (M1, M2 and the M6 material-point checks
#: are also property tests in tests/.)
QUICK_CASES = ("C1", "C2", "C3", "C4", "C5", "S1", "S2", "S3", "S5", "M1", "M2", "M3", "M5", "M6", "R1", "R3", "A1", "A2", "A3",
               "B1", "B2", "B3")


class Timer:
    def __enter__(self):
        self.t0 = time.perf_counter()
        return self

    def __exit__(self, *a):
        self.s = time.perf_counter() - self.t0


def load_cases():
    """Register the verification cases (kind ``case``): the harness loads them, the core does not."""
    from . import cases  # noqa: F401  (importing runs their @register decorators)


def run_cases(names, quick: bool, out: Path | None, echo=print) -> list[Result]:
    from sphv.registry import REGISTRY
    load_cases()

    from sphv.provenance import machine

    from .cases.common import warm_up
    # the machine and the source revision as the run starts (a checkout edited during a long run would
    # otherwise be recorded as the one that ran)
    meta = {"started": time.strftime("%Y-%m-%dT%H:%M:%S"), "machine": machine()}
    t0 = time.perf_counter()
    warm_up()
    echo(f"  compile / warm-up: {time.perf_counter() - t0:.1f} s")
    results = []
    for k, name in enumerate(names, 1):
        plug = REGISTRY.plugin("case", name)
        echo(f"  [{k}/{len(names)}] {name}: {plug.doc} ...")
        t0 = time.perf_counter()
        rs = plug.obj(quick=quick)
        nfail = sum(r.status == "FAIL" for r in rs)
        echo(f"        {len(rs)} variants in {time.perf_counter() - t0:.1f} s" + (f", {nfail} FAIL" if nfail else ""))
        results.extend(rs)
        if out is not None:
            write_report(results, out, quick, plot=rs, meta=meta)   # after every case: a crash loses no finished case
    return results


def summary_rows(results):
    rows = []
    for r in results:
        fin = r.levels[-1] if r.levels else None
        rows.append({
            "case": r.case, "variant": r.variant, "status": r.status,
            "levels": ",".join(str(lv.n) for lv in r.levels),
            "L2": fin.errors.get("L2", float("nan")) if fin else float("nan"),
            "Linf": fin.errors.get("Linf", float("nan")) if fin else float("nan"),
            "order": r.order("L2") if r.levels and "L2" in r.levels[0].errors else float("nan"),
            "wall_s": sum(lv.wall_s for lv in r.levels),
            "checks": "; ".join(f"{c.name} {c.value:.3g} {c.op} {c.tol:g}{'' if c.passed else ' !'}" for c in r.checks),
            "why": r.expected_failure or "",
        })
    return rows


def write_report(results, out: Path, quick: bool, plot=None, meta=None) -> None:
    """The JSON report of ``results`` and the figures of ``plot`` (default: all of them); ``meta``: the run's
    start time and machine (:func:`run_cases`), else the machine now.  ``date`` is when the report was written."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    import numba
    from sphv.provenance import machine
    record = {"quick": quick, "threads": numba.get_num_threads(),
              "date": time.strftime("%Y-%m-%dT%H:%M:%S"), **(meta or {"machine": machine()}),
              "results": [r.to_json() for r in results]}
    (out / "verification.json").write_text(json.dumps(record, indent=1, default=float))
    from .figures import plot_results
    plot_results(results if plot is None else plot, out)
