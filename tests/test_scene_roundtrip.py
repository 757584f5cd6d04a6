"""A scene written out (checkpoints, sweep points, `scene.json`) reads back as the same scene, for
every key; and the partially molten drop's solid core and inclusions.

The round trip is the general check behind a defect found outside the harness: a scene with
``substrate.mechanical_depth`` could not be resumed from its checkpoint (the value was written as a
bare number, which the reader refuses).  Every dimensional field of every scene model must be in the
unit table that the writer uses, and a scene with every optional key set must come back equal."""
import typing

import numpy as np
import pytest
from pydantic import BaseModel

from sphv import scene as S
from sphv.errors import InputError
from sphv.scene import build, explain, load_scene, scene_from_dict, scene_to_dict

#: float fields that are dimensionless (no unit to write)
DIMENSIONLESS = {"drop.inclusions.volume_fraction", "tolerance"}   # a volume fraction; a relative error


def _models(model, prefix=""):
    """(dotted key, field annotation) of every field of a scene model, recursively."""
    for name, f in model.model_fields.items():
        key = f"{prefix}{name}"
        ann = f.annotation
        subs = [a for a in typing.get_args(ann) or (ann,) if isinstance(a, type) and issubclass(a, BaseModel)]
        if subs:
            for sub in subs:
                yield from _models(sub, key + ".")
        else:
            yield key, ann


def test_every_dimensional_key_has_its_unit():
    floats = [k for k, ann in _models(S.Scene) if ann is float or float in typing.get_args(ann)]
    assert len(floats) > 10
    missing = [k for k in floats if k not in S._UNITS and k not in DIMENSIONLESS]
    assert not missing, f"scene keys written without a unit (they would not read back): {missing}"


def test_scene_with_every_optional_key_round_trips():
    over = {"substrate.mechanical_depth": "3 um", "substrate.mechanical_radius": "9 um", "drop.gap": "0.1 um",
            "drop.solid_core": {"radius": "1.5 um", "temperature": "1100 K"},
            "drop.inclusions": {"volume_fraction": 0.1, "diameter": "1.6 um", "temperature": "1200 K", "seed": 4},
            "geometry": "axisymmetric", "output.revolve": 8, "physics.dissipation": "riemann",
            "physics.regularisation": "shifting", "stop.max_time": "150 ns", "output.frame_every": "5 ns"}
    sc = load_scene(None, overrides=over)
    d = scene_to_dict(sc)
    back = scene_from_dict(d, d["source"], d["base_dir"])
    assert back.model_dump() == sc.model_dump()
    assert scene_to_dict(back) == d


@pytest.mark.parametrize("geometry, exact", [("axisymmetric", 0.125), ("2d", 0.25), ("quarter", 0.125)])
def test_solid_core_fraction(geometry, exact):
    """A core of half the radius holds (1/2)^3 of a sphere's volume, (1/2)^2 of a disc's (2D plane
    strain); the lattice's count is within the discretisation of the core's surface (one spacing:
    3 dx / r_core in volume)."""
    sc = load_scene(None, overrides={"geometry": geometry, "drop.particles_per_diameter": 24,
                                     "drop.solid_core": {"radius": "2 um", "temperature": "1180 K"}})
    frac = explain(sc)["initial_solid_fraction"]
    tol = exact * (geometry == "2d" and 2 or 3) * sc.dx / 2e-6
    assert abs(frac - exact) <= tol, (frac, exact, tol)
    p, *_ = build(sc)
    drop = p["mat"] == 0
    T = p["T"][drop]
    assert set(np.unique(T)) == {1180.0, 1380.0}


def test_inclusions_reach_their_fraction_and_are_reproducible():
    base = {"geometry": "axisymmetric", "drop.particles_per_diameter": 32}
    a = load_scene(None, overrides={**base, "drop.inclusions": {"volume_fraction": 0.1, "diameter": "1 um", "seed": 1}})
    b = load_scene(None, overrides={**base, "drop.inclusions": {"volume_fraction": 0.1, "diameter": "1 um", "seed": 2}})
    pa, pb, pa2 = build(a)[0], build(b)[0], build(a)[0]
    assert np.array_equal(pa["T"], pa2["T"]) and not np.array_equal(pa["T"], pb["T"])
    # at least the fraction asked for, and not more than one inclusion's ring beyond it
    fa = explain(a)["initial_solid_fraction"]
    assert 0.1 <= fa <= 0.1 + 2 * np.pi * 4e-6 * np.pi * 0.5e-6 ** 2 / (4 / 3 * np.pi * 4e-6 ** 3) + 1e-12


@pytest.mark.parametrize("spec, key", [
    ({"drop.solid_core": {"radius": "2 um", "temperature": "1300 K"}}, "drop.solid_core.temperature"),
    ({"drop.solid_core": {"radius": "5 um"}}, "drop.solid_core.radius"),
    ({"drop.solid_core": {"temperature": "1100 K"}}, "drop.solid_core.radius"),
    ({"drop.inclusions": {"volume_fraction": 0.1, "diameter": "0.2 um"}}, "drop.inclusions.diameter"),
    ({"drop.inclusions": {"volume_fraction": 0.6}}, "drop.inclusions.volume_fraction"),
    ({"drop.inclusions": {"volume_fraction": 0.1, "colour": "red"}}, "drop.inclusions.colour"),
])
def test_bad_partial_melt_input(spec, key):
    with pytest.raises(InputError) as e:
        sc = load_scene(None, overrides={"geometry": "axisymmetric", "drop.particles_per_diameter": 16, **spec})
        build(sc)
    assert e.value.key == key, str(e.value)


def _preset_spellings(opt, val, named):
    """PhysicsSpec.mechanics from a scene mapping ``mechanics: {opt: val}`` and from the dotted override
    ``physics.mechanics.opt``, with the plug-in kinds ``named`` given by themselves."""
    extra = {kind: "riemann" if kind == "dissipation" else "mie-gruneisen" for kind in named}
    mapping = scene_from_dict({"physics": {"mechanics": {opt: val}, **extra}}).physics.mechanics
    dotted = load_scene(None, overrides={f"physics.mechanics.{opt}": val,
                                         **{f"physics.{k}": v for k, v in extra.items()}}).physics.mechanics
    return mapping, dotted


@pytest.mark.parametrize("named", [(), ("dissipation",), ("eos",)])
def test_a_mechanics_mapping_keeps_the_preset_as_the_dotted_form_does(named):
    """The defect found outside the harness (2026-12-16): ``mechanics: {alpha: 0.5}`` in a scene replaced
    the preset's mechanics options whole, so the run silently took the linear EOS and no Balsara switch,
    where ``physics.mechanics.alpha: 0.5`` kept both.  The general check: for every option of the seed
    mechanics, the two spellings give the same options, and the preset's keys not given (nor owned by a
    kind the scene names by itself) are kept."""
    from sphv.registry import REGISTRY
    owned = {k for kind in named for k in S.PRESET_OPTIONS[kind]}
    for prm in REGISTRY.plugin("mechanics", "seed").params:
        if prm.name in owned:
            continue
        mapping, dotted = _preset_spellings(prm.name, prm.default, named)
        assert mapping == dotted, prm.name
        for k, v in S.PRESET_MECHANICS.items():
            if k != prm.name and k not in owned:
                assert mapping[k] == v, (prm.name, k)
            if k in owned:
                assert k not in mapping, (prm.name, k)
