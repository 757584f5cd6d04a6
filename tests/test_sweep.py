"""`sphv sweep`: points, hashes, resume and failure handling on a real Dask LocalCluster; the
Richardson extrapolation of the study against exact power laws; and (slow) the same sweep against a
scheduler and a worker started as separate processes."""
import json
import math
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from sphv.scene import load_scene
from sphv.sweep import expand, extrapolate, observed_order, point_hash, SweepSpec

ROOT = Path(__file__).resolve().parents[1]
MAT = ROOT / "materials" / "36NHTU.yaml"

# four tiny (r, z) points (8 per diameter, 6 ns of impact, 122 particles, ~1 s each); the fourth is
# made to fail the honest way: first-order Euler at CFL 1 without artificial viscosity blows up
# (a time-step collapse within ~80 steps, reported with step, time and particle)
TINY = f"""name: tiny
material: {MAT}
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 8
  stop.max_time: 6 ns
  thermal_stage.max_time: 100 ns
  output.checkpoint_every: 1000
  output.frame_every: 10 ns
points:
  - {{drop.velocity: 100 m/s}}
  - {{drop.velocity: 150 m/s}}
  - {{drop.velocity: 200 m/s}}
  - {{drop.velocity: 150 m/s, geometry: 2d, stop.max_time: 300 ns, physics.integrator: euler,
      physics.mechanics: {{eos: mie-gruneisen, cfl: 1.0, accel_factor: 0, alpha: 0.0, beta: 0.0}}}}
workers: 2
"""


def _sphv(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "sphv.cli", *args], capture_output=True, text=True, cwd=cwd)


# ----------------------------------------------------------------------------------------------------
# Richardson extrapolation: exact on a one-term power law, for any refinement ratios
@settings(max_examples=60, deadline=None)
@given(p=st.floats(0.6, 3.5), f_inf=st.floats(-5, 5), c=st.floats(0.1, 50) | st.floats(-50, -0.1),
       n1=st.integers(8, 40), r1=st.floats(1.2, 2.5), r2=st.floats(1.2, 2.5))
def test_richardson_exact_on_power_law(p, f_inf, c, n1, r1, r2):
    """f(n) = f_inf + c n^-p at n1 < n2 < n3: the observed order is p and the extrapolated value
    f_inf, to round-off (the fixed point of Celik et al. 2008 is exact for one power)."""
    ns = [n1, n1 * r1, n1 * r1 * r2]
    fs = [f_inf + c * n ** -p for n in ns]
    po, s = observed_order(ns, fs)
    assert s > 0 and po == pytest.approx(p, rel=1e-7)
    ex = extrapolate(ns, fs)
    assert ex["order_observed"] and ex["order"] == pytest.approx(p, rel=1e-7)
    scale = abs(c) * ns[-1] ** -p
    assert abs(ex["value"] - f_inf) <= 1e-6 * scale + 1e-12 * (abs(f_inf) + abs(c))
    # the error bar is 1.25 times the fine level's distance to the limit (Roache's three-level GCI)
    assert ex["error"] == pytest.approx(1.25 * abs(fs[-1] - f_inf), rel=1e-6)


def test_richardson_falls_back_to_first_order():
    """Oscillating or out-of-range convergence gives no observed order: the assumed first order with
    the two-level safety factor 3; two levels alone likewise; one level gives no error bar."""
    ex = extrapolate([16, 24, 32], [1.0, 1.2, 1.1])           # oscillating
    assert not ex["order_observed"] and ex["order"] == 1.0
    assert ex["value"] == pytest.approx(1.1 + (1.1 - 1.2) / (32 / 24 - 1))
    assert ex["error"] == pytest.approx(3 * abs((1.1 - 1.2) / (32 / 24 - 1)))
    assert extrapolate([16, 32], [1.0, 1.5])["value"] == pytest.approx(2.0)
    assert extrapolate([16], [1.0])["error"] is None
    assert extrapolate([16, 24, 32], [1.0, None, 1.5])["levels"] == 2


# ----------------------------------------------------------------------------------------------------
# the local cluster's size against the cores
@given(workers=st.integers(1, 8), threads=st.integers(1, 8), cores=st.integers(1, 16))
def test_oversubscription_is_warned_with_a_remedy_that_fits(workers, threads, cores):
    """More numba threads than cores across a local cluster's workers gets a warning, and the two
    remedies it names each fit the cores; a fitting request gets none."""
    import re

    from sphv.sweep import oversubscribed
    msg = oversubscribed(workers, threads, cores)
    if workers * threads <= cores:
        assert msg is None
        return
    assert msg.startswith("warning:") and f"{workers * threads} threads on {cores} core" in msg
    t_fix = int(re.search(r"--threads (\d+)", msg).group(1))
    w_fix = int(re.search(r"--workers (\d+)", msg).group(1))
    assert workers * t_fix <= cores or t_fix == 1
    assert w_fix * threads <= cores or w_fix == 1


def test_the_default_local_cluster_fits_the_cores():
    """Left to itself, local_size picks workers whose threads fit the cores (so no warning)."""
    from sphv.sweep import local_size, oversubscribed
    for threads in (1, 2, 4):
        w = local_size(64, threads, None)
        assert w >= 1 and (oversubscribed(w, threads) is None or w == 1)


# ----------------------------------------------------------------------------------------------------
# points and hashes
def test_expand_crosses_points_with_the_product():
    spec = SweepSpec(vary={"drop.velocity": [100, 200], "drop.particles_per_diameter": [8, 10]},
                     points=[{"geometry": "2d"}, {"geometry": "axisymmetric"}])
    pts = expand(spec)
    assert len(pts) == 8 and len({json.dumps(p, sort_keys=True) for p in pts}) == 8
    assert expand(SweepSpec()) == [{}]


def test_point_hash_is_content_not_path(tmp_path):
    """The same scene written two ways hashes the same; any value, or a material property, changes it."""
    a = load_scene(None, material=MAT, overrides={"drop.velocity": "150 m/s", "geometry": "2d"})
    copy = tmp_path / "steel.yaml"
    shutil.copy(MAT, copy)
    b = load_scene(None, material=copy, overrides={"drop.velocity": "0.15 km/s", "geometry": "2d"})
    assert point_hash(a) == point_hash(b)
    c = load_scene(None, material=MAT, overrides={"drop.velocity": "150.001 m/s", "geometry": "2d"})
    assert point_hash(c) != point_hash(a)
    copy.write_text(MAT.read_text().replace("density: 7.87 g/cm^3", "density: 7.88 g/cm^3"))
    d = load_scene(None, material=copy, overrides={"drop.velocity": "150 m/s", "geometry": "2d"})
    assert point_hash(d) != point_hash(a)


@pytest.mark.parametrize("text, key", [
    ("vary:\n  drop.velocit: [100 m/s]\n", "vary.drop.velocit"),
    ("vary:\n  drop.velocity: [100 m/s, -5 m/s]\n", "vary.drop.velocity"),
    ("points:\n  - {drop.particles_per_diameter: 7}\n", "points[0].drop.particles_per_diameter"),
    ("vary:\n  drop.velocity: []\n", "vary.drop.velocity"),
    ("varry:\n  drop.velocity: [100 m/s]\n", "varry"),
    ("workers: 0\n", "workers"),
    ("vary:\n  drop.velocity: [100 m/s, 100 m/s]\n", "points"),
])
def test_bad_sweep_input(tmp_path, text, key):
    """Bad input in a sweep file: one line naming the file and the key, exit code 2, no traceback,
    before anything runs."""
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    r = _sphv("sweep", str(f), "--out", str(tmp_path / "o"))
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and str(f) in r.stderr and f"'{key}'" in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o" / "points").exists()


# ----------------------------------------------------------------------------------------------------
# a real sweep on a LocalCluster of two workers
def _status(out):
    return {r["velocity_m_s"] if r["geometry"] == "axisymmetric" else "blow-up": r["status"]
            for r in json.loads((out / "sweep.json").read_text())}


def test_sweep_resumes_and_retries_only_the_failed_point(tmp_path):
    f = tmp_path / "tiny.yaml"
    f.write_text(TINY)
    out = tmp_path / "out"
    r = _sphv("sweep", str(f), "--out", str(out))
    assert r.returncode == 1, r.stderr                        # one point failed: the sweep says so
    assert _status(out) == {100.0: "done", 150.0: "done", 200.0: "done", "blow-up": "failed"}
    run1 = json.loads((out / "sweep_run.json").read_text())
    assert run1["run"] == 4 and run1["done"] == 3 and run1["failed"] == 1 and run1["workers"] == 2
    rows = json.loads((out / "sweep.json").read_text())
    bad = next(r for r in rows if r["status"] == "failed")
    assert "step" in bad["error"] and "particle" in bad["error"]      # the blow-up's own report
    assert (Path(bad["folder"]) / "error.json").is_file()
    good = [Path(r["folder"]) / "summary.json" for r in rows if r["status"] == "done"]
    stamps = [p.stat().st_mtime_ns for p in good]
    # the points' folders are named by their hashes, and the table has every point's figures
    assert all(Path(r["folder"]).name == r["hash"] for r in rows)
    assert all(r["crystallized_fraction"] is not None and r["splash_K"] > 0 for r in rows if r["status"] == "done")
    csv = (out / "sweep.csv").read_text().splitlines()
    assert len(csv) == 5 and "crystallized_fraction" in csv[0]
    # the resume with --retry-failed reruns that point only (it fails again: the blow-up is real)
    r = _sphv("sweep", str(f), "--out", str(out), "--retry-failed")
    run2 = json.loads((out / "sweep_run.json").read_text())
    assert r.returncode == 1 and run2["run"] == 1 and run2["failed"] == 1, r.stdout
    # a second sweep recomputes nothing (the failure stays reported, not retried)
    r = _sphv("sweep", str(f), "--out", str(out))
    run3 = json.loads((out / "sweep_run.json").read_text())
    assert run3["run"] == 0 and r.returncode == 1 and "failed" in r.stdout
    assert [p.stat().st_mtime_ns for p in good] == stamps
    # a point run on a worker is the scene run here, to the last bit (the hash carries the whole scene)
    from sphv.impact import run_scene
    from sphv.scene import load_scene as ls
    row = next(r for r in rows if r["status"] == "done" and r["velocity_m_s"] == 150.0)
    sc = ls(None, material=MAT, overrides={"geometry": "axisymmetric", "drop.particles_per_diameter": 8,
                                           "stop.max_time": "6 ns", "thermal_stage.max_time": "100 ns",
                                           "output.checkpoint_every": 1000, "output.frame_every": "10 ns",
                                           "drop.velocity": "150 m/s"})
    assert point_hash(sc) == row["hash"]
    here = run_scene(sc, tmp_path / "here", quiet=True, echo=lambda t: None)
    there = json.loads((Path(row["folder"]) / "summary.json").read_text())
    for k in ("crystallized_fraction", "spread_factor_max", "energy_error_max", "impact_steps", "impact_time_s"):
        assert here[k] == there[k], k
    # a changed point is new work; the others stay done
    f.write_text(TINY.replace("{drop.velocity: 200 m/s}", "{drop.velocity: 250 m/s}"))
    r = _sphv("sweep", str(f), "--out", str(out), "--dry-run")
    assert r.returncode == 0 and r.stdout.count("pending") == 1 and r.stdout.count("done") >= 2
    # another sweep sharing the store runs only what it does not have (0.15 km/s is the 150 m/s point)
    g = tmp_path / "other.yaml"
    base = TINY[TINY.index("base:"):TINY.index("points:")]
    g.write_text(f"name: other\nmaterial: {MAT}\nstore: {out / 'points'}\nworkers: 1\n{base}"
                 "vary:\n  drop.velocity: [0.15 km/s, 120 m/s]\n")
    r = _sphv("sweep", str(g), "--out", str(tmp_path / "other"), "--quiet")
    run4 = json.loads((tmp_path / "other" / "sweep_run.json").read_text())
    assert r.returncode == 0 and run4["total"] == 2 and run4["run"] == 1, r.stdout + r.stderr


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
def test_sweep_on_a_separately_started_scheduler(tmp_path):
    """The journal's cluster recipe: `dask scheduler` and `dask worker` as separate processes, then
    `sphv sweep FILE --scheduler tcp://HOST:PORT`; the three good points run there."""
    dask = shutil.which("dask")
    assert dask, "the dask command line (dask[distributed]) is a test dependency"
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    sched = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    worker = None
    try:
        time.sleep(3)
        worker = subprocess.Popen([dask, "worker", addr, "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=ROOT)
        time.sleep(5)
        f = tmp_path / "tiny.yaml"
        f.write_text(TINY)
        out = tmp_path / "out"
        r = _sphv("sweep", str(f), "--out", str(out), "--scheduler", addr)
        assert r.returncode == 1, r.stderr
        assert "scheduler " + addr in r.stdout
        assert _status(out) == {100.0: "done", 150.0: "done", 200.0: "done", "blow-up": "failed"}
    finally:
        for proc in (worker, sched):
            if proc is not None:
                proc.terminate()
                try:
                    proc.wait(20)
                except subprocess.TimeoutExpired:
                    proc.kill()


def test_an_interrupted_point_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    """A point cut off mid-impact (a stopped sweep, a killed worker) keeps its checkpoint and no
    error.json; running the point again resumes there, and its summary is the uninterrupted run's."""
    from sphv.impact import Interrupted, run_scene
    from sphv.scene import scene_to_dict
    from sphv.sweep import run_point
    sc = load_scene(None, material=MAT, overrides={"geometry": "axisymmetric", "drop.particles_per_diameter": 8,
                                                    "stop.max_time": "6 ns", "thermal_stage.max_time": "100 ns",
                                                    "output.checkpoint_every": 25, "output.frame_every": "2 ns"})
    full = run_scene(sc, tmp_path / "full", quiet=True, echo=lambda t: None)
    with pytest.raises(Interrupted):
        run_scene(sc, tmp_path / "cut", quiet=True, echo=lambda t: None, interrupt_at=("impact", 50))
    assert (tmp_path / "cut" / "checkpoint.npz").is_file() and not (tmp_path / "cut" / "error.json").exists()
    import sphv.impact
    calls, real = [], sphv.impact.resume
    monkeypatch.setattr(sphv.impact, "resume", lambda ck, **kw: calls.append(ck) or real(ck, **kw))
    res = run_point(scene_to_dict(sc), str(tmp_path / "cut"), point_hash(sc), 1)
    assert res["status"] == "done", res
    assert len(calls) == 1                              # it resumed (it did not start again)
    for k in ("crystallized_fraction", "spread_factor_max", "energy_error_max", "impact_steps", "frames"):
        assert res["summary"][k] == full[k], k
    assert json.loads((tmp_path / "cut" / "summary.json").read_text())["point_hash"] == point_hash(sc)
