"""`sphv run`: a smoke run of the default scene at a tiny resolution, restart equivalence, output
read back with VTK's own readers, bad input and a blow-up."""
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from sphv.impact import Interrupted, resume, run_scene
from sphv.output import load_checkpoint
from sphv.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
MAT = str(ROOT / "materials" / "36NHTU.yaml")


def _sphv(*args, cwd=None, env=None):
    full = None if env is None else {**os.environ, **env}
    return subprocess.run([sys.executable, "-m", "sphv.cli", *args], capture_output=True, text=True, cwd=cwd,
                          env=full)


def _tiny(**over):
    o = {"drop.particles_per_diameter": 8, "geometry": "2d", "stop.max_time": "6 ns",
         "thermal_stage.max_time": "200 ns", "output.checkpoint_every": 25, "output.frame_every": "2 ns"}
    o.update(over)
    return load_scene(None, material=MAT, overrides=o)


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    """The README's main command, on the default (quarter 3D) scene at 8 particles per diameter."""
    out = tmp_path_factory.mktemp("smoke")
    r = _sphv("run", MAT, "--resolution", "8", "--quiet", "--out", str(out), cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return out, r


def test_smoke_outputs(smoke):
    out, r = smoke
    s = json.loads((out / "summary.json").read_text())
    from sphv.impact import SUMMARY_FIELDS
    assert set(s) <= set(SUMMARY_FIELDS), set(s) - set(SUMMARY_FIELDS)     # the docs' outputs page names each
    assert "crystal" in r.stdout and "detached" in r.stdout          # the printed table
    for f in ("particles.pvd", "checkpoint.npz", "cross_section.png", "energy.png", "spread.png", "history.json",
              "scene.json"):
        assert (out / f).is_file(), f
    assert s["impact_stop"] in ("max_speed", "max_time")
    # the thermal stage conducts: the splat (3 um thick on 300 K iron) freezes well within its 3 us
    assert s["thermal_stop"] == "crystallized" and s["crystallized_fraction"] > s["crystallized_fraction_end_of_impact"]
    assert 0 <= s["crystallized_fraction"] <= 1 and 0 <= s["detached_fraction"] <= 1
    assert abs(s["crystallized_fraction"] + s["melt_on_substrate_fraction"] + s["detached_fraction"] - 1) < 1e-12
    assert s["spread_factor_max"] > 1.0
    assert s["energy_error_max"] <= 0.04                 # the seed's criterion
    assert s["impact_time_s"] > 0 and s["frames"] >= 3
    # the default scene has surface tension; its booked surface energy lies above the least a drop can reach
    assert s["surface_energy_floor_share"] < 0 and s["surface_energy_above_floor"]
    assert s["energy_budget_share"]["surface_J"] >= s["surface_energy_floor_share"]


def test_surface_energy_floor_is_the_drops_whole_free_area():
    """-sigma A0: a sphere's pi D^2 (its volume pi D^3 / 6) and a circle's pi D per unit depth (pi D^2 / 4),
    and a part of the drop (a quarter scene's) has that part's area."""
    from sphv.impact import surface_energy_floor
    D, sig = 8e-6, 1.8
    assert surface_energy_floor(sig, D, np.pi * D ** 3 / 6, 3) == pytest.approx(-sig * np.pi * D ** 2, rel=1e-14)
    assert surface_energy_floor(sig, D, np.pi * D ** 2 / 4, 2) == pytest.approx(-sig * np.pi * D, rel=1e-14)
    assert surface_energy_floor(sig, D, np.pi * D ** 3 / 24, 3) == pytest.approx(-sig * np.pi * D ** 2 / 4, rel=1e-14)


def test_frames_read_with_vtk(smoke):
    """ParaView's readers: the PVD collection lists the frames; each VTU has the particle fields."""
    vtk = pytest.importorskip("vtk")
    out, _ = smoke
    root = ET.parse(out / "particles.pvd").getroot()
    sets = root.findall("./Collection/DataSet")
    times = [float(d.get("timestep")) for d in sets]
    assert len(sets) >= 3 and times == sorted(times)
    # (VTK's PyPI wheel has no PVD reader, ParaView's vtkPVDReader; the collection is plain XML, read above)
    n = None
    for d in sets:
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(str(out / d.get("file")))
        r.Update()
        g = r.GetOutput()
        pd = g.GetPointData()
        names = {pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())}
        from sphv.output import FRAME_FIELDS
        assert names <= set(FRAME_FIELDS), names - set(FRAME_FIELDS)     # the docs' outputs page names each
        assert {"temperature", "phase", "liquid_fraction", "velocity", "pressure", "von_mises", "plastic_strain",
                "material"} <= names
        n = n or g.GetNumberOfPoints()
        assert g.GetNumberOfPoints() == n > 0
        assert pd.GetArray("velocity").GetNumberOfComponents() == 3
        T = np.array([pd.GetArray("temperature").GetValue(i) for i in range(n)])
        assert 250 < T.min() and T.max() < 2000


@pytest.mark.parametrize("stage,step,physics", [
    ("impact", 50, {}), ("thermal", 3, {}),
    # the plug-ins that act after a step (shifting reads the last build's neighbour lists) resume exactly too,
    # with Euler as well (no evaluation inside its step: the lists must come from the restart's rebuild)
    ("impact", 50, {"physics.dissipation": "riemann", "physics.regularisation": "shifting"}),
    ("impact", 50, {"physics.dissipation": "riemann", "physics.regularisation": "shifting",
                    "physics.integrator": "euler"}),
    # the half-pair sweep's summation order comes from its slabs, made once per neighbour build from the
    # build's positions, which the restart rebuilds at
    ("impact", 50, {"physics.mechanics.pair_loop": "half"}),
    # a thermal-only substrate below an absorbing interface: its mask and dormant rows come from the restart's
    # fields at its rebuild, the radiated energy from the saved budget
    ("impact", 50, {"substrate.mechanical_depth": "2 um", "substrate.mechanical_interface": "absorbing",
                    "physics.surface_tension": None})])
def test_restart_matches_uninterrupted(tmp_path, stage, step, physics):
    sc = _tiny(**physics)
    full = run_scene(sc, tmp_path / "full", quiet=True)
    with pytest.raises(Interrupted):
        run_scene(sc, tmp_path / "cut", quiet=True, interrupt_at=(stage, step))
    st, meta = load_checkpoint(tmp_path / "cut" / "checkpoint.npz")
    assert meta["stage"] == stage and st["stats"]["steps"] == step
    resumed = resume(tmp_path / "cut" / "checkpoint.npz", quiet=True)
    a, _ = load_checkpoint(tmp_path / "full" / "checkpoint.npz")
    b, _ = load_checkpoint(tmp_path / "cut" / "checkpoint.npz")
    assert a["stats"]["steps"] == b["stats"]["steps"] and a["stats"]["t"] == b["stats"]["t"]
    for k in ("x", "v", "e", "rho", "S", "T", "f", "eps_p"):
        assert np.array_equal(a["fields"][k], b["fields"][k]), k
    for k in ("crystallized_fraction", "detached_fraction", "spread_factor_max", "energy_error_max", "impact_steps",
              "frames"):
        assert full[k] == resumed[k], k


def _write(tmp_path, text):
    f = tmp_path / "scene.yaml"
    f.write_text(text)
    return str(f)


@pytest.mark.parametrize("text,key", [
    ("physics:\n  kernel: cubik\n", "physics.kernel"),
    ("physics:\n  mechanics: {eos: ideal-gas}\n", "physics.mechanics.eos"),
    ("drop:\n  gap: -1 um\n", "drop.gap"),
    ("drop:\n  particles_per_diameter: 6\n", "drop.particles_per_diameter"),
    ("drop:\n  temperature: -5 K\n", "drop.temperature"),
    ("substrate:\n  temperature: 2500 K\n", "substrate.temperature"),
    ("drop:\n  velocity: 150\n", "drop.velocity"),
    ("stop:\n  max_speed: 50 K\n", "stop.max_speed"),
    ("drop:\n  colour: red\n", "drop.colour"),
    # plug-in options are checked against their declared ranges, types and choices
    ("physics:\n  mechanics: {alpha: -1}\n", "physics.mechanics.alpha"),
    ("physics:\n  mechanics: {beta: -0.5}\n", "physics.mechanics.beta"),           # a negative viscosity
    ("physics:\n  mechanics: {cfl: 1.5}\n", "physics.mechanics.cfl"),             # above the stable limit 1
    ("physics:\n  thermal_options: {dt_factor: 2.0}\n", "physics.thermal_options.dt_factor"),  # Gershgorin
    ("physics:\n  mechanics: {cfl: fast}\n", "physics.mechanics.cfl"),            # a string for a number
    ("physics:\n  mechanics: {xsph: .nan}\n", "physics.mechanics.xsph"),          # not finite
    ("physics:\n  mechanics: {balsara: 1}\n", "physics.mechanics.balsara"),       # a number for a bool
    ("physics:\n  mechanics: {density: summed}\n", "physics.mechanics.density"),  # an unknown choice
    ("physics:\n  thermal: seed\n  thermal_options: {gradient: central}\n", "physics.thermal_options.gradient"),
    ("physics:\n  mechanics: {alfa: 1.0}\n", "physics.mechanics.alfa"),           # an unknown option
    # a scene that cannot fit in memory is refused before any particle is generated
    ("drop:\n  particles_per_diameter: 100000\n", "drop.particles_per_diameter"),
])
def test_bad_scene_input(tmp_path, text, key):
    f = _write(tmp_path, text)
    r = _sphv("run", MAT, "--scene", f, "--out", str(tmp_path / "o"), "--quiet", cwd=ROOT)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert f in r.stderr and key in r.stderr


def _one_line_error(r, *words):
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr + r.stdout and len(r.stderr.strip().splitlines()) == 1, r.stderr
    for w in words:
        assert w in r.stderr, (w, r.stderr)


def test_memory_refusal(tmp_path):
    """particles_per_diameter 100000 (an 11 EiB scene): `sphv explain` and `sphv run --explain` refuse it
    with the particle count, the memory needed and the machine's, before building anything."""
    f = _write(tmp_path, "drop:\n  particles_per_diameter: 100000\n")
    for args in (("explain", f), ("run", "--scene", f, "--explain"), ("run", MAT, "--resolution", "8,100000",
                                                                        "--explain")):
        r = _sphv(*args, cwd=ROOT)
        _one_line_error(r, "drop.particles_per_diameter", "particles", "memory", "this machine has", "EiB")
    assert f in _sphv("explain", f, cwd=ROOT).stderr


def test_memory_limit_override(tmp_path):
    """SPHV_MEMORY_LIMIT (bytes) stands for the machine's memory: 1 MB refuses the preview scene, which
    `--explain` otherwise shows with its memory estimate."""
    r = _sphv("run", MAT, "--explain", "--out", str(tmp_path / "o"), cwd=ROOT, env={"SPHV_MEMORY_LIMIT": "1e6"})
    _one_line_error(r, "drop.particles_per_diameter", "set by SPHV_MEMORY_LIMIT", "5 4")
    r = _sphv("run", MAT, "--out", str(tmp_path / "o"), "--quiet", cwd=ROOT, env={"SPHV_MEMORY_LIMIT": "1MiB"})
    _one_line_error(r, "drop.particles_per_diameter")
    assert not (tmp_path / "o").exists()
    r = _sphv("run", MAT, "--explain", cwd=ROOT, env={"SPHV_MEMORY_LIMIT": "64GiB"})
    assert r.returncode == 0 and "memory: ~" in r.stdout and "64 GiB" in r.stdout, r.stderr
    r = _sphv("run", MAT, "--explain", cwd=ROOT, env={"SPHV_MEMORY_LIMIT": "lots"})
    _one_line_error(r, "SPHV_MEMORY_LIMIT")


def test_binary_scene_and_material_files(tmp_path):
    """Binary (non-UTF-8) scene and material files: one line naming the file, exit code 2."""
    blob = bytes(range(256)) * 4
    scene = tmp_path / "scene.yaml"
    scene.write_bytes(blob)
    mat = tmp_path / "mat.yaml"
    mat.write_bytes(blob)
    for args, named in ((("explain", str(scene)), scene), (("run", "--scene", str(scene), "--explain"), scene),
                        (("run", str(scene), "--explain"), scene), (("run", str(mat), "--explain"), mat)):
        _one_line_error(_sphv(*args, cwd=ROOT), str(named), "UTF-8")
    ref = _write(tmp_path, f"drop:\n  material: {mat}\n")          # a scene naming the binary material
    _one_line_error(_sphv("run", "--scene", ref, "--explain", cwd=ROOT), str(mat), "UTF-8")


def test_blow_up_keeps_checkpoint_and_frames(tmp_path):
    """An unstable time step blows up: the message names step, time and particle, exit code 3, and the
    last good checkpoint and the frames written so far stay readable.  (CFL 1, the largest admitted,
    with the first-order Euler scheme and no artificial viscosity: beyond that scheme's stable limit,
    which is below 1; a CFL above 1 is refused as bad input.)"""
    f = _write(tmp_path, "physics:\n  integrator: euler\n"
               "  mechanics: {eos: mie-gruneisen, cfl: 1.0, accel_factor: 0, alpha: 0.0, beta: 0.0}\n"
               "geometry: 2d\ndrop:\n  particles_per_diameter: 8\noutput:\n  checkpoint_every: 5\n"
               "  frame_every: 0.2 ns\n")
    r = _sphv("run", MAT, "--scene", f, "--out", str(tmp_path / "o"), "--quiet", cwd=ROOT)
    assert r.returncode == 3, r.stderr
    assert "step" in r.stderr and "particle" in r.stderr and "t = " in r.stderr and "Traceback" not in r.stderr
    st, meta = load_checkpoint(tmp_path / "o" / "checkpoint.npz")
    assert all(np.isfinite(v).all() for v in st["fields"].values() if v.dtype.kind == "f")
    assert (tmp_path / "o" / "particles.pvd").is_file() and len(meta["frames"]) >= 1


def test_explain_scene(tmp_path):
    """`sphv explain SCENE.yaml` and `sphv run --explain` print the resolved scene with units and the
    estimates, and run nothing."""
    f = _write(tmp_path, "name: demo\ndrop:\n  velocity: 200 m/s\n  particles_per_diameter: 10\ngeometry: full\n")
    r = _sphv("explain", f, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert "velocity = 200 m/s" in r.stdout and "particles" in r.stdout and "time step" in r.stdout
    r = _sphv("run", MAT, "--velocity", "100,200", "--explain", "--out", str(tmp_path / "o"), cwd=ROOT)
    assert r.returncode == 0 and r.stdout.count("scene drop-impact") == 2
    assert not (tmp_path / "o").exists()


def test_restart_between_stages(tmp_path, monkeypatch):
    """A run that dies right after the impact stage resumes from the stage-switch checkpoint with a
    fresh thermal stage and ends as the uninterrupted run does."""
    from sphv.impact import ImpactRun
    sc = _tiny()
    full = run_scene(sc, tmp_path / "full", quiet=True)

    class Died(Exception):
        pass

    def die(self, *a, **k):
        raise Died()
    with monkeypatch.context() as mp:
        mp.setattr(ImpactRun, "_thermal", die)
        with pytest.raises(Died):
            run_scene(sc, tmp_path / "cut", quiet=True)
    _, meta = load_checkpoint(tmp_path / "cut" / "checkpoint.npz")
    assert meta["stage"] == "thermal-start"
    resumed = resume(tmp_path / "cut" / "checkpoint.npz", quiet=True)
    a, _ = load_checkpoint(tmp_path / "full" / "checkpoint.npz")
    b, _ = load_checkpoint(tmp_path / "cut" / "checkpoint.npz")
    for k in a["fields"]:
        assert np.array_equal(a["fields"][k], b["fields"][k]), k
    assert full["crystallized_fraction"] == resumed["crystallized_fraction"] and full["frames"] == resumed["frames"]


@pytest.mark.parametrize("speed", [40.0, 150.0])
def test_impact_stage_ends_only_after_the_impact(tmp_path, speed):
    """The impact stage stops on speed only once every attached particle is slower than the stop speed,
    which is at most half the impact speed (sphv.impact.impact_stop_speed), so the kinetic energy left
    is at most a quarter of the impact energy, at any speed.  (With the seed's absolute 50 m/s alone,
    a 50 m/s drop at 8/D ended its impact after 30 steps, 1.6 ns, with 99 % of its kinetic energy.)"""
    sc = _tiny(**{"geometry": "axisymmetric", "drop.velocity": f"{speed} m/s", "stop.max_time": "400 ns",
                  "thermal_stage.enabled": False, "output.frame_every": "100 ns"})
    s = run_scene(sc, tmp_path, quiet=True)
    assert s["impact_stop"] == "max_speed"
    hist = [h for h in json.loads((tmp_path / "history.json").read_text()) if h.get("stage") == "impact"]
    assert hist[-1]["ke_over_ke0"] <= 0.25
    assert hist[-1]["max_speed_attached"] < 0.5 * speed


def test_budget_maps_and_time_series(tmp_path):
    """The per-particle maps of where the impact energy went add up to the budget's entries, particle
    sums against the running totals (the same increments summed in another order: round-off), and the
    history's budget series ends at the summary's budget.  A map that missed a particle, or booked a
    step twice, would be off by a whole step's share."""
    sc = _tiny(**{"thermal_stage.enabled": False})
    summ = run_scene(sc, tmp_path, quiet=True)
    state, meta = load_checkpoint(tmp_path / "checkpoint.npz")
    f = state["fields"]
    nr = len(f["x"])                     # the checkpoint keeps the real particles only
    budget, ke0 = summ["energy_budget_J"], summ["impact_energy_J"]
    heat = float(np.sum(f["m"][:nr] * f["q_diss"][:nr]))
    work = float(np.sum(f["m"][:nr] * f["w_plastic"][:nr]))
    assert budget["artificial_viscosity_J"] > 0.05 * ke0 and budget["plastic_J"] > 0.01 * ke0   # both channels act
    assert heat == pytest.approx(budget["artificial_viscosity_J"], rel=1e-12)
    assert work == pytest.approx(budget["plastic_J"], rel=1e-12)
    assert np.all(f["q_diss"][:nr] >= 0) and np.all(f["w_plastic"][:nr] >= 0)
    last = json.loads((tmp_path / "history.json").read_text())[-1]["budget_share"]
    assert last["pair_dissipation"] == pytest.approx(budget["artificial_viscosity_J"] / ke0, rel=1e-12)
    assert last["plastic"] == pytest.approx(budget["plastic_J"] / ke0, rel=1e-12)
    assert last["kinetic"] == pytest.approx(budget["kinetic_J"] / ke0, rel=1e-12)
    split = last["by_material"]
    assert set(split) == {"drop", "substrate"}
    assert sum(v["plastic"] for v in split.values()) == pytest.approx(last["plastic"], rel=1e-12)
    assert sum(v["pair_dissipation"] for v in split.values()) == pytest.approx(last["pair_dissipation"], rel=1e-12)


def test_measure_at_a_fixed_physical_time(tmp_path):
    """The crystallized fraction at contact + D0/V is the history's value there: interpolated between
    the measures around it, and None where the run stopped before it.  Checked on a run's own history
    against a linear interpolation written out here, and on made-up histories for the edges."""
    from sphv.impact import at_time, impact_time_scale
    hist = [{"t": 0.0, "c": 0.0}, {"t": 1.0, "c": 0.2}, {"t": 3.0, "c": 0.6}, {"t": 4.0, "c": None}]
    assert at_time(hist, "c", 2.0) == pytest.approx(0.4, abs=1e-15)
    assert at_time(hist, "c", 1.0) == pytest.approx(0.2, abs=1e-15)
    assert at_time(hist, "c", 3.5) is None          # past the last measure that has the key
    assert at_time(hist, "c", -1.0) is None and at_time(hist, "missing", 1.0) is None
    sc = _tiny(**{"drop.gap": "0.4 um"})           # the thermal stage carries the history past contact + tau
    tau, t_c = impact_time_scale(sc)
    assert tau == pytest.approx(8e-6 / 150.0) and t_c == pytest.approx(0.4e-6 / 150.0)
    summ = run_scene(sc, tmp_path, quiet=True)
    h = json.loads((tmp_path / "history.json").read_text())
    ts = [r["t"] for r in h]
    assert summ["tau_s"] == pytest.approx(tau)
    assert ts[0] < t_c + tau < ts[-1]
    k = next(i for i, t in enumerate(ts) if t >= t_c + tau)
    w = (t_c + tau - ts[k - 1]) / (ts[k] - ts[k - 1])
    want = (1 - w) * h[k - 1]["crystallized_fraction"] + w * h[k]["crystallized_fraction"]
    assert summ["crystallized_fraction_at_tau"] == pytest.approx(want, rel=1e-12, abs=1e-15)
    assert (summ["crystallized_fraction_at_2tau"] is None) == (ts[-1] < t_c + 2 * tau)
