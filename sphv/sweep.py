"""Parameter sweeps of the drop-impact scene on Dask (``sphv sweep SWEEP.yaml``).

A sweep file names a base scene and the scene keys to vary; every point is a fully resolved scene
with a stable content hash, run in its own folder ``OUT/points/HASH/``:

    name: seed-three-velocities
    scene: ../docs/scenes/seed.yaml      # optional base scene file (relative to this file)
    material: ../materials/36NHTU.yaml   # optional: the drop's material file
    base:                                # optional: overrides applied to every point
      geometry: axisymmetric
    vary:                                # the product of these lists (any scene key, dotted)
      drop.velocity: [100 m/s, 150 m/s, 200 m/s]
      drop.particles_per_diameter: [16, 24, 32, 48]
    points:                              # and/or explicit points, each crossed with the product
      - {physics.dissipation: monaghan}
      - {physics.dissipation: riemann, physics.regularisation: shifting}
    out: runs/seed-three-velocities      # default: runs/NAME (relative to the working directory)
    store: runs/points                   # optional: the points' folders (default OUT/points); sweeps
                                         # that share a store share the points they have in common
    workers: null                        # default: as many as fit the cores (threads_per_worker each)
    threads_per_worker: 1                # numba threads of one point

Resuming: a point whose folder holds a ``summary.json`` of the same hash is not run again; a point
that failed (its ``error.json``) is reported and rerun only with ``--retry-failed``.  A point's
failure (bad input found while building it, a blow-up) never stops the others.

The hash covers the resolved scene (every key, SI values) and the resolved values of both materials,
not the file paths, and not the code: after a change of the physics, run with a new ``out`` (or
delete the folders) to recompute.

Execution is dask.distributed: a LocalCluster of ``workers`` processes by default, or an existing
cluster (``--scheduler tcp://HOST:PORT`` or a scheduler file); its workers must import the same sphv
and see ``out`` (a shared file system).
"""
from __future__ import annotations

import csv
import hashlib
import itertools
import json
import math
import os
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .errors import InputError, SphvError

#: the summary figures a sweep's table carries for every point (summary.json keys)
MEASURES = ("crystallized_fraction_end_of_impact", "crystallized_fraction_at_half_tau", "crystallized_fraction_at_tau", "crystallized_fraction_at_2tau",
            "crystallized_fraction", "detached_fraction",
            "melt_on_substrate_fraction", "spread_factor_max", "spread_factor_end", "spread_factor_rms_max",
            "spread_factor_rms_at_tau",
            "splat_thickness_m",
            "energy_error_max", "impact_time_s", "thermal_time_s")
#: the measures the study figures extrapolate in resolution
STUDY_MEASURES = {"crystallized_fraction_end_of_impact": "crystallized, end of impact",
                  "crystallized_fraction_at_tau": "crystallized at contact + D0/V",
                  "crystallized_fraction": "crystallized, end of run", "detached_fraction": "detached",
                  "spread_factor_max": "spread factor D_max / D0",
                  "spread_factor_rms_max": "equivalent-disc spread factor D_rms / D0"}


class SweepSpec(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str = "sweep"
    scene: str | None = None
    material: str | None = None
    base: dict[str, Any] = Field(default_factory=dict)
    vary: dict[str, list[Any]] = Field(default_factory=dict)
    points: list[dict[str, Any]] = Field(default_factory=list)
    out: str | None = None
    store: str | None = None
    workers: int | None = Field(None, ge=1)
    threads_per_worker: int = Field(1, ge=1)


@dataclass
class Point:
    """One resolved scene of a sweep: its overrides (what varies), hash and folder."""
    overrides: dict
    scene: Any
    hash: str
    folder: Path
    status: str = "pending"           # pending | done | failed | skipped
    summary: dict | None = None
    error: str | None = None
    wall_s: float | None = None
    label: str = field(default="")


# --------------------------------------------------------------------------------------------------
# planning
def point_hash(sc) -> str:
    """A stable content hash of a resolved scene: every scene value (SI) and both materials' resolved
    property values, the null ones (off) left out; not its name, source file or folder."""
    from .scene import resolve_material, scene_to_dict
    d = scene_to_dict(sc)
    for k in ("name", "source", "base_dir"):
        d.pop(k, None)
    for which in ("drop", "substrate"):
        mat = resolve_material(sc, which)
        d[which]["material"] = {k: v for k, (v, _) in sorted(mat.resolved().items()) if v is not None}
    text = json.dumps(_drop_none(d), sort_keys=True, default=repr, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _drop_none(d):
    """The mapping without its null values (an optional key that is off): a key added to the scene
    schema later, off by default, leaves every existing point's hash as it was."""
    if isinstance(d, dict):
        return {k: _drop_none(v) for k, v in d.items() if v is not None}
    return d


def _label(over: dict) -> str:
    def short(v):
        return f"{v:g}" if isinstance(v, float) else str(v)
    return ", ".join(f"{k.split('.')[-1]}={short(v)}" for k, v in over.items()) or "base"


def expand(spec: SweepSpec) -> list[dict]:
    """The points' overrides: the explicit points, each crossed with the product of ``vary``."""
    keys = list(spec.vary)
    prod = [dict(zip(keys, vals)) for vals in itertools.product(*spec.vary.values())] if keys else [{}]
    explicit = spec.points or [{}]
    return [{**pt, **pr} for pt in explicit for pr in prod]


def load_sweep(path) -> tuple[SweepSpec, Path]:
    from .inputs import read_yaml
    p = Path(path)
    if not p.is_file():
        raise InputError("sweep file not found", file=str(path))
    data = read_yaml(p)
    if not isinstance(data, dict):
        raise InputError("a sweep file must be a mapping", file=str(path), expected="YAML mapping with vary and/or points")
    try:
        spec = SweepSpec.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(q) for q in err["loc"]) or None
        msg = "unknown key (a sweep has name, scene, material, base, vary, points, out, store, workers, " \
              "threads_per_worker)" if err["type"] == "extra_forbidden" else err["msg"].removeprefix("Value error, ")
        raise InputError(msg, file=str(path), key=key) from None
    for k, vals in spec.vary.items():
        if not vals:
            raise InputError("an empty list of values", file=str(path), key=f"vary.{k}", expected="one value or more")
    return spec, p.resolve().parent


def plan(spec: SweepSpec, base_dir: Path, out: Path, *, source: str = "<sweep>") -> list[Point]:
    """Every point resolved and validated (bad input stops the sweep before anything runs, naming the
    sweep file and the point's key), hashed, and given its status from what its folder holds
    (``store/HASH``; the store is ``out/points`` unless the sweep names a shared one)."""
    from .scene import load_scene
    store = Path(spec.store) if spec.store else out / "points"
    scene = None if spec.scene is None else str((base_dir / spec.scene))
    material = None if spec.material is None else str((base_dir / spec.material))
    points, seen = [], {}
    n_prod = max(1, math.prod(len(v) for v in spec.vary.values()))
    for i, over in enumerate(expand(spec)):
        full = {**spec.base, **over}
        try:
            sc = load_scene(scene, material=material, overrides=full)
        except InputError as exc:
            where = "base" if exc.key in spec.base and exc.key not in over else \
                ("vary" if exc.key in spec.vary else f"points[{i // n_prod}]")
            key = f"{where}.{exc.key}" if exc.key in full else exc.key
            raise InputError(f"point {_label(over)}: {exc.detail}", file=source, key=key, expected=exc.expected,
                             unit=exc.unit) from None
        hsh = point_hash(sc)
        if hsh in seen:
            raise InputError(f"points {_label(seen[hsh])} and {_label(over)} resolve to the same scene", file=source,
                             key="points", expected="distinct points")
        seen[hsh] = over
        sc = sc.model_copy(update={"name": f"{spec.name}-{hsh}"})
        pt = Point(over, sc, hsh, store / hsh, label=_label(over))
        _read_status(pt)
        points.append(pt)
    return points


def _read_status(pt: Point):
    summ, err = pt.folder / "summary.json", pt.folder / "error.json"
    if summ.is_file():
        try:
            s = json.loads(summ.read_text())
        except (OSError, json.JSONDecodeError):
            s = None
        if s is not None and s.get("point_hash") == pt.hash:
            pt.status, pt.summary, pt.wall_s = "done", s, sum(s.get("wall_s", {}).values())
            return
    if err.is_file():
        try:
            e = json.loads(err.read_text())
            pt.status, pt.error = "failed", e.get("error", "failed")
        except (OSError, json.JSONDecodeError):
            pt.status, pt.error = "failed", "error.json unreadable"


# --------------------------------------------------------------------------------------------------
# one point (runs on a worker)
def run_point(scene_dict: dict, folder: str, point_hash_: str, threads: int = 1) -> dict:
    """Run one resolved scene in ``folder``; never raises (the error is returned and written to
    ``error.json``, so one point's failure stops no other)."""
    import numba

    from .impact import resume, run_scene
    from .scene import scene_from_dict
    t0 = time.perf_counter()
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    ck = out / "checkpoint.npz"
    if (out / "error.json").is_file():      # a retried failure starts afresh
        (out / "error.json").unlink()
        ck.unlink(missing_ok=True)
    try:
        numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
        if ck.is_file():                    # an interrupted point (killed worker, stopped sweep) resumes
            summ = resume(ck, out=out, quiet=True, echo=lambda text: None)
        else:
            sc = scene_from_dict(scene_dict, scene_dict.get("source", "<sweep point>"), scene_dict.get("base_dir"))
            summ = run_scene(sc, out, quiet=True, echo=lambda text: None)
        summ["point_hash"] = point_hash_
        (out / "summary.json").write_text(json.dumps(summ, indent=1, default=float))
        return {"status": "done", "summary": summ, "wall_s": time.perf_counter() - t0}
    except KeyboardInterrupt:               # stopped, not failed: the point resumes from its checkpoint
        raise
    except BaseException as exc:            # noqa: BLE001 -- a point's failure is data, not a crash of the sweep
        kind = "input" if isinstance(exc, InputError) else "simulation" if isinstance(exc, SphvError) else "error"
        msg = str(exc) if isinstance(exc, SphvError) else f"{type(exc).__name__}: {exc}"
        rec = {"error": msg, "kind": kind, "traceback": traceback.format_exc(), "point_hash": point_hash_,
               "wall_s": time.perf_counter() - t0}
        (out / "error.json").write_text(json.dumps(rec, indent=1))
        return {"status": "failed", "error": msg, "wall_s": rec["wall_s"]}


# --------------------------------------------------------------------------------------------------
# execution
def local_size(n_points: int, threads: int, workers: int | None, scenes=()) -> int:
    """Workers of a LocalCluster: as many as fit the cores at ``threads`` numba threads each, no more
    than there are points, and no more than the machine's memory holds of the largest scene."""
    from .memory import machine_memory, scene_memory
    w = workers or max(1, _cores() // threads)
    peak = max((scene_memory(sc)["peak_bytes"] for sc in scenes), default=0)
    if peak:
        have, _ = machine_memory()
        w = min(w, max(1, int(0.8 * have // peak)))
    return max(1, min(w, n_points))


def _cores() -> int:
    """The cores this process may run on (its affinity where the OS tells it, else the machine's count)."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def oversubscribed(workers: int, threads: int, cores: int | None = None) -> str | None:
    """A warning when a local cluster's ``workers`` x ``threads`` numba threads exceed the cores, else None.
    numba's parallel regions then wait on threads that another worker has taken: two workers of two
    threads on two cores ran a 256-particle ringing block 25 times slower than one thread each
    (docs/journal, "Running the tests")."""
    cores = cores or _cores()
    if workers * threads <= cores:
        return None
    return (f"warning: {workers} worker(s) x {threads} numba thread(s) = {workers * threads} threads on {cores} "
            f"core(s): the workers' parallel loops will wait on each other (measured up to 25x slower); "
            f"use --threads {max(1, cores // workers)} or --workers {max(1, cores // threads)}")


def execute(points: list[Point], *, scheduler: str | None = None, workers: int | None = None, threads: int = 1,
            retry_failed: bool = False, echo=print, quiet: bool = False) -> dict:
    """Run the points that need it on Dask; update each Point in place.  Returns counts and wall."""
    import logging

    from distributed import Client, LocalCluster, wait
    todo = [p for p in points if p.status == "pending" or (retry_failed and p.status == "failed")]
    counts = {"total": len(points), "run": len(todo), "skipped_done": sum(p.status == "done" for p in points),
              "skipped_failed": sum(p.status == "failed" for p in points) if not retry_failed else 0}
    t0 = time.perf_counter()
    if not todo:
        counts["wall_s"] = 0.0
        return counts
    for p in todo:
        p.status, p.error = "pending", None
    cluster = None
    if scheduler:
        target = scheduler
        client = Client(scheduler_file=target) if Path(target).is_file() else Client(target)
        nworkers = max(1, len(client.scheduler_info()["workers"]))
        where = f"scheduler {target}"
    else:
        nworkers = local_size(len(todo), threads, workers, [p.scene for p in todo])
        warn = oversubscribed(nworkers, threads)
        if warn:
            echo(warn)
        cluster = LocalCluster(n_workers=nworkers, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
        client = Client(cluster)
        where = f"a local cluster of {nworkers} worker(s) x {threads} thread(s)"
    from .scene import scene_to_dict
    echo(f"sweep: {len(todo)} point(s) to run of {len(points)} ({counts['skipped_done']} done"
         + (f", {counts['skipped_failed']} failed before, not retried" if counts["skipped_failed"] else "")
         + f") on {where}")
    try:
        futs = {}
        for p in todo:
            f = client.submit(run_point, scene_to_dict(p.scene), str(p.folder), p.hash, threads,
                              key=f"sphv-point-{p.hash}-{time.time_ns()}", pure=False, retries=0)
            futs[f] = p
        pending, done_n, failed_n = set(futs), 0, 0
        while pending:
            try:
                finished, pending = wait(pending, timeout=5.0, return_when="FIRST_COMPLETED")
            except TimeoutError:                  # nothing finished in 5 s
                continue
            for f in finished:
                p = futs[f]
                try:
                    res = f.result()
                except Exception as exc:          # the worker died (memory, a crash): the point failed
                    res = {"status": "failed", "error": f"worker lost: {type(exc).__name__}: {exc}", "wall_s": None}
                    p.folder.mkdir(parents=True, exist_ok=True)
                    (p.folder / "error.json").write_text(json.dumps({"error": res["error"], "kind": "worker",
                                                                       "point_hash": p.hash}, indent=1))
                p.status, p.wall_s = res["status"], res.get("wall_s")
                p.summary, p.error = res.get("summary"), res.get("error")
                done_n += p.status == "done"
                failed_n += p.status == "failed"
                if not quiet:
                    el = time.perf_counter() - t0
                    left = len(todo) - done_n - failed_n
                    eta = el / (done_n + failed_n) * left
                    what = (f"crystallized {p.summary['crystallized_fraction']:.3f}, spread "
                            f"{p.summary['spread_factor_max']:.3f}" if p.status == "done" else f"FAILED: {p.error}")
                    running = min(nworkers, left)
                    echo(f"[{done_n + failed_n}/{len(todo)}] {p.label} ({p.hash}): {what}; {p.wall_s or 0:.1f} s  |  "
                         f"done {done_n}, running {running}, failed {failed_n}, ETA {_fmt_time(eta)}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    counts.update(done=sum(p.status == "done" for p in todo), failed=sum(p.status == "failed" for p in todo),
                  wall_s=time.perf_counter() - t0, workers=nworkers, threads=threads)
    return counts


def _fmt_time(s):
    if not math.isfinite(s):
        return "?"
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min" if s < 7200 else f"{s / 3600:.1f} h"


# --------------------------------------------------------------------------------------------------
# results
def splash_numbers(sc) -> dict:
    """Re, We and the splash parameter K = We^0.5 Re^0.25 of a point (the drop's melt properties)."""
    from .scene import resolve_material
    m = resolve_material(sc, "drop")
    V, D = sc.drop.velocity, sc.drop.diameter
    Re = m.density * V * D / m.viscosity if m.viscosity else math.inf
    We = m.density * V * V * D / m.surface_tension if m.surface_tension else math.inf
    return {"reynolds": Re, "weber": We, "splash_K": math.sqrt(We) * Re ** 0.25}


def rows(points: list[Point]) -> list[dict]:
    """One row per point: its varied keys, status, summary figures, splash numbers and wall time."""
    out = []
    for p in points:
        r = {"hash": p.hash, "label": p.label, "status": p.status, "folder": str(p.folder),
             "velocity_m_s": p.scene.drop.velocity, "particles_per_diameter": p.scene.drop.particles_per_diameter,
             "geometry": p.scene.geometry}
        r.update(p.overrides)
        r.update(splash_numbers(p.scene))
        if p.scene.drop.solid_core is not None or p.scene.drop.inclusions is not None:
            from .scene import explain
            r["initial_solid_fraction"] = explain(p.scene)["initial_solid_fraction"]
        s = p.summary or {}
        for k in MEASURES:
            r[k] = s.get(k)
        r["particles"] = s.get("particles")
        r["wall_s"] = sum(s["wall_s"].values()) if s.get("wall_s") else p.wall_s
        share = (s.get("energy_budget_share") or {})
        for name, v in share.items():          # shares of the impact energy
            if isinstance(v, (int, float)):
                r[f"share_{name}"] = v
        groups = share.get("dissipation_by_material_and_state_J") or {}
        if groups:                              # the pair dissipation, whichever kind, and where it went
            r["share_pair_dissipation"] = float(sum(groups.values()))
            for name, v in groups.items():
                r[f"share_pair_dissipation:{name}"] = v
        r["error"] = p.error
        out.append(r)
    return out


def write_table(table: list[dict], out: Path):
    cols = []
    for r in table:
        cols += [k for k in r if k not in cols]
    with open(out / "sweep.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=cols)
        w.writeheader()
        for r in table:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in cols})
    (out / "sweep.json").write_text(json.dumps(table, indent=1, default=float))


# --------------------------------------------------------------------------------------------------
# Richardson extrapolation in resolution
def observed_order(n, f):
    """The observed order p of three levels n1 < n2 < n3 (particles per diameter; spacing ~ 1/n) with
    values f, for any refinement ratios: the root of Celik et al. (2008), J. Fluids Eng. 130, 078001,
    eq. (3), p ln r21 = ln|e32/e21| + q(p), q(p) = ln((r21^p - s) / (r32^p - s)), s = sign(e32/e21),
    with r21 = n3/n2, r32 = n2/n1, e21 = f2 - f3, e32 = f1 - f2 (1 the coarsest), found by bracketing
    and Brent's method (the paper's fixed-point iteration diverges for unequal ratios).
    Returns (p, s); p is None when the differences vanish or no order in (0, 20] solves it."""
    from scipy.optimize import brentq
    (n1, n2, n3), (f1, f2, f3) = n, f
    e21, e32 = f2 - f3, f1 - f2
    if e21 == 0 or e32 == 0:
        return None, 0
    r21, r32 = n3 / n2, n2 / n1
    s = math.copysign(1.0, e32 / e21)
    lr = math.log(abs(e32 / e21))

    def g(p):
        return p * math.log(r21) - (lr + math.log((r21 ** p - s) / (r32 ** p - s)))
    grid = [1e-3 * 1.1 ** k for k in range(int(math.log(2e4) / math.log(1.1)) + 1)]
    vals = []
    for p in grid:
        try:
            vals.append(g(p))
        except (ValueError, ZeroDivisionError, OverflowError):
            vals.append(math.nan)
    for a, b, ga, gb in zip(grid, grid[1:], vals, vals[1:]):
        if math.isfinite(ga) and math.isfinite(gb) and ga * gb <= 0:
            return (a if ga == 0 else brentq(g, a, b, xtol=1e-14, rtol=1e-13)), s
    return None, s


#: the order assumed where three levels give none in [P_MIN, P_MAX] (monotone): SPH with free
#: surfaces and shocks is first order (docs/references.md; the drop study's increments halve at most as
#: the spacing halves); with this assumption the safety factor is 3 (Roache's two-level GCI)
P_ASSUMED, P_MIN, P_MAX = 1.0, 0.5, 4.0


def extrapolate(ns, fs) -> dict:
    """Richardson-extrapolated value of a measure over resolutions ``ns`` (values ``fs``), with the
    grid-convergence index of the two finest levels as its error bar (Roache 1994, J. Fluids Eng. 116;
    Celik et al. 2008): f_ext = f_fine + (f_fine - f_next) / (r^p - 1), error = Fs |f_fine - f_next| /
    (r^p - 1), with the observed order of the three finest levels and Fs = 1.25 where it is monotone and
    within [0.5, 4], else the assumed first order and Fs = 3."""
    pts = sorted((n, f) for n, f in zip(ns, fs) if f is not None and math.isfinite(f))
    if len(pts) < 2:
        return {"value": pts[-1][1] if pts else None, "error": None, "order": None, "order_observed": False,
                "levels": len(pts)}
    (n2, f2), (n3, f3) = pts[-2], pts[-1]
    p, observed = None, False
    if len(pts) >= 3:
        po, s = observed_order([q[0] for q in pts[-3:]], [q[1] for q in pts[-3:]])
        if po is not None and s > 0 and P_MIN <= po <= P_MAX:
            p, observed = po, True
    if p is None:
        p = P_ASSUMED
    r = n3 / n2
    d = (f3 - f2) / (r ** p - 1)
    fs_ = 1.25 if observed else 3.0
    return {"value": f3 + d, "error": fs_ * abs(d), "order": p, "order_observed": observed, "levels": len(pts),
            "finest": f3}


def study(table: list[dict], group_keys=None) -> list[dict]:
    """Extrapolated measures for each configuration and velocity: rows grouped by every varied key
    but the resolution."""
    done = [r for r in table if r["status"] == "done"]
    skip = {"hash", "label", "status", "folder", "particles_per_diameter", "particles", "wall_s", "error",
            "reynolds", "weber", "splash_K", "drop.particles_per_diameter", "initial_solid_fraction", *MEASURES}
    if group_keys is None:
        group_keys = sorted({k for r in done for k in r if k not in skip and not k.startswith("share_")})
    groups = {}
    for r in done:
        groups.setdefault(tuple(str(r.get(k)) for k in group_keys), []).append(r)
    out = []
    for key, rr in groups.items():
        rr = sorted(rr, key=lambda r: r["particles_per_diameter"])
        ns = [r["particles_per_diameter"] for r in rr]
        row = {**dict(zip(group_keys, key)), "velocity_m_s": rr[0]["velocity_m_s"], "resolutions": ns,
               "wall_s": [r["wall_s"] for r in rr]}
        for m in STUDY_MEASURES:
            row[m] = extrapolate(ns, [r.get(m) for r in rr])       # None: a point summarised before m existed
            row[m]["values"] = [r.get(m) for r in rr]
        out.append(row)
    return out


def _conf_names(confs) -> list[str]:
    """Short names of the configurations: only the keys that differ between them, a plug-in mapping
    by its model's name."""
    import ast
    keys = [k for k, _ in confs[0]] if confs else []
    vary = [k for k in keys if len({dict(c).get(k) for c in confs}) > 1]

    def short(v):
        try:
            d = ast.literal_eval(v) if isinstance(v, str) and v.startswith("{") else v
        except (ValueError, SyntaxError):
            d = v
        return d.get("model", str(d)) if isinstance(d, dict) else str(d)
    return [", ".join(short(dict(c)[k]) if k.startswith("physics.") else f"{k.split('.')[-1]}={short(dict(c)[k])}"
                      for k in vary) or "sphv" for c in confs]


def figures(table: list[dict], out: Path) -> list[Path]:
    """sweep.png: each study measure against velocity, one colour per configuration, darker with
    resolution, the extrapolated values with their GCI error bars, the seed's finding;
    time_error.png: the wall time of each run against its error relative to the extrapolated value."""
    from matplotlib.lines import Line2D

    from .plots import _plt
    plt = _plt()
    ex = study(table)
    done = [r for r in table if r["status"] == "done"]
    if not done:
        return []
    skip = ("velocity_m_s", "resolutions", "wall_s", "drop.velocity", *STUDY_MEASURES)
    confs = sorted({tuple((k, v) for k, v in e.items() if k not in skip) for e in ex})
    names = _conf_names(confs)
    allns = sorted({n for e in ex for n in e["resolutions"]})
    fig, axs = plt.subplots(2, 3, figsize=(15.0, 8.0))
    files = []
    for ax, (m, title) in zip(axs.ravel(), STUDY_MEASURES.items()):
        lo, hi = math.inf, -math.inf
        for ci, conf in enumerate(confs):
            mine = [e for e in ex if all(e.get(k) == v for k, v in conf)]
            for n in allns:
                pts = sorted((e["velocity_m_s"], e[m]["values"][e["resolutions"].index(n)]) for e in mine
                             if n in e["resolutions"] and e[m]["values"][e["resolutions"].index(n)] is not None)
                if pts:
                    ax.plot([q[0] for q in pts], [q[1] for q in pts], "o-", ms=3, lw=1.0, c=f"C{ci}",
                            alpha=0.25 + 0.75 * (allns.index(n) + 1) / len(allns))
                    lo, hi = min(lo, *(q[1] for q in pts)), max(hi, *(q[1] for q in pts))
            xe = sorted((e["velocity_m_s"], e[m]["value"], e[m]["error"]) for e in mine if e[m]["error"] is not None)
            if xe:
                dv = 3.0 * (ci - 0.5 * (len(confs) - 1))          # side by side, not on top of each other
                ax.errorbar([q[0] + dv for q in xe], [q[1] for q in xe], yerr=[q[2] for q in xe], fmt="s", c=f"C{ci}",
                            mec="k", capsize=3, lw=0.8)
                lo, hi = min(lo, *(q[1] for q in xe)), max(hi, *(q[1] for q in xe))
        pad = 0.15 * (hi - lo) if hi > lo else 0.1
        if math.isfinite(lo):                  # (no values: points summarised before the measure existed)
            ax.set_ylim(lo - pad, hi + pad)
        if m.startswith("crystallized"):
            ax.axhline(0.2, c="0.5", lw=0.8, ls=":")
            ax.axvline(150.0, c="0.5", lw=0.8, ls="--")
            ax.text(152, 0.21, "seed: ~150 m/s critical, < 20 % crystallized above", fontsize=6, color="0.35")
        ax.set_xlabel("impact velocity (m/s)")
        ax.set_title(title, fontsize=9)
    handles = [Line2D([], [], c=f"C{ci}", marker="o", label=nm) for ci, nm in enumerate(names)]
    handles += [Line2D([], [], c="k", alpha=0.25 + 0.75 * (k + 1) / len(allns), label=f"{n}/D") for k, n in enumerate(allns)]
    handles.append(Line2D([], [], c="0.5", marker="s", mec="k", ls="none",
                          label="Richardson-extrapolated, GCI error bar (clipped to the plot)"))
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=7, frameon=False)
    fig.subplots_adjust(left=0.07, right=0.98, top=0.95, bottom=0.12, hspace=0.3, wspace=0.2)
    fig.savefig(out / "sweep.png", dpi=130)
    plt.close(fig)
    files.append(out / "sweep.png")
    # run time against error: every run's wall time against |f - f_extrapolated| / |f_extrapolated|
    pairs = []
    for ci, conf in enumerate(confs):
        for e in ex:
            if not all(e.get(k) == v for k, v in conf):
                continue
            for r in done:
                if r["velocity_m_s"] == e["velocity_m_s"] and r["particles_per_diameter"] in e["resolutions"] and \
                        all(str(r.get(k)) == str(v) for k, v in conf):
                    pairs.append((ci, e, r))
    if any(e["spread_factor_max"]["error"] is not None for _, e, _ in pairs):
        fig, axs = plt.subplots(1, 2, figsize=(10, 4.0))
        for ax, m in zip(axs, ("spread_factor_max", "crystallized_fraction_end_of_impact")):
            for ci, nm in enumerate(names):
                sel = [(e, r) for c, e, r in pairs if c == ci and e[m]["error"] is not None and r.get(m) is not None]
                xs = [r["wall_s"] for _, r in sel]
                ys = [max(abs(r[m] - e[m]["value"]) / max(abs(e[m]["value"]), 1e-12), 1e-4) for e, r in sel]
                ax.loglog(xs, ys, "o", ms=4, c=f"C{ci}", label=nm)
                for (e, r), xv, yv in zip(sel, xs, ys):
                    ax.annotate(f"{r['particles_per_diameter']}", (xv, yv), fontsize=5, xytext=(2, 2),
                                textcoords="offset points")
            for lv, ls in ((0.05, ":"), (0.02, "--")):
                ax.axhline(lv, c="0.5", lw=0.8, ls=ls)
            ax.set_xlabel("wall time of the run (s, 1 thread)")
            ax.set_ylabel(f"|error| of {STUDY_MEASURES[m]}\nagainst the extrapolated value (relative)")
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "time_error.png", dpi=130)
        plt.close(fig)
        files.append(out / "time_error.png")
    return files


def print_table(con, table: list[dict]):
    from rich.table import Table
    varied = [k for k in table[0] if "." in k or k == "geometry"] if table else []
    tab = Table(title="sphv sweep")
    for c in ("hash", *[v.split(".")[-1] for v in varied], "status", "crystal-\nlized\nimpact", "crystal-\nlized\nat D0/V",
              "crystal-\nlized", "detached", "D_max\n/D0", "D_rms\n/D0", "K", "max\n|dE|", "wall s"):
        tab.add_column(c, no_wrap=True)
    for r in table:
        f = (lambda k, fmt: "" if r.get(k) is None else format(r[k], fmt))
        tab.add_row(r["hash"][:8], *[str(r.get(v)) for v in varied], r["status"],
                    f("crystallized_fraction_end_of_impact", ".3f"), f("crystallized_fraction_at_tau", ".3f"),
                    f("crystallized_fraction", ".3f"), f("detached_fraction", ".3f"), f("spread_factor_max", ".3f"),
                    f("spread_factor_rms_max", ".3f"), f("splash_K", ".0f"),
                    f("energy_error_max", ".1e"), f("wall_s", ".1f"))
    con.print(tab)
    for r in table:
        if r["status"] == "failed":
            con.print(f"[red]failed[/red] {r['hash']} ({r['label']}): {r['error']}")


def run_sweep(path, *, scheduler=None, workers=None, threads=None, retry_failed=False, out=None, echo=print,
              quiet=False, dry_run=False) -> tuple[list[Point], dict, Path]:
    """Plan and execute a sweep file; write OUT/sweep.csv, sweep.json, study.json and the figures."""
    spec, base_dir = load_sweep(path)
    out = Path(out or spec.out or Path("runs") / spec.name)
    points = plan(spec, base_dir, out, source=str(path))
    threads = threads or spec.threads_per_worker
    return _finish(points, out, dry_run=dry_run, scheduler=scheduler, workers=workers or spec.workers,
                   threads=threads, retry_failed=retry_failed, echo=echo, quiet=quiet, name=spec.name)


def _finish(points, out: Path, *, dry_run, scheduler, workers, threads, retry_failed, echo, quiet, name):
    out.mkdir(parents=True, exist_ok=True)
    if dry_run:
        return points, {"total": len(points), "run": 0, "wall_s": 0.0}, out
    counts = execute(points, scheduler=scheduler, workers=workers, threads=threads, retry_failed=retry_failed,
                     echo=echo, quiet=quiet)
    table = rows(points)
    write_table(table, out)
    (out / "study.json").write_text(json.dumps(study(table), indent=1, default=float))
    counts["figures"] = [str(f) for f in figures(table, out)]
    counts["name"] = name
    (out / "sweep_run.json").write_text(json.dumps(counts, indent=1, default=float))
    return points, counts, out


def run_points(overrides: list[dict], *, scene=None, material=None, out, name="study", store=None, **kw):
    """`sphv run ... --velocity 100,150,200`: the same machinery on a list of override sets (``store``: the
    points' folders, shared with a sweep's, default OUT/points)."""
    spec = SweepSpec(name=name, points=overrides, scene=None if scene is None else str(Path(scene).resolve()),
                     material=None if material is None else str(Path(material).resolve()),
                     store=None if store is None else str(Path(store).resolve()))
    points = plan(spec, Path.cwd(), Path(out), source=str(scene or "<command line>"))
    return _finish(points, Path(out), dry_run=False, name=name, **kw)
