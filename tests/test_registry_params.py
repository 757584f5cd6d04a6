"""Every registered plug-in parameter declares what it admits, and ``Plugin.options`` enforces it:
a value inside a declared range is accepted, one outside (or of the wrong type, or not among the
choices) is one InputError naming the key, what was expected and the unit."""
import math

import pytest
from hypothesis import given, settings, strategies as st

from sphv.errors import InputError
from sphv.registry import REGISTRY, Param

REGISTRY.load()
PARAMS = [(kind, name, p) for kind in REGISTRY.kinds() for name in REGISTRY.names(kind)
          for p in REGISTRY.plugin(kind, name).params]
NUMERIC = [(k, n, p) for k, n, p in PARAMS if p.kind in ("int", "float") and (p.low is not None or p.high is not None)]
IDS = [f"{k}.{n}.{p.name}" for k, n, p in PARAMS]
NUM_IDS = [f"{k}.{n}.{p.name}" for k, n, p in NUMERIC]
BIG = 1e12


def _options(kind, name, p, value):
    return REGISTRY.plugin(kind, name).options({p.name: value}, source="scene.yaml", key=f"physics.{kind}")


def _inside(p):
    lo = p.low if p.low is not None else -BIG
    hi = p.high if p.high is not None else BIG
    return st.floats(lo, hi, exclude_min=p.low_open, exclude_max=p.high_open, allow_nan=False)


def _outside(p):
    sides = []
    if p.low is not None:
        sides.append(st.floats(-BIG, p.low, exclude_max=not p.low_open, allow_nan=False))
    if p.high is not None:
        sides.append(st.floats(p.high, BIG, exclude_min=not p.high_open, allow_nan=False))
    return st.one_of(*sides)


def test_every_parameter_declares_what_it_admits():
    """No parameter is left open by accident: a number has a range, a string its choices (the
    equation-of-state name, checked against the registry, excepted), and every default passes."""
    assert PARAMS, "no plug-in parameters registered?"
    for kind, name, p in PARAMS:
        if p.kind in ("int", "float"):
            assert p.low is not None or p.high is not None, f"{kind} {name}: {p.name} has no range"
            assert p.why, f"{kind} {name}: {p.name} gives no reason for its range"
        if p.kind == "str" and p.name != "eos":
            assert p.choices, f"{kind} {name}: {p.name} has no choices"
        assert _options(kind, name, p, p.default)[p.name] == p.default


@pytest.mark.parametrize("kind,name,p", NUMERIC, ids=NUM_IDS)
@settings(max_examples=40)
@given(data=st.data())
def test_value_inside_the_range_is_accepted(kind, name, p, data):
    v = data.draw(_inside(p))
    assert _options(kind, name, p, v)[p.name] == v


@pytest.mark.parametrize("kind,name,p", NUMERIC, ids=NUM_IDS)
@settings(max_examples=40)
@given(data=st.data())
def test_value_outside_the_range_is_refused(kind, name, p, data):
    v = data.draw(_outside(p))
    with pytest.raises(InputError) as ei:
        _options(kind, name, p, v)
    e = ei.value
    assert e.file == "scene.yaml" and e.key == f"physics.{kind}.{p.name}" and e.unit == p.unit
    assert p.range_text() in e.expected and "\n" not in str(e)


@pytest.mark.parametrize("kind,name,p", PARAMS, ids=IDS)
def test_wrong_type_is_refused(kind, name, p):
    wrong = {"bool": [1, 0.0, "yes please", None], "str": [3, True, None],
             "float": ["fast", True, [1.0], math.nan, math.inf], "int": [1.5, "2", True]}[p.kind]
    for v in wrong:
        if v is None and p.optional:
            continue
        with pytest.raises(InputError, match=p.name) as ei:
            _options(kind, name, p, v)
        assert ei.value.expected == p.expected()


@pytest.mark.parametrize("kind,name,p", [x for x in PARAMS if x[2].kind == "str" and x[2].choices],
                         ids=[i for i, x in zip(IDS, PARAMS) if x[2].kind == "str" and x[2].choices])
def test_unknown_choice_is_refused(kind, name, p):
    for c in p.choices:
        assert _options(kind, name, p, c)[p.name] == c
    with pytest.raises(InputError) as ei:
        _options(kind, name, p, "no-such-choice")
    assert all(c in ei.value.expected for c in p.choices)


def test_messages_name_the_dotted_key_the_expectation_and_the_unit():
    mech = REGISTRY.plugin("mechanics", "seed")
    with pytest.raises(InputError) as ei:
        mech.options({"alpha": -1}, source="s.yaml", key="physics.mechanics")
    msg = str(ei.value)
    assert msg.startswith("s.yaml: key 'physics.mechanics.alpha'") and ">= 0" in msg and "unit 1" in msg
    with pytest.raises(InputError, match="stable limit 1") as ei:
        mech.options({"cfl": 1.5}, key="physics.mechanics")
    with pytest.raises(InputError, match="unit Pa"):
        mech.options({"melt_min_pressure": 1e6})
    assert mech.options({"melt_min_pressure": None})["melt_min_pressure"] is None
    with pytest.raises(InputError, match="write 1.0e-1"):          # YAML reads 1e-1 as text
        mech.options({"xsph": "1e-1"})
    for text in ("1.0e9", "1e9"):                                   # YAML 1.1 also needs the exponent's sign
        with pytest.raises(InputError, match=r"write 1\.0e\+9"):
            mech.options({"melt_min_pressure": text})
    import yaml
    assert yaml.safe_load("a: 1.0e+9")["a"] == 1e9 and isinstance(yaml.safe_load("a: 1.0e9")["a"], str)
    with pytest.raises(InputError, match="must be a mapping"):
        mech.options([("alpha", 1.0)], key="physics.mechanics")


def test_named_value_besides_a_range():
    lin = REGISTRY.plugin("eos", "linear")
    assert lin.options({"bulk_modulus": "material"})["bulk_modulus"] == "material"
    assert lin.options({"bulk_modulus": 1.6e11})["bulk_modulus"] == 1.6e11
    for bad in (-1.0, "materials"):
        with pytest.raises(InputError, match="'material' or a finite number > 0"):
            lin.options({"bulk_modulus": bad})


def test_a_declaration_that_refuses_its_default_is_a_bug():
    with pytest.raises(ValueError, match="default"):
        Param("x", -1.0, low=0.0)
    with pytest.raises(ValueError, match="choices"):
        Param("y", "a", choices=("b", "c"))
    with pytest.raises(ValueError, match="kind"):
        Param("z", None)


def test_every_kind_in_a_scene_builds_the_preset_bit_for_bit(tmp_path):
    """Naming each kind's plug-in under physics (the ones the seed preset would choose) builds the same
    modules as the preset's own options: the same rates from the same particles, to the bit; a kind
    and the preset's option for it together are refused."""
    import numpy as np

    from sphv.errors import InputError
    from sphv.scene import build, load_scene
    from sphv.solver import Solver
    base = "drop: {particles_per_diameter: 8}\nphysics:\n  thermal: null\n"
    # balsara given on both sides: a mechanics mapping keeps the scene preset's balsara: true unless it says
    # otherwise, where the monaghan plug-in's own default is false
    pre = base + "  mechanics: {eos: tait, density: summation, strength: false, alpha: 0.5, beta: 1.0, balsara: false}\n"
    kinds = base + ("  mechanics: {}\n  eos: {model: tait, gamma: 7.0}\n  density: {model: summation}\n"
                    "  constitutive: {model: none}\n  viscosity: {model: newtonian}\n"
                    "  dissipation: {model: monaghan, alpha: 0.5, beta: 1.0, balsara: false}\n")
    out = []
    for text in (pre, kinds):
        f = tmp_path / "s.yaml"
        f.write_text(text)
        p, mods, kw, _ = build(load_scene(f))
        s = Solver(p, mods, **kw)
        out.append({k: s.p.real(k).copy() for k in ("dvdt", "drhodt", "dedt_mech", "P", "rho")})
    for k in out[0]:
        assert np.array_equal(out[0][k], out[1][k]), k
    f.write_text(base + "  mechanics: {strength: true}\n  constitutive: {model: none}\n")
    with pytest.raises(InputError, match="physics.mechanics.strength"):
        load_scene(f)
    f.write_text(base + "  density: {model: lagrangian}\n")
    with pytest.raises(InputError, match="physics.density.model"):
        build(load_scene(f))


def test_every_plugin_by_bare_name_loads_explains_and_builds(tmp_path):
    """A scene may name each kind's plug-in by its bare name (``density: summation``) as well as by a
    mapping; every registered plug-in of every scene kind, given either way, must pass the scene's
    own checks, its memory estimate (``sphv run --explain``) and the build.  (A bare ``density:``
    name used to crash the memory estimate with an AttributeError.)"""
    from sphv.registry import REGISTRY
    from sphv.scene import PRESET_OPTIONS, build, explain, load_scene
    tried = 0
    for kind in PRESET_OPTIONS:
        for name in REGISTRY.names(kind):
            for spec in (name, f"{{model: {name}}}"):
                f = tmp_path / "s.yaml"
                f.write_text(f"drop: {{particles_per_diameter: 8}}\ngeometry: 2d\nphysics:\n  thermal: null\n"
                             f"  {kind}: {spec}\n")
                sc = load_scene(f)
                assert explain(sc)["memory_estimate_bytes"] > 0, (kind, spec)
                p, mods, kw, _ = build(sc)
                assert p.n_real > 0
                tried += 1
    assert tried >= 2 * len(PRESET_OPTIONS)


def test_a_plugin_method_narrower_than_its_protocol_is_refused_at_registration():
    """A plug-in that overrides a base method must accept what the solver passes: the demo dissipation's
    ``term(self, p, h)`` (the solver calls ``term(p, h, ring)``) failed only at a run's first step; the
    registry names it at import.  Wider overrides (a defaulted extra, *args) are admitted."""
    from sphv.dissipation import Dissipation
    from sphv.registry import Registry
    reg = Registry()

    class Narrow(Dissipation):
        def term(self, p, h):
            return None

    with pytest.raises(TypeError, match=r"dissipation 'narrow': Narrow.term\(self, p, h\) does not accept 'ring'"):
        reg.register("dissipation", "narrow")(Narrow)

    class Demanding(Dissipation):
        def term(self, p, h, ring, extra):
            return None

    with pytest.raises(TypeError, match="requires 'extra'"):
        reg.register("dissipation", "demanding")(Demanding)

    class Wide(Dissipation):
        def term(self, p, h, ring=None, scale=1.0):
            return None

    class Star(Dissipation):
        def term(self, *args):
            return None

    reg.register("dissipation", "wide")(Wide)
    reg.register("dissipation", "star")(Star)
    assert set(reg.plugins["dissipation"]) == {"wide", "star"}
