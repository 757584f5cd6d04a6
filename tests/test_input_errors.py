"""Bad material input: one clear message naming the file, the key and the unit; exit code 2, no
traceback."""
import subprocess
import sys
from pathlib import Path

import pytest

from sphv.errors import InputError, UnknownPluginError
from sphv.materials import load_material
from sphv.registry import REGISTRY

ROOT = Path(__file__).resolve().parents[1]
GOOD = (ROOT / "materials" / "36NHTU.yaml").read_text()


def _write(tmp_path, text, name="m.yaml"):
    f = tmp_path / name
    f.write_text(text)
    return f


def test_shipped_materials_load():
    steel = load_material(ROOT / "materials" / "36NHTU.yaml")
    assert steel.density == pytest.approx(7870.0)
    assert steel.latent_heat == pytest.approx(84000.0)
    assert steel.heat_capacity == pytest.approx(560.0)
    assert steel.viscosity == pytest.approx(5.4e-3)
    assert steel.diffusivity == pytest.approx(6.3532e-6, rel=1e-4)      # docs/references.md §0
    iron = load_material(ROOT / "materials" / "iron.yaml")
    assert iron.conductivity == pytest.approx(80.2)


CASES = {
    "missing": (GOOD.replace("density: 7.87 g/cm^3\n", ""), "density", "required key is missing", "kg/m^3"),
    "unknown": (GOOD + "densty: 7 g/cm^3\n", "densty", "unknown key", None),
    "dimension": (GOOD.replace("density: 7.87 g/cm^3", "density: 7.87 J/g"), "density", "not convertible", "kg/m^3"),
    "negative": (GOOD.replace("conductivity: 28 W/(m*K)", "conductivity: -28 W/(m*K)"), "conductivity", "positive",
                 "W/(m*K)"),
    "nonfinite": (GOOD.replace("latent_heat: 84 J/g", "latent_heat: nan J/g"), "latent_heat", "not finite", "J/kg"),
    "bare": (GOOD.replace("latent_heat: 84 J/g", "latent_heat: 84"), "latent_heat", "bare number", "J/kg"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_material_message(tmp_path, case):
    text, key, words, unit = CASES[case]
    f = _write(tmp_path, text)
    with pytest.raises(InputError) as ei:
        load_material(f)
    msg = str(ei.value)
    assert str(f) in msg and f"'{key}'" in msg and words in msg
    if unit:
        assert unit in msg


@pytest.mark.parametrize("case", ["missing", "dimension"])
def test_cli_exit_code_2_without_traceback(tmp_path, case):
    f = _write(tmp_path, CASES[case][0])
    r = subprocess.run([sys.executable, "-m", "sphv.cli", "explain", str(f)], capture_output=True, text=True)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and "Traceback" not in r.stdout
    assert len(r.stderr.strip().splitlines()) == 1 and CASES[case][1] in r.stderr


def test_cli_missing_file(tmp_path):
    r = subprocess.run([sys.executable, "-m", "sphv.cli", "explain", str(tmp_path / "nope.yaml")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "cannot read" in r.stderr and "Traceback" not in r.stderr


def test_unknown_plugin_lists_names():
    with pytest.raises(UnknownPluginError) as ei:
        REGISTRY.get("kernel", "gaussian")
    for name in ("cubic", "quintic", "wendland2", "wendland4"):
        assert name in str(ei.value)


def test_unknown_option_names_known_ones():
    with pytest.raises(InputError, match="renormalize"):
        REGISTRY.plugin("thermal", "pairwise").options({"renormalise": True})


def test_cli_list_shows_params_and_units():
    r = subprocess.run([sys.executable, "-m", "sphv.cli", "list", "thermal"], capture_output=True, text=True)
    assert r.returncode == 0
    assert "pairwise" in r.stdout and "seed" in r.stdout and "eta" in r.stdout and "[h]" in r.stdout
    r = subprocess.run([sys.executable, "-m", "sphv.cli", "list", "nosuchkind"], capture_output=True, text=True)
    assert r.returncode == 2 and "kinds are" in r.stderr


def test_entry_point_plugins_are_loaded(monkeypatch, tmp_path):
    """A third-party module named in the 'sphv.plugins' entry-point group is imported on load."""
    import importlib.metadata as md

    from sphv import registry
    (tmp_path / "my_sphv_plugin.py").write_text(
        "from sphv.registry import register\n"
        "@register('kernel', 'my-test-kernel')\nclass K:\n    \"a test kernel\"\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    ep = md.EntryPoint(name="mine", value="my_sphv_plugin", group="sphv.plugins")
    monkeypatch.setattr(registry, "entry_points", lambda group: [ep] if group == "sphv.plugins" else [])
    monkeypatch.setattr(REGISTRY, "loaded", False)
    try:
        assert "my-test-kernel" in REGISTRY.names("kernel")
        assert REGISTRY.plugin("kernel", "my-test-kernel").doc == "a test kernel"
    finally:
        REGISTRY.plugins["kernel"].pop("my-test-kernel", None)


BINARY = bytes(range(256)) * 4           # not UTF-8 (0x80 alone is an invalid start byte)


def test_binary_material_file(tmp_path):
    """A binary (non-UTF-8) material file: one InputError naming the file, exit code 2 from the CLI."""
    f = tmp_path / "m.yaml"
    f.write_bytes(BINARY)
    with pytest.raises(InputError, match="not UTF-8") as ei:
        load_material(f)
    assert ei.value.file == str(f)
    r = subprocess.run([sys.executable, "-m", "sphv.cli", "explain", str(f)], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr + r.stdout
    assert len(r.stderr.strip().splitlines()) == 1 and str(f) in r.stderr and "UTF-8" in r.stderr


@pytest.mark.parametrize("text,words", [
    ("name: x\ndensity: [7.87 g/cm^3\n", "not valid YAML at line"),      # unclosed flow sequence
    ("name: x\ndensity: 2001-02-30\n", "not valid YAML"),                # PyYAML's ValueError for a bad date
    ("name: x\ndensity: \x00\n", "not valid YAML"),                     # a control character
])
def test_unparsable_material_is_one_line(tmp_path, text, words):
    f = _write(tmp_path, text)
    with pytest.raises(InputError, match=words) as ei:
        load_material(f)
    assert "\n" not in str(ei.value) and str(f) in str(ei.value)
