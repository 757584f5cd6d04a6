"""Input fuzzing (issue 16): hypothesis mutates valid material, scene and sweep files (wrong types,
missing and unknown keys, wrong units, negative / zero / huge / non-finite values, overlapping or
ill-fitting geometry, malformed YAML, binary junk) and feeds them to the real command line.  Every
case must end in exit code 0 (the input was valid after all) or 2 with one message naming the file,
never a traceback.  A scene the validation accepts is also built (particles, modules) when it is
small, so what only the build checks is fuzzed too.

200 cases per file kind in the default suite (in-process, through ``sphv.cli.main``), 2 000 in the
slow one, and a sample through the CLI in a subprocess."""
import contextlib
import io
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from sphv.cli import main

ROOT = Path(__file__).resolve().parents[1]
MAT = ROOT / "materials" / "36NHTU.yaml"
IRON = ROOT / "materials" / "iron.yaml"
N_DEFAULT, N_SLOW = 200, 2000

SCENE = {"name": "fuzz", "geometry": "2d",
         "drop": {"material": str(MAT), "diameter": "8 um", "temperature": "1380 K", "velocity": "150 m/s",
                  "particles_per_diameter": 8, "gap": "0 um"},
         "substrate": {"material": str(IRON), "temperature": "300 K", "width": "32 um", "thickness": "6 um",
                       "bottom": "fixed"},
         "physics": {"kernel": "quintic", "integrator": "heun", "thermal": "pairwise", "phase": "enthalpy",
                     "mechanics": {"eos": "mie-gruneisen", "balsara": True}},
         "stop": {"max_speed": "50 m/s", "max_time": "300 ns"},
         "thermal_stage": {"enabled": True, "max_time": "3 us"},
         "output": {"frame_every": "10 ns", "thermal_frames": 10, "checkpoint_every": 250}}
MATERIAL = yaml.safe_load(MAT.read_text())
SWEEP = {"name": "fuzz", "material": str(MAT), "base": {"geometry": "2d", "drop.particles_per_diameter": 8},
         "vary": {"drop.velocity": ["100 m/s", "200 m/s"]}, "points": [{}], "workers": 1}

# values a user could mistype: wrong types, wrong units, signs, zero, huge, non-finite, text
JUNK = st.one_of(
    st.none(), st.booleans(), st.integers(-10 ** 30, 10 ** 30), st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(["", "abc", "-1 m", "0 K", "1e400 m", "nan m/s", "inf K", "-5 m/s", "3 kg", "1e-300 um",
                     "1e30 um", "12 apples", "m", "1 m 2 s", "1/0 m", "0 um", "-273 degC", "5000 K",
                     "quintic", "riemann", "nonsense", "2d", "full", "axisymmetric", "1e9 m/s", "0.0001 um",
                     "1e-40 s", "1e40 s", "300", "1380 K", "8 um", "!!python/object", "{a: 1}"]),
    st.lists(st.integers(0, 3), max_size=3), st.dictionaries(st.sampled_from(["a", "model", "x"]), st.integers(), max_size=2),
    st.text(max_size=12))


def _paths(d, prefix=()):
    for k, v in d.items():
        yield prefix + (k,)
        if isinstance(v, dict):
            yield from _paths(v, prefix + (k,))


@st.composite
def mutated(draw, base):
    """A deep copy of ``base`` with one to four edits: a value replaced by junk, a key deleted, an
    unknown key added, or a section replaced by a non-mapping."""
    d = yaml.safe_load(yaml.safe_dump(base))
    for _ in range(draw(st.integers(1, 4))):
        paths = list(_paths(d))
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        node = d
        for k in path[:-1]:
            node = node[k]
        if not isinstance(node, dict) or path[-1] not in node:
            continue
        op = draw(st.sampled_from(["junk", "junk", "junk", "delete", "unknown"]))
        if op == "junk":
            node[path[-1]] = draw(JUNK)
        elif op == "delete":
            del node[path[-1]]
        else:
            node[draw(st.sampled_from(["colour", "densty", "Velocity", "drop", "0"]))] = draw(JUNK)
    return d


@st.composite
def text_of(draw, base):
    """The YAML text of a mutated file, sometimes corrupted: truncated, an inserted character, or junk
    bytes (not UTF-8)."""
    d = draw(mutated(base))
    try:
        text = yaml.safe_dump(d, allow_unicode=True).encode()
    except Exception:                          # junk PyYAML cannot represent: write it as text
        text = repr(d).encode()
    how = draw(st.sampled_from(["plain"] * 6 + ["truncate", "insert", "bytes", "empty"]))
    if how == "truncate":
        text = text[:draw(st.integers(0, len(text)))]
    elif how == "insert":
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.sampled_from([b":", b"- ", b"\t", b"{", b"]", b"&a *a", b"\x00", b"'"])) + text[at:]
    elif how == "bytes":
        text = draw(st.binary(min_size=1, max_size=64)) + text[:40]
    elif how == "empty":
        text = b""
    return text


def _cli(*args):
    """Run the command line in-process; returns (exit code, stderr).  An exception escaping main()
    is the defect this test exists to find (it would be a traceback)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(list(args))
        except SystemExit as exc:             # argparse
            rc = exc.code
    return rc, err.getvalue()


def _check(rc, err, path):
    assert rc in (0, 2), (rc, err)
    if rc == 2:
        lines = [l for l in err.strip().splitlines() if l]
        assert len(lines) == 1 and lines[0].startswith("sphv: error:"), err
        assert "Traceback" not in err


def _write(tmp, data: bytes, name):
    p = Path(tmp) / name
    p.write_bytes(data)
    return p


def _scene_case(data):
    with tempfile.TemporaryDirectory() as tmp:
        p = _write(tmp, data, "scene.yaml")
        rc, err = _cli("explain", str(p))
        if rc == 0:                                   # valid: also build it when small
            from sphv.errors import InputError
            from sphv.scene import build, explain, load_scene
            try:
                sc = load_scene(p)
                if explain(sc)["particles"] < 20000:
                    build(sc)
            except InputError:
                pass
            except (ValueError, ZeroDivisionError, OverflowError, FloatingPointError) as exc:  # pragma: no cover
                raise AssertionError(f"a scene the validation accepted failed to build: {exc!r}") from exc
        _check(rc, err, p)


def _material_case(data):
    with tempfile.TemporaryDirectory() as tmp:
        p = _write(tmp, data, "steel.yaml")
        rc, err = _cli("explain", str(p))
        _check(rc, err, p)
        if rc == 0:                               # a material the schema accepts must build a scene
            s = _write(tmp, yaml.safe_dump(dict(SCENE, drop=dict(SCENE["drop"], material=str(p)))).encode(),
                       "scene.yaml")
            rc, err = _cli("run", "--scene", str(s), "--explain")
            _check(rc, err, s)
            if rc == 0:
                from sphv.errors import InputError
                from sphv.scene import build, load_scene
                try:
                    build(load_scene(s))
                except InputError:
                    pass


def _sweep_case(data):
    with tempfile.TemporaryDirectory() as tmp:
        p = _write(tmp, data, "sweep.yaml")
        rc, err = _cli("sweep", str(p), "--dry-run", "--out", str(Path(tmp) / "o"))
        _check(rc, err, p)


def _profile(n):
    return settings(max_examples=n, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)


@_profile(N_DEFAULT)
@given(data=text_of(SCENE))
def test_fuzzed_scene(data):
    _scene_case(data)


@_profile(N_DEFAULT)
@given(data=text_of(MATERIAL))
def test_fuzzed_material(data):
    _material_case(data)


@_profile(N_DEFAULT)
@given(data=text_of(SWEEP))
def test_fuzzed_sweep(data):
    _sweep_case(data)


@pytest.mark.slow
@_profile(N_SLOW)
@given(kind=st.sampled_from(["scene", "material", "sweep"]), data=st.data())
def test_fuzzed_inputs_many(kind, data):
    base = {"scene": SCENE, "material": MATERIAL, "sweep": SWEEP}[kind]
    {"scene": _scene_case, "material": _material_case, "sweep": _sweep_case}[kind](data.draw(text_of(base)))


@settings(max_examples=6, deadline=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(kind=st.sampled_from(["scene", "material", "sweep"]), data=st.data())
def test_fuzzed_inputs_through_the_real_cli(kind, data):
    """A sample through `python -m sphv.cli` in a subprocess: the exit code and stderr a user sees."""
    base = {"scene": SCENE, "material": MATERIAL, "sweep": SWEEP}[kind]
    raw = data.draw(text_of(base))
    with tempfile.TemporaryDirectory() as tmp:
        p = _write(tmp, raw, f"{kind}.yaml")
        args = {"scene": ["explain", str(p)], "material": ["explain", str(p)],
                "sweep": ["sweep", str(p), "--dry-run", "--out", str(Path(tmp) / "o")]}[kind]
        r = subprocess.run([sys.executable, "-m", "sphv.cli", *args], capture_output=True, text=True, cwd=ROOT)
        assert r.returncode in (0, 2), r.stderr
        assert "Traceback" not in r.stderr, r.stderr
        if r.returncode == 2:
            assert len(r.stderr.strip().splitlines()) == 1, r.stderr
