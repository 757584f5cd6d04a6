"""The documentation site: it builds strictly from the repository (any warning, e.g. a broken link, fails),
its generated reference names every registered plug-in, scene key, material key, command and flag and every
output field, and the project stands on its own (no file cites anything outside the repository)."""
import html
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    dest = tmp_path_factory.mktemp("site")
    r = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(dest)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-6000:]
    return dest


def _page(site, rel):
    return html.unescape((site / rel / "index.html").read_text())


def test_every_plugin_and_parameter_is_on_the_plugins_page(site):
    from sphv.docgen import _registry
    reg = _registry()
    text = _page(site, "reference/plugins")
    for kind in reg.kinds():
        assert f'id="kind-{kind}"' in text, kind
        for name in reg.names(kind):
            assert f'id="{kind}-{name.lower().replace("_", "-")}"' in text, (kind, name)
            for p in reg.plugin(kind, name).params:
                assert f"<code>{p.name}</code>" in text, (kind, name, p.name)


def test_every_scene_key_is_on_the_scene_page(site):
    from sphv.docgen import scene_fields
    text = _page(site, "reference/scene")
    keys = [k for k, *_ in scene_fields()]
    assert len(keys) > 40
    for key in keys:
        assert f"<code>{key}</code>" in text, key


def test_every_material_key_and_file_is_on_the_materials_page(site):
    from sphv.materials import PROPERTIES
    text = _page(site, "reference/materials")
    for key in PROPERTIES:
        assert f"<code>{key}</code>" in text, key
    for f in (ROOT / "materials").glob("*.yaml"):
        assert f"materials/{f.name}" in text


def test_every_command_and_flag_is_on_the_cli_page(site):
    from sphv.docgen import cli_commands
    text = _page(site, "reference/cli")
    cmds = cli_commands()
    assert {"run", "verify", "sweep", "explain", "list", "bench", "stress"} <= set(cmds)
    for name, (_, args, _) in cmds.items():
        assert f'id="sphv-{name}"' in text, name
        for flags, *_ in args:
            assert f"<code>{flags}</code>" in text, (name, flags)


def test_every_output_field_is_on_the_outputs_page(site):
    from sphv.impact import SUMMARY_FIELDS
    from sphv.output import FRAME_FIELDS
    text = _page(site, "reference/outputs")
    for key in (*SUMMARY_FIELDS, *FRAME_FIELDS):
        assert f"<code>{key}</code>" in text, key


def test_the_verification_page_is_the_committed_report(site):
    import json
    rec = json.loads((ROOT / "docs" / "data" / "verification" / "verification.json").read_text())
    text = _page(site, "verification")
    assert rec["date"] in text
    for r in rec["results"]:
        assert f'id="case-{r["case"].split(".")[0].lower()}"' in text
        for c in r["checks"]:
            assert html.unescape(" ".join(c["reason"].split())) in text, (r["case"], c["name"])


def test_the_generator_follows_the_code():
    """A plug-in registered, a scene key or a command added appears in the pages without touching the docs;
    a scene key without a description stops the build."""
    from sphv import docgen
    from sphv.registry import Param
    reg = docgen._registry()
    reg.register("kernel", "zz-doc-probe", params=[Param("probe_width", 1.5, "h", "a probe", low=0.0)])(
        type("Probe", (), {"__doc__": "A probe kernel."}))
    try:
        page = docgen.plugins_page()
        assert "`kernel: zz-doc-probe`" in page and "`probe_width`" in page and "a finite number >= 0" in page
    finally:
        del reg.plugins["kernel"]["zz-doc-probe"]
    docs = docgen.scene_key_docs()
    assert docs["drop.velocity"] and docs["substrate.sides"].startswith("absorbing")
    orig = docgen._scene_yaml_block
    docgen._scene_yaml_block = lambda: [ln.split("#")[0] if ln.startswith("  velocity") else ln for ln in orig()]
    try:
        with pytest.raises(ValueError, match="drop.velocity"):
            docgen.scene_page()
    finally:
        docgen._scene_yaml_block = orig


def test_the_readme_is_an_entrance():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert len(lines) <= 200
    text = "\n".join(lines)
    for must in ("pip install -e . && sphv run materials/36NHTU.yaml", 'pip install -e ".[test]" && python3 -m pytest',
                 "mkdocs build --strict"):
        assert must in text, must
    assert not re.search(r"\b[0-9a-f]{7}\b(?=[ ,);])", text), "no commit hashes: dated narrative goes to the journal"


def test_the_project_cites_nothing_outside_itself():
    """No tracked file names the folder beside the checkout (a user who clones sphv does not have it)."""
    outside = "../" + "shared"
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    bad = []
    for f in files:
        p = ROOT / f
        if p.suffix in (".png", ".npz", ".vtu") or not p.is_file():
            continue
        try:
            text = p.read_text()
        except UnicodeDecodeError:
            continue
        bad += [f"{f}:{i + 1}" for i, ln in enumerate(text.splitlines()) if outside in ln]
    assert not bad, bad


def test_a_broken_link_fails_the_build(tmp_path):
    """The build is strict in earnest: the site's own sources with one broken link added do not build."""
    import shutil
    shutil.copy(ROOT / "mkdocs.yml", tmp_path / "mkdocs.yml")
    shutil.copytree(ROOT / "docs", tmp_path / "docs")
    with open(tmp_path / "docs" / "getting-started.md", "a") as f:
        f.write("\n[a page that is not there](nowhere.md)\n")
    r = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
                       cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode != 0 and "nowhere.md" in r.stdout + r.stderr
