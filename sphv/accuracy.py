"""The error model of the drop study's answers: how far each reported measure is from its converged value at a
given resolution, fitted to the project's own convergence runs of today's default scene and shipped with the
package (``sphv/data/error_model.json``).

For each impact speed of the ladder and each measure f, the runs at n = n_1 < ... < n_k particles per
diameter give the Richardson-extrapolated value f_ext with its grid-convergence index (GCI) and the observed
order p (:func:`sphv.sweep.extrapolate`: the three finest levels, Fs = 1.25 where the order is observed in
[0.5, 4] and monotone, else first order assumed and Fs = 3).  The relative error at a resolution n is modelled
as the finest level's, scaled with the order,

    e(n) = |f(n_k) - f_ext| / |f_ext| * (n_k / n)^p,

and a measure is *converged* when its GCI, relative to |f_ext|, is below :data:`CONVERGED` (else no tolerance
can be promised for it: its error bar is as large as the answer's change).  :func:`choose` takes a tolerance
and returns the coarsest resolution at which every converged measure's modelled error meets it, and says
which measures it cannot be met for.

The model belongs to one state of the defaults: :func:`defaults_stamp` digests the default (r, z) scene's
resolved values, both materials and every registered plug-in's parameter defaults; ``tests/test_accuracy.py``
fails when the shipped model's stamp is not today's, i.e. when a default changed and the model was not
regenerated.  Regenerate it (the runs are resumable and on Dask, ``sphv sweep``):

    sphv sweep docs/sweeps/convergence_defaults.yaml --workers 2
    python -m sphv.accuracy fit runs/convergence-defaults
"""
from __future__ import annotations

import hashlib
import json
import math
import sys
import time
from pathlib import Path

MODEL_PATH = Path(__file__).resolve().parent / "data" / "error_model.json"
SWEEP_FILE = "docs/sweeps/convergence_defaults.yaml"
GEOMETRY = "axisymmetric"

#: the measures the model covers (summary.json keys) and their names in tables
MEASURES = {
    "spread_factor_rms_max": "equivalent-disc spread D_rms/D0, largest",
    "spread_factor_rms_at_tau": "equivalent-disc spread D_rms/D0 at contact + D0/V",
    "spread_factor_max": "spread factor D_max/D0, largest",
    "crystallized_fraction_at_half_tau": "crystallized at contact + D0/(2V)",
    "crystallized_fraction_at_tau": "crystallized at contact + D0/V",
    "crystallized_fraction_at_2tau": "crystallized at contact + 2 D0/V",
    "crystallized_fraction": "crystallized at the end",
    "detached_fraction": "detached",
}
#: the energy shares (``energy_budget_share``) the model covers, as ``share.KEY``
#: (not internal_J: it holds the hot drop's whole thermal energy, hundreds of impact energies, not a channel)
SHARES = ("kinetic_J", "plastic_J", "viscous_J", "artificial_viscosity_J", "surface_J")
#: the answer a tolerance must be met for: a run is refused where the model cannot promise it.  The spread at
#: contact + D0/V, not the largest spread: the largest is reached when the impact stage stops, on a speed
#: criterion whose time moves with resolution (53-90 ns at 16-64/D), and it does not converge by 64/D; at a
#: fixed moment the spread does (docs/journal, "Error bars on every answer")
PRIMARY = "spread_factor_rms_at_tau"

def name(measure: str) -> str:
    """A measure's name in tables: 'energy share, plastic' for share.plastic_J."""
    if measure.startswith("share."):
        return "energy share, " + measure[6:].removesuffix("_J").replace("_", " ")
    return MEASURES.get(measure, measure)


#: the finest resolution a tolerance may ask for: (r, z) at 128/D runs for hours on two threads
N_MAX = 128

#: the main job, ``sphv run MATERIAL`` with no scene, geometry or resolution: the seed's case in (r, z) at the
#: finest resolution of the ladder whose run fits about three minutes on two cores (64/D: about 8 min there), so
#: its answers come with the model's error bars; the quarter-3D preview is ``--geometry quarter``
MAIN_JOB = {"geometry": GEOMETRY, "drop.particles_per_diameter": 48}

#: ``sphv run --converge``'s levels when none are given: three, refined by 2, the finest at the main job's cost
#: and beyond (see the Convergence page for what each costs)
CONVERGE_LADDER = (16, 32, 64)

#: a measure whose GCI exceeds this share of its extrapolated value is reported as not converged
CONVERGED = 0.10


def _default_scene(velocity: float = 150.0, n: int = 16):
    from .scene import MATERIALS_DIR, load_scene
    return load_scene(None, material=str(MATERIALS_DIR / "36NHTU.yaml"),
                      overrides={"geometry": GEOMETRY, "drop.velocity": f"{velocity!r} m/s",
                                 "drop.particles_per_diameter": n})


def defaults_stamp() -> str:
    """A digest of what the model depends on besides the code's numerics: the default (r, z) scene (every value,
    SI, and both materials' values; :func:`sphv.sweep.point_hash`) and every registered plug-in's parameter
    defaults (a default changed in a Param changes every run that uses the plug-in)."""
    from .registry import REGISTRY
    from .sweep import point_hash
    params = {f"{kind}:{name}": {p.name: repr(p.default) for p in REGISTRY.plugin(kind, name).params}
              for kind in REGISTRY.kinds() if kind != "case" for name in REGISTRY.names(kind)}
    text = point_hash(_default_scene()) + json.dumps(params, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def is_default_point(folder_hash: str, summary: dict) -> bool:
    """Whether a sweep point (its folder is named by :func:`sphv.sweep.point_hash` of the scene it ran) is today's
    default (r, z) scene at its speed and resolution."""
    from .sweep import point_hash
    return folder_hash == point_hash(_default_scene(float(summary["velocity_m_s"]),
                                                    int(summary["particles_per_diameter"])))


def is_default_scene(sc) -> bool:
    """Whether a scene's physics is today's default (r, z) scene at its speed and resolution: what it writes
    and the tolerance asked of it aside (they do not change the answers)."""
    if sc.geometry != GEOMETRY:
        return False
    from .sweep import point_hash
    ref = _default_scene(float(sc.drop.velocity), int(sc.drop.particles_per_diameter))
    return point_hash(sc.model_copy(update={"output": ref.output, "tolerance": None})) == point_hash(ref)


def value_of(summary: dict, key: str):
    """A measure's value in a summary (``share.KEY``: an energy share)."""
    if key.startswith("share."):
        return (summary.get("energy_budget_share") or {}).get(key[6:])
    return summary.get(key)


def fit_measure(ns, fs) -> dict:
    """One measure's entry: the extrapolated value, its GCI, the order, whether the order was observed, the
    finest level and its relative error, and whether the measure counts as converged."""
    from .sweep import extrapolate
    ex = extrapolate(ns, fs)
    pts = sorted((n, f) for n, f in zip(ns, fs) if f is not None and math.isfinite(f))
    out = {"levels": [n for n, _ in pts], "values": [f for _, f in pts], "value": ex["value"], "gci": ex["error"],
           "order": ex["order"], "order_observed": ex["order_observed"]}
    if ex["error"] is None or not ex["value"]:
        out.update(finest_error=None, converged=False)
        return out
    scale = abs(ex["value"])
    out["finest_error"] = abs(pts[-1][1] - ex["value"]) / scale
    out["gci_relative"] = ex["error"] / scale
    out["converged"] = bool(out["gci_relative"] <= CONVERGED)
    return out


def predicted_error(entry: dict, n: int) -> float | None:
    """The modelled relative error of a measure at n particles per diameter, its estimated distance from the
    extrapolated value (None: no model)."""
    if entry.get("finest_error") is None:
        return None
    return entry["finest_error"] * (entry["levels"][-1] / n) ** entry["order"]


def safety_factor(entry: dict) -> float:
    """The GCI's factor of safety (Roache): 1.25 where the order was observed, 3 where it was assumed."""
    return 1.25 if entry.get("order_observed") else 3.0


def error_bar(entry: dict, n: int) -> float | None:
    """A measure's relative error bar at n per diameter: the modelled error times the GCI's factor of safety
    (at the ladder's finest level it is the GCI itself); what a tolerance is met by and what is printed."""
    e = predicted_error(entry, n)
    return None if e is None else safety_factor(entry) * e


def ladder(rows: list[dict]) -> dict:
    """Each speed's ladder from its runs' summaries: {speed: {"resolutions", "wall_s", "measures": {measure:
    fit_measure(...) and "level_errors", each level's relative distance from the extrapolated value}}}."""
    by_v: dict[float, list[dict]] = {}
    for r in rows:
        by_v.setdefault(round(float(r["velocity_m_s"]), 6), []).append(r)
    speeds = {}
    for v, rr in sorted(by_v.items()):
        rr = sorted(rr, key=lambda r: r["particles_per_diameter"])
        ns = [r["particles_per_diameter"] for r in rr]
        measures = {}
        for k in (*MEASURES, *(f"share.{s}" for s in SHARES)):
            vals = [value_of(r, k) for r in rr]
            e = fit_measure(ns, vals)
            e["level_errors"] = [None if f is None or not e["value"] else abs(f - e["value"]) / abs(e["value"])
                                 for f in vals]
            measures[k] = e
        speeds[f"{v:g}"] = {"resolutions": ns,
                            "wall_s": [None if r.get("partial") else sum((r.get("wall_s") or {}).values()) for r in rr],
                            "threads": [int(r.get("threads", 1)) for r in rr],
                            "partial": [bool(r.get("partial")) for r in rr], "measures": measures}
    return speeds


def fit(rows: list[dict]) -> dict:
    """The model from the ladder's summaries (``summary.json`` dicts of the default (r, z) scene)."""
    return {"stamp": defaults_stamp(), "generated": time.strftime("%Y-%m-%dT%H:%M:%S"), "geometry": GEOMETRY,
            "command": f"sphv sweep {SWEEP_FILE} --workers 2 && python -m sphv.accuracy fit runs/convergence-defaults",
            "converged_below": CONVERGED, "speeds": ladder(rows)}


def load(path: Path | None = None) -> dict:
    return json.loads(Path(path or MODEL_PATH).read_text())


def _speed_entry(model: dict, velocity: float) -> tuple[str, dict]:
    """The ladder at the nearest fitted speed (the model is not interpolated between speeds)."""
    key = min(model["speeds"], key=lambda k: abs(float(k) - velocity))
    return key, model["speeds"][key]


def choose(model: dict, tolerance: float, velocity: float, n_max: int = N_MAX) -> dict:
    """The coarsest even resolution (>= 8) at which every converged measure's error bar (:func:`error_bar`) is
    within ``tolerance`` (a fraction); measures that are not converged, or that need more than ``n_max``, are listed
    apart.  Returns {"n", "speed", "errors": {measure: its bar at n}, "need": {measure: its own resolution},
    "cannot": {measure: why}, "too_fine": {measure: the resolution beyond n_max it would need}}."""
    key, sp = _speed_entry(model, velocity)
    cannot, need, too_fine = {}, {}, {}
    for m, e in sp["measures"].items():
        if not e.get("converged"):
            gci = e.get("gci_relative")
            cannot[m] = ("not converged by the ladder's finest level "
                         f"({e['levels'][-1]}/D): GCI " + (f"{gci:.1%}" if gci is not None else "unknown")
                         + " of its value") if e["levels"] else "no level of the ladder carries it"
            continue
        if e["finest_error"] <= 0:
            need[m] = 8
            continue
        n = e["levels"][-1] * (safety_factor(e) * e["finest_error"] / tolerance) ** (1.0 / e["order"])
        n = max(8, 2 * math.ceil(n / 2))
        if n > n_max:
            cannot[m] = f"needs {n}/D, beyond {n_max}/D"
            too_fine[m] = n
        else:
            need[m] = n
    n = max(need.values()) if need else None
    errors = {m: error_bar(sp["measures"][m], n) for m in need} if n else {}
    return {"n": n, "speed": float(key), "errors": errors, "cannot": cannot, "need": need, "too_fine": too_fine}


def wall_estimate(model: dict, velocity: float, n: int) -> float | None:
    """Wall time (s) of a run at n per diameter, from the ladder's measured times at the nearest speed: the
    nearest level's, scaled as n^3 ((r, z): particles ~ n^2, steps ~ n), on that level's threads
    (:func:`wall_threads`)."""
    _, sp = _speed_entry(model, velocity)
    if not sp["resolutions"] or all(w is None for w in sp["wall_s"]):
        return None
    k = _nearest(sp, n)
    return sp["wall_s"][k] * (n / sp["resolutions"][k]) ** 3


def _nearest(sp: dict, n: int) -> int:
    """The level nearest n (in log) whose run finished (a partial one has no wall time)."""
    done = [i for i, w in enumerate(sp["wall_s"]) if w is not None] or list(range(len(sp["resolutions"])))
    return min(done, key=lambda i: abs(math.log(sp["resolutions"][i] / n)))


def wall_threads(model: dict, velocity: float, n: int) -> int:
    """The numba threads of the ladder's level that :func:`wall_estimate` scales from (a summary that does not
    record them ran on one)."""
    _, sp = _speed_entry(model, velocity)
    return int((sp.get("threads") or [1] * len(sp["resolutions"]))[_nearest(sp, n)]) if sp["resolutions"] else 1


def estimates(model: dict, velocity: float, n: int) -> dict:
    """Every measure's error bar at (velocity, n), for ``summary.json``: {measure: {"relative": the error bar
    (a fraction of the extrapolated value; None: no model), "absolute": the same in the measure's units,
    "modelled": the estimated error before the factor of safety,
    "converged", "order", "order_observed", "safety_factor", "how"}}.  A measure the ladder does not converge
    still gets its (large, first-order) bar, flagged: it says how far the answer may be, not that it is known."""
    key, sp = _speed_entry(model, velocity)
    out = {}
    for m, e in sp["measures"].items():
        conv = bool(e.get("converged"))
        how = (f"error model at {key} m/s, ladder {e['levels']}/D, Richardson with "
               + (f"the observed order {e['order']:.2f}" if e.get("order_observed") else "an assumed first order")
               + f" and the GCI's factor {safety_factor(e):g} (sphv/data/error_model.json, fitted {model['generated']})")
        if not conv:
            how = "NOT CONVERGED by the ladder (GCI above " + f"{CONVERGED:.0%} of its value): " + how
        bar = error_bar(e, n)
        # the bar in the measure's own units: the relative one is of the extrapolated value (a fraction that
        # is 0 at this resolution still has a bar)
        out[m] = {"relative": bar, "absolute": None if bar is None or e.get("value") is None else bar * abs(e["value"]),
                  "modelled": predicted_error(e, n), "converged": conv,
                  "order": e.get("order"), "order_observed": e.get("order_observed"),
                  "safety_factor": safety_factor(e), "how": how}
    return out


def error_bars(summary: dict, model: dict | None = None, *, default_scene: bool, tolerance=None) -> dict:
    """What ``summary.json`` records of a run's error bars (``error_estimates``): for an (r, z) run the model's
    estimate of each measure's relative error at the run's resolution, and how it was obtained; for any other
    geometry, that there is none (the ladder is of the (r, z) scene)."""
    if summary.get("geometry") != GEOMETRY:
        return {"available": False, "why": f"the error model is of the (r, z) scene; a {summary.get('geometry')} run "
                                           "has no convergence ladder (sphv run --converge gives its own)"}
    model = model or load()
    return {"available": True, "tolerance": tolerance, "default_scene": bool(default_scene),
            "model_stamp": model["stamp"], "model_fitted": model["generated"],
            "measures": estimates(model, float(summary["velocity_m_s"]), int(summary["particles_per_diameter"]))}


def partial_row(checkpoint: Path) -> dict | None:
    """A ladder point that has not finished (its checkpoint, no summary): the fixed-moment measures its history
    has already passed (:data:`sphv.impact.FIXED_MOMENT`), marked ``partial``; None where it has passed none."""
    from .impact import fixed_moments, impact_time_scale
    from .output import load_checkpoint
    from .scene import scene_from_dict
    _, meta = load_checkpoint(checkpoint)
    sd = meta["scene"]
    sc = scene_from_dict(sd, sd.get("source", str(checkpoint)), sd.get("base_dir"))
    tau, t_c = impact_time_scale(sc)
    h = meta["history"]
    vals = fixed_moments(h, tau, t_c)
    if all(v is None for v in vals.values()):
        return None
    return {"velocity_m_s": float(sc.drop.velocity), "particles_per_diameter": int(sc.drop.particles_per_diameter),
            "geometry": sc.geometry, "tau_s": tau, "partial": True, "reached_s": h[-1]["t"] if h else 0.0,
            "wall_s": None, **vals}


def with_history(row: dict, folder: Path) -> dict:
    """A ladder point's summary with the fixed-moment measures (:data:`sphv.impact.FIXED_MOMENT`) that a summary
    older than them lacks, read from its run's history as the run itself reads them."""
    from .impact import FIXED_MOMENT, fixed_moments
    hist = folder / "history.json"
    missing = [k for k in FIXED_MOMENT if k not in row]
    if not missing or not hist.exists():
        return row
    h = json.loads(hist.read_text())
    tau = float(row["tau_s"])
    # the contact time (gap / V) is not in the summary: the one that reproduces its fraction at D0/V
    t_c = 0.0
    again = fixed_moments(h, tau, t_c, ["crystallized_fraction_at_tau"])["crystallized_fraction_at_tau"]
    if row.get("crystallized_fraction_at_tau") is not None and again != row["crystallized_fraction_at_tau"]:
        raise ValueError(f"{folder}: its history does not give its summary's fraction at D0/V (a gap before contact?)")
    return dict(row, **fixed_moments(h, tau, t_c, missing))


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if len(argv) != 2 or argv[0] != "fit":
        print("usage: python -m sphv.accuracy fit SWEEP_OUT_FOLDER", file=sys.stderr)
        return 2
    folder = Path(argv[1])
    files = sorted(folder.glob("points/*/summary.json"))
    running = sorted(c for c in folder.glob("points/*/checkpoint.npz") if not (c.parent / "summary.json").exists())
    if not files:
        print(f"sphv.accuracy: no points/*/summary.json under {folder}: run sphv sweep {SWEEP_FILE} first",
              file=sys.stderr)
        return 2
    rows, stale = [], []
    for f in files:
        r = with_history(json.loads(f.read_text()), f.parent)
        if r.get("geometry") != GEOMETRY:
            continue
        if is_default_point(f.parent.name, r):
            rows.append(r)
        else:
            stale.append(f.parent.name)
    for ck in running:    # a point still running (or stopped): the fixed-moment measures it has passed
        r = partial_row(ck)
        if r is None or r["geometry"] != GEOMETRY:
            continue
        if is_default_point(ck.parent.name, r):
            rows.append(r)
            print(f"{ck.parent.name} ({r['particles_per_diameter']}/D, {r['velocity_m_s']:g} m/s) has not finished "
                  f"(t = {r['reached_s'] * 1e9:.1f} ns): its fixed-moment measures only")
        else:
            stale.append(ck.parent.name)
    if stale:       # a point of an older default scene (its folder is the hash of the scene it ran)
        print(f"left out {len(stale)} point(s) that are not today's default scene: {', '.join(stale)}")
    model = fit(rows)
    MODEL_PATH.parent.mkdir(parents=True, exist_ok=True)
    MODEL_PATH.write_text(json.dumps(model, indent=1, default=float))
    print(f"wrote {MODEL_PATH} from {len(rows)} runs (stamp {model['stamp']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
