"""Drop-impact scenes: a YAML description (units in the values, validated like the materials) and
the particle set and solver modules it builds.

A scene file (every key optional; the defaults are the seed's case at 150 m/s, preview resolution):

    name: seed-150                     # the run's name (folders, tables, figures)
    drop:                              # the impacting drop: material, size, state, speed and resolution
      material: 36NHTU.yaml            # relative to the scene file (or the materials/ folder)
      diameter: 8 um                   # D0
      temperature: 1380 K              # initial, uniform (above the liquidus: a fully molten drop)
      velocity: 150 m/s                # straight down, -z (-y in 2D)
      particles_per_diameter: 12       # resolution: spacing dx = diameter / particles_per_diameter
      gap: 0 um                        # from the drop's lowest point to the substrate surface (z = 0)
      solid_core: null                 # a partially molten drop: {radius: 2 um, temperature: 1180 K}
      inclusions: null                 # solid inclusions: {volume_fraction: 0.1, diameter: 1 um,
                                       #   temperature: 1180 K, seed: 0}, placed at random, not overlapping
    substrate:                         # the block the drop hits; its top face is z = 0
      material: iron.yaml              # relative to the scene file (or the materials/ folder)
      temperature: 300 K               # the seed gives none
      width: 32 um                     # full width of the square (2D: of the strip) block
      thickness: 6 um                  # depth of the block below its surface
      bottom: fixed                    # fixed: the lowest layers (one kernel support) are clamped; free;
                                       # absorbing: Lysmer-Kuhlemeyer dashpots spread over the lowest
                                       # 4 rows (sphv.boundaries.absorbing_layer): the impact's stress
                                       # waves leave instead of reflecting (case B1); viscous-spring:
                                       # those dashpots and, on the same rows, springs with the static
                                       # stiffness of the iron below (Boussinesq's, sphv.boundaries.
                                       # boussinesq_stiffness; case B3; 3D and (r, z) only); under the
                                       # preview drop a 6 um block on it answers as the clamped one does,
                                       # a 9 um one as on the absorbing bottom (docs/journal)
      mechanical_depth: null           # e.g. 3 um: the substrate moves only above this depth; below, it is
                                       # clamped (at rest, its stress still evolving where a moving particle
                                       # is within reach) and conducts heat; clamped particles with only
                                       # clamped neighbours skip the momentum sweep (null: all of it mechanical)
      mechanical_radius: null          # e.g. 6 um: the substrate moves only within this distance of the
                                       # impact axis, clamped beyond it as below mechanical_depth (null: no limit)
      mechanical_interface: clamped    # absorbing: below mechanical_depth the substrate is thermal only
                                       # (at rest, conducting, and to the mechanics not there), and the
                                       # mechanical part's lowest 4 rows above it carry the absorbing
                                       # bottom's dashpots: the stress waves leave there (case B2);
                                       # viscous-spring: the dashpots and springs of bottom: viscous-spring
                                       # at that depth (the iron below stays thermal only)
      sides: free                      # absorbing: the block's outer side faces (not the symmetry planes)
                                       # carry the absorbing bottom's dashpots: waves leave sideways too,
                                       # so a narrower block can stand in for a wide one (quarter 3D:
                                       # 9 x 20 um gives the 9 x 32 um answer at 0.44 of its wall time;
                                       # docs/scenes/narrow_absorbing_substrate.yaml); in (r, z) a free
                                       # side ring reflects back onto the axis: 32 um with absorbing sides
                                       # stands for 128 um with free ones (docs/journal, "the side ring")
      absorbing_rows: 4                # particle rows the dashpots (and springs) are spread over, with a
                                       # quadratic ramp (B1: 4 reflect least at fine resolution; a coarse
                                       # scene's 4 rows are a thick damped layer under the crater)
    geometry: quarter                  # quarter: 3D with symmetry planes x = 0, y = 0; full: 3D; 2d: plane strain;
                                       # axisymmetric: (r, z) rings about the impact axis (2D cost)
    physics:                           # which plug-in of each kind the solver runs (sphv list KIND)
      kernel: quintic                  # lattice first moment 1 at h = dx: no gradient bias (see M3/M5)
      integrator: heun                 # time integrator: euler, heun (the seed's predictor-corrector), rk3
      thermal: pairwise                # heat-conduction scheme (sphv list thermal); null: no conduction
      thermal_options: {}              # options of that thermal scheme (e.g. {eta: 0.1})
      phase: enthalpy                  # phase-change model: enthalpy (the seed's), apparent, none
      mechanics: {eos: mie-gruneisen, balsara: true}   # options of the 'seed' mechanics module
                                       # (sphv list mechanics); Balsara: no artificial viscosity in shear;
                                       # a scene's mapping adds to these two and overrides what it names
      eos: null                        # an equation of state by name, replacing the preset's eos option
                                       # (sphv list eos), e.g. {model: tait}
      dissipation: null                # e.g. {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
                                       # a plug-in by kind (sphv list dissipation), or its bare name
                                       # (dissipation: riemann): eos, dissipation, density,
                                       # constitutive, viscosity, regularisation (shifting), surface_tension
                                       # (csf, pairwise: sphv list surface_tension) may each be named so;
                                       # without them the seed preset's options (eos, alpha/beta/balsara,
                                       # density, strength) choose
      density: null                    # continuity or summation (sphv list density); null: the preset's
      constitutive: null               # the solid's stress: elastic-plastic, johnson-cook, none
      viscosity: null                  # the melt's viscous stress: newtonian, pairwise, none
      regularisation: null             # particle shifting (shifting) or none
      surface_tension: balanced_csf    # the melt's surface tension (sigma from the drop's material file;
                                       # sphv list surface_tension); null: none, as in the seed
    stop:                              # when the impact stage ends
      max_speed: 50 m/s                # the seed's criterion, over the particles attached to the substrate
                                       # (or half the impact speed, if lower: sphv.impact.impact_stop_speed)
      max_time: 300 ns                 # cap of the impact stage
    thermal_stage:                     # after the impact: conduction and phase change only
      enabled: true                    # then conduction + phase change only, until the attached drop is solid
      max_time: 3 us                   # cap of the thermal stage
    output:                            # what the run writes, and how often
      frame_every: 10 ns               # particle frames (VTU + PVD) during the impact
      thermal_frames: 10               # frames over the thermal stage
      checkpoint_every: 250            # steps
      revolve: 0                       # axisymmetric: also frames revolved into 3D point clouds (copies)
    tolerance: null                    # e.g. 5%: the relative error asked of the answers; the error model
                                       # (sphv.accuracy) then chooses (r, z) and the coarsest resolution that
                                       # meets it (geometry and drop.particles_per_diameter are not given
                                       # beside it) and refuses what it cannot promise; sphv run --tolerance

Detached fragments fly on for ever (there is no air): the stop criterion and the splat measures use
only the particles *attached* to the substrate, i.e. connected to it through a chain of particles
closer than 1.5 dx (see :mod:`sphv.splat`).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .errors import InputError
from .inputs import read_yaml
from .materials import load_material
from .memory import check_memory, scene_memory
from .units import to_si

MATERIALS_DIR = Path(__file__).resolve().parents[1] / "materials"
MIN_PPD = 8


def _q(unit: str, *, positive=True, nonneg=False):
    def check(cls, v):
        out = to_si(v, unit)
        if positive and not out > 0:
            raise ValueError(f"got {v!r}; must be positive")
        if nonneg and out < 0:
            raise ValueError(f"got {v!r}; must be >= 0")
        return out
    return classmethod(check)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SolidCoreSpec(_Strict):
    """A solid core at the drop's centre (a partially molten spray particle)."""
    model_config = ConfigDict(extra="forbid", validate_default=True)
    radius: float = Field(description="radius of the solid core, centred in the drop")
    temperature: float = Field("1180 K", description="its initial temperature (below the solidus: solid)")
    _r = field_validator("radius", mode="before")(_q("m"))
    _t = field_validator("temperature", mode="before")(_q("K"))


class InclusionsSpec(_Strict):
    """Solid spherical inclusions at random places in the drop (non-overlapping, wholly inside it)."""
    model_config = ConfigDict(extra="forbid", validate_default=True)
    volume_fraction: float = Field(gt=0.0, lt=0.5, description="inclusions' share of the drop volume")
    diameter: float = Field("1 um", description="diameter of each inclusion")
    temperature: float = Field("1180 K", description="their initial temperature (below the solidus: solid)")
    seed: int = Field(0, description="seed of the random placement")
    _d = field_validator("diameter", mode="before")(_q("m"))
    _t = field_validator("temperature", mode="before")(_q("K"))


class DropSpec(_Strict):
    material: str = "36NHTU.yaml"
    diameter: float = "8 um"
    temperature: float = "1380 K"
    velocity: float = "150 m/s"
    particles_per_diameter: int = 12
    gap: float = "0 um"
    solid_core: SolidCoreSpec | None = None
    inclusions: InclusionsSpec | None = None
    _d = field_validator("diameter", mode="before")(_q("m"))
    _t = field_validator("temperature", mode="before")(_q("K"))
    _v = field_validator("velocity", mode="before")(_q("m/s"))
    _g = field_validator("gap", mode="before")(_q("m", positive=False, nonneg=True))

    @field_validator("particles_per_diameter")
    @classmethod
    def _ppd(cls, v):
        if v < MIN_PPD:
            raise ValueError(f"got {v}; at least {MIN_PPD} particles per diameter are needed to resolve a drop "
                             "(fewer leaves no interior particle beyond one kernel support)")
        if v % 2:
            raise ValueError(f"got {v}; must be even, so the lattice is symmetric about the drop's axis")
        return v


class SubstrateSpec(_Strict):
    material: str = "iron.yaml"
    temperature: float = "300 K"
    width: float = "32 um"
    thickness: float = "6 um"
    bottom: Literal["fixed", "free", "absorbing", "viscous-spring"] = "fixed"
    mechanical_depth: float | None = None
    mechanical_radius: float | None = None
    mechanical_interface: Literal["clamped", "absorbing", "viscous-spring"] = "clamped"
    sides: Literal["free", "absorbing"] = "free"
    absorbing_rows: int = 4
    _t = field_validator("temperature", mode="before")(_q("K"))
    _w = field_validator("width", "thickness", mode="before")(_q("m"))
    _z = field_validator("mechanical_depth", "mechanical_radius", mode="before")(
        classmethod(lambda cls, v: None if v is None else to_si(v, "m")))

    @field_validator("mechanical_depth", "mechanical_radius")
    @classmethod
    def _zone(cls, v):
        if v is not None and not v > 0:
            raise ValueError(f"got {v!r} m; must be positive (leave it out for an all-mechanical substrate)")
        return v

    @field_validator("absorbing_rows")
    @classmethod
    def _rows(cls, v):
        if not 1 <= v <= 16:
            raise ValueError(f"got {v}; must be a whole number of particle rows from 1 to 16")
        return v

    @field_validator("mechanical_interface")
    @classmethod
    def _interface(cls, v, info):
        if v != "clamped" and info.data.get("mechanical_depth") is None:
            raise ValueError(f"{v} needs substrate.mechanical_depth, the depth of the interface (e.g. 4 um)")
        return v


#: the seed preset's options of the 'seed' mechanics module, kept unless a scene gives them
PRESET_MECHANICS = {"eos": "mie-gruneisen", "balsara": True}


#: the drop study's surface tension, the model chosen on T1-T4 (docs/journal, "Which model is the default": where it
#: passes and where it does not); a scene turns it off with ``physics: {surface_tension: null}``
DEFAULT_SURFACE_TENSION = "balanced_csf"


class PhysicsSpec(_Strict):
    kernel: str = "quintic"
    integrator: str = "heun"
    thermal: str | None = "pairwise"
    thermal_options: dict[str, Any] = Field(default_factory=dict)
    phase: str = "enthalpy"
    mechanics: dict[str, Any] = Field(default_factory=lambda: dict(PRESET_MECHANICS))
    eos: dict[str, Any] | str | None = None
    dissipation: dict[str, Any] | str | None = None
    density: dict[str, Any] | str | None = None
    constitutive: dict[str, Any] | str | None = None
    viscosity: dict[str, Any] | str | None = None
    regularisation: dict[str, Any] | str | None = None
    # the melt's surface tension (sphv list surface_tension; docs/journal, "Surface tension and its verification"):
    # on by default since 2026-12-16 (balanced_csf, chosen on T1-T4); null turns it off (the seed's runs)
    surface_tension: dict[str, Any] | str | None = DEFAULT_SURFACE_TENSION

    @model_validator(mode="after")
    def _default_mechanics(self):
        """The preset's mechanics options (eos: mie-gruneisen, balsara: true) stay unless the scene gives
        them: a ``mechanics`` mapping adds to them and overrides the ones it names, as the dotted form
        (``physics.mechanics.alpha``) does; an option of a kind named by itself (physics.eos,
        physics.dissipation) belongs to the preset's own plug-in, which the named one replaces.  (Until
        2026-12-16 a mapping replaced the preset whole: ``mechanics: {alpha: 0.5}`` silently ran the
        linear EOS without Balsara's switch, where ``physics.mechanics.alpha: 0.5`` kept both.)"""
        drop = {k for kind, keys in PRESET_OPTIONS.items() if getattr(self, kind) is not None for k in keys}
        given = self.mechanics if "mechanics" in self.model_fields_set else {}
        preset = {k: v for k, v in PRESET_MECHANICS.items() if k not in drop and k not in given}
        self.mechanics = {**preset, **given}
        return self


#: the kinds a scene may name under physics, and the seed preset's options each one replaces
PRESET_OPTIONS = {"eos": ("eos",), "dissipation": ("alpha", "beta", "balsara"), "density": ("density",),
                  "constitutive": ("strength",), "viscosity": (), "regularisation": (), "surface_tension": ()}


class StopSpec(_Strict):
    max_speed: float = "50 m/s"
    max_time: float = "300 ns"
    _s = field_validator("max_speed", mode="before")(_q("m/s"))
    _t = field_validator("max_time", mode="before")(_q("s"))


class ThermalStageSpec(_Strict):
    enabled: bool = True
    max_time: float = "3 us"
    _t = field_validator("max_time", mode="before")(_q("s"))


class OutputSpec(_Strict):
    frame_every: float = "10 ns"
    thermal_frames: int = Field(10, ge=0)
    checkpoint_every: int = Field(250, ge=1)
    revolve: int = Field(0, ge=0, le=720)     # axisymmetric: also write frames revolved into 3D (azimuthal copies)
    _f = field_validator("frame_every", mode="before")(_q("s"))


class Scene(_Strict):
    name: str = "drop-impact"
    drop: DropSpec = Field(default_factory=DropSpec)
    substrate: SubstrateSpec = Field(default_factory=SubstrateSpec)
    geometry: Literal["quarter", "full", "2d", "axisymmetric"] = "quarter"
    physics: PhysicsSpec = Field(default_factory=PhysicsSpec)
    stop: StopSpec = Field(default_factory=StopSpec)
    thermal_stage: ThermalStageSpec = Field(default_factory=ThermalStageSpec)
    output: OutputSpec = Field(default_factory=OutputSpec)
    tolerance: float | None = None            # relative error asked of the answers (0.05 or "5%"); sphv.accuracy
    source: str = "<built-in default scene>"
    base_dir: str = str(MATERIALS_DIR)

    @field_validator("tolerance", mode="before")
    @classmethod
    def _tol(cls, v):
        return None if v is None else relative_error(v)

    @property
    def dim(self) -> int:
        return 2 if self.geometry in ("2d", "axisymmetric") else 3

    @property
    def dx(self) -> float:
        return self.drop.diameter / self.drop.particles_per_diameter


def relative_error(text) -> float:
    """'5%', '5 %' or '0.05' as 0.05 (a tolerance: the scene key and ``sphv run --tolerance``); ValueError
    naming what was expected otherwise."""
    t = str(text).strip()
    try:
        val = float(t[:-1]) / 100 if t.endswith("%") else float(t)
    except ValueError:
        raise ValueError(f"expected a relative error such as 5% or 0.05, got {text!r}") from None
    if not 0 < val < 1:
        raise ValueError(f"expected a relative error between 0 and 100 %, got {text!r}")
    return val


def scene_to_dict(sc: Scene) -> dict:
    """The scene as a scene file would write it: every dimensional value with its SI unit."""
    d = sc.model_dump()
    for key, unit in _UNITS.items():
        *path, name = key.split(".")
        node = d
        for part in path:
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, dict) and node.get(name) is not None:
            node[name] = f"{node[name]!r} {unit}"
    return d


def scene_from_dict(data: dict | None, source: str = "<built-in default scene>", base_dir=None) -> Scene:
    data = dict(data or {})
    if not isinstance(data, dict):
        raise InputError("a scene file must be a mapping", file=source, expected="YAML mapping")
    data.setdefault("source", source)
    data.setdefault("base_dir", str(base_dir or MATERIALS_DIR))
    for sec in ("drop", "substrate", "physics", "stop", "thermal_stage", "output"):
        data.setdefault(sec, {})
    try:
        sc = Scene.model_validate(_with_unit_defaults(data))
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(p) for p in err["loc"]) or None
        kind = err["type"]
        if kind == "extra_forbidden":
            msg = "unknown key"
        elif kind == "missing":
            msg = "required key is missing"
        else:
            msg = err["msg"].removeprefix("Value error, ")
        raise InputError(msg, file=source, key=key, unit=_UNITS.get(key)) from None
    _check_physics(sc)
    check_memory(sc)               # before anything allocates: a scene that cannot fit is bad input
    return sc


#: The SI unit of each dimensional scene key (for messages and ``sphv explain``).
_UNITS = {"drop.diameter": "m", "drop.temperature": "K", "drop.velocity": "m/s", "drop.gap": "m",
          "substrate.temperature": "K", "substrate.width": "m", "substrate.thickness": "m",
          "substrate.mechanical_depth": "m", "substrate.mechanical_radius": "m",
          "drop.solid_core.radius": "m", "drop.solid_core.temperature": "K", "drop.inclusions.diameter": "m",
          "drop.inclusions.temperature": "K",
          "stop.max_speed": "m/s", "stop.max_time": "s", "thermal_stage.max_time": "s", "output.frame_every": "s"}


def _with_unit_defaults(data):
    """Fill the defaults (written with their units) so every value passes the same validators."""
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    for model, sec in ((DropSpec, "drop"), (SubstrateSpec, "substrate"), (StopSpec, "stop"),
                       (ThermalStageSpec, "thermal_stage"), (OutputSpec, "output")):
        if not isinstance(out.get(sec), dict):
            continue
        for name, f in model.model_fields.items():
            if name not in out[sec] and isinstance(f.default, str) and f"{sec}.{name}" in _UNITS:
                out[sec][name] = f.default
    return out


def _check_physics(sc: Scene):
    from .registry import REGISTRY
    if sc.output.revolve and sc.geometry != "axisymmetric":
        raise InputError(f"revolved frames are for an axisymmetric scene, not a {sc.geometry} one", file=sc.source,
                         key="output.revolve", expected="0, or geometry: axisymmetric")
    for key in ("bottom", "mechanical_interface"):
        if sc.geometry == "2d" and getattr(sc.substrate, key) == "viscous-spring":
            raise InputError("a viscous-spring boundary needs a 3D or (r, z) geometry: the plane-strain half-plane "
                             "has no static stiffness (Flamant's displacement grows as log r)", file=sc.source,
                             key=f"substrate.{key}", expected="absorbing (dashpots only) with geometry: 2d")
    ph = sc.physics
    REGISTRY.plugin("kernel", ph.kernel, key="physics.kernel", source=sc.source)
    REGISTRY.plugin("integrator", ph.integrator, key="physics.integrator", source=sc.source)
    REGISTRY.plugin("phase", ph.phase, key="physics.phase", source=sc.source)
    if ph.thermal:
        REGISTRY.plugin("thermal", ph.thermal, key="physics.thermal", source=sc.source).options(
            ph.thermal_options, source=sc.source, key="physics.thermal_options")
    REGISTRY.plugin("mechanics", "seed").options(ph.mechanics, source=sc.source, key="physics.mechanics")
    REGISTRY.plugin("eos", ph.mechanics.get("eos", "linear"), key="physics.mechanics.eos", source=sc.source)
    for kind, keys in PRESET_OPTIONS.items():
        spec = getattr(ph, kind)
        if spec is None:
            continue
        both = sorted(set(keys) & set(ph.mechanics))
        if both:
            raise InputError(f"the {kind} is given twice: physics.{kind} and physics.mechanics.{both[0]} "
                             "(the seed preset's option for it); give one", file=sc.source,
                             key=f"physics.mechanics.{both[0]}")
        REGISTRY.from_spec(kind, spec, source=sc.source, key=f"physics.{kind}")
    d, s = sc.drop, sc.substrate
    for key, T in (("drop.temperature", d.temperature), ("substrate.temperature", s.temperature)):
        if not 1.0 <= T <= 1e4:
            raise InputError(f"{T:g} K is not a physical temperature for this model", file=sc.source, key=key,
                             expected="1 K to 10 000 K", unit="K")
    if s.width < 1.5 * d.diameter:
        raise InputError(f"a {s.width:.3g} m wide substrate under a {d.diameter:.3g} m drop leaves no room to "
                         "spread", file=sc.source, key="substrate.width", expected=">= 1.5 drop diameters", unit="m")
    if s.thickness < 3 * sc.dx:
        raise InputError("the substrate must be at least three particle spacings thick", file=sc.source,
                         key="substrate.thickness", expected=f">= {3 * sc.dx:.3g} m", unit="m")


def load_scene(path=None, *, material=None, overrides: dict | None = None) -> Scene:
    """The scene in ``path`` (or the built-in default), with ``material`` as the drop's material file
    and ``overrides`` ({"drop.velocity": "200 m/s", ...}) applied on top."""
    if path is None:
        data, source, base = {}, "<built-in default scene>", None
        if material is not None:
            base = Path(material).resolve().parent
    else:
        p = Path(path)
        if not p.is_file():
            raise InputError("scene file not found", file=str(path))
        data = read_yaml(p)
        data = {} if data is None else data
        source, base = str(path), p.resolve().parent
        if not isinstance(data, dict):
            raise InputError("a scene file must be a mapping", file=source, expected="YAML mapping")
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    if material is not None:
        data.setdefault("drop", {})["material"] = str(Path(material).resolve())
    apply_overrides(data, overrides or {})
    return scene_from_dict(data, source, base)


def apply_overrides(data: dict, overrides: dict) -> dict:
    """Set dotted keys in a scene mapping, in place: ``drop.velocity``, ``geometry``, and deeper ones
    such as ``physics.mechanics.cfl`` or ``physics.dissipation.alpha``.  An option set under a preset's
    mapping that the scene does not give (``physics.mechanics``) keeps the preset's other defaults
    (eos, balsara), less those of a kind the scene names by itself; a kind given by its bare name
    (``dissipation: riemann``) becomes ``{model: riemann}`` before an option of it is set."""
    for key, val in overrides.items():
        parts = key.split(".")
        node = data
        for depth, name in enumerate(parts[:-1]):
            nxt = node.get(name)
            if isinstance(nxt, str) and depth == 1 and parts[0] == "physics":
                nxt = {"model": nxt}
            elif not isinstance(nxt, dict):
                nxt = {}
            else:
                nxt = dict(nxt)
            node[name] = nxt
            node = nxt
        node[parts[-1]] = val
    return data      # the preset's other mechanics options are added by PhysicsSpec (_default_mechanics)


def resolve_material(sc: Scene, which: str):
    spec = getattr(sc, which)
    p = Path(spec.material)
    for cand in ((p,) if p.is_absolute() else (Path(sc.base_dir) / p, MATERIALS_DIR / p)):
        if cand.is_file():
            return load_material(cand)
    raise InputError(f"material file '{spec.material}' not found (looked beside the scene and in {MATERIALS_DIR})",
                     file=sc.source, key=f"{which}.material")


def _half_width(sc: Scene) -> float:
    """The substrate block's half width as laid out, m: a whole number of spacings, symmetric."""
    return float(np.round(0.5 * sc.substrate.width / sc.dx) * sc.dx)


def positions(sc: Scene):
    """Particle centres of the substrate and the drop for the scene's geometry; (x, is_drop)."""
    from .particles import lattice
    check_memory(sc)               # a Scene made without scene_from_dict is checked here, before the lattice
    dim, dx = sc.dim, sc.dx
    R = 0.5 * sc.drop.diameter
    half = _half_width(sc)
    thick = np.round(sc.substrate.thickness / dx) * dx
    lat = dim - 1
    blk = lattice([-half] * lat + [-thick], [half] * lat + [0.0], dx)
    z0 = sc.drop.gap
    drop = lattice([-R] * lat + [z0], [R] * lat + [z0 + 2 * R], dx)
    centre = np.r_[np.zeros(lat), z0 + R]
    drop = drop[np.linalg.norm(drop - centre, axis=1) < R]
    if sc.geometry == "quarter":
        blk = blk[(blk[:, 0] > 0) & (blk[:, 1] > 0)]
        drop = drop[(drop[:, 0] > 0) & (drop[:, 1] > 0)]
    elif sc.geometry == "axisymmetric":          # the half-plane r = x > 0 of the 2D section
        blk = blk[blk[:, 0] > 0]
        drop = drop[drop[:, 0] > 0]
    x = np.concatenate([blk, drop])
    return x, np.r_[np.zeros(len(blk), bool), np.ones(len(drop), bool)], thick


def solid_parts(sc: Scene, x, is_drop, vol, melt, T0):
    """The initial temperatures with the drop's solid core and inclusions (``drop.solid_core``,
    ``drop.inclusions``) set below the melting point; ``vol`` the particles' volumes (rings in
    (r, z)), which the inclusions' volume fraction is counted in.  Inclusions are spheres (in 2D
    cylinders, in (r, z) rings) of the given diameter at uniformly random non-overlapping places
    wholly inside the drop, drawn from ``seed`` until the marked drop volume reaches the fraction."""
    d = sc.drop
    if d.solid_core is None and d.inclusions is None:
        return T0
    T0 = np.array(T0, float)
    dim, R = sc.dim, 0.5 * d.diameter
    centre = np.r_[np.zeros(dim - 1), d.gap + R]
    rel = x[:, :dim] - centre
    Tm = melt.melting_temperature
    for key, spec in (("drop.solid_core", d.solid_core), ("drop.inclusions", d.inclusions)):
        if spec is not None and Tm is not None and not spec.temperature < Tm:
            raise InputError(f"{spec.temperature:g} K is not below the drop's melting temperature {Tm:g} K, so "
                             "the part would be molten", file=sc.source, key=f"{key}.temperature",
                             expected=f"< {Tm:g} K", unit="K")
    if d.solid_core is not None:
        if not d.solid_core.radius < R:
            raise InputError("the core must lie inside the drop", file=sc.source, key="drop.solid_core.radius",
                             expected=f"< {R:.4g} m (the drop's radius)", unit="m")
        T0[is_drop & (np.linalg.norm(rel, axis=1) < d.solid_core.radius)] = d.solid_core.temperature
    inc = d.inclusions
    if inc is not None:
        a = 0.5 * inc.diameter
        if inc.diameter < 2 * sc.dx or a > 0.5 * R:
            raise InputError("an inclusion must span at least two particle spacings and fit the drop",
                             file=sc.source, key="drop.inclusions.diameter",
                             expected=f"{2 * sc.dx:.3g} m to {R:.3g} m at this resolution", unit="m")
        rng = np.random.default_rng(inc.seed)
        # candidate centres in the drop's simulated part (a quarter, a half-plane in (r, z), or whole)
        lo = np.where(np.arange(dim) < dim - 1, 0.0 if sc.geometry in ("quarter", "axisymmetric") else -1.0, -1.0)
        target = inc.volume_fraction * vol[is_drop].sum()
        mark = np.zeros(len(x), bool)
        centres, placed, tries = [], 0.0, 0
        while placed < target:
            tries += 1
            if tries > 20000:
                raise InputError(f"could not place non-overlapping inclusions to {inc.volume_fraction:g} of the "
                                 "drop's volume", file=sc.source, key="drop.inclusions.volume_fraction",
                                 expected="a smaller fraction or smaller inclusions")
            c = rng.uniform(lo, 1.0) * (R - a)
            if np.linalg.norm(c) > R - a or any(np.linalg.norm(c - q) < 2 * a for q in centres):
                continue
            centres.append(c)
            new = is_drop & ~mark & (np.linalg.norm(rel - c, axis=1) < a)
            mark |= new
            placed += vol[new].sum()
        T0[mark] = np.minimum(T0[mark], inc.temperature)
    return T0


def _geometry(sc: Scene, dom):
    """The scene's geometry object (sphv.geometry): (r, z) rings, or Cartesian with the quarter's planes."""
    from .boundaries import Symmetry
    from .registry import REGISTRY
    if sc.geometry == "axisymmetric":
        return REGISTRY.get("geometry", "axisymmetric")(dom)
    sym = [Symmetry(0, 0.0, "lo"), Symmetry(1, 0.0, "lo")] if sc.geometry == "quarter" else []
    return REGISTRY.get("geometry", "cartesian")(sc.dim, dom, sym)


def scene_eos(sc: Scene):
    """The scene's equation of state: the one named under physics, else the seed preset's option."""
    from .registry import REGISTRY
    if sc.physics.eos is not None:
        return REGISTRY.from_spec("eos", sc.physics.eos, source=sc.source, key="physics.eos")
    return REGISTRY.plugin("eos", sc.physics.mechanics.get("eos", "linear")).obj()


def _check_sigma(sc: Scene, steel):
    """A scene with surface tension needs the drop material's sigma: without it the force would be zero
    and the run would go on silently without surface tension."""
    if sc.physics.surface_tension is not None and not getattr(steel, "surface_tension", None):
        raise InputError("the scene's surface tension needs the melt's surface tension, and the drop's material "
                         "file gives none", file=steel.source, key="surface_tension",
                         expected="the melt's sigma (e.g. 1.8 N/m), or physics.surface_tension: null in the scene",
                         unit="N/m")


def build(sc: Scene):
    """Particles, modules and solver keyword arguments for a scene (nothing is run)."""
    from .neighbours import Domain
    from .particles import make_particles
    from .registry import REGISTRY
    steel, sub = resolve_material(sc, "drop"), resolve_material(sc, "substrate")
    _check_sigma(sc, steel)
    if sub.melting_temperature is not None and sc.substrate.temperature >= sub.melting_temperature:
        raise InputError(f"{sc.substrate.temperature:g} K is at or above the substrate's melting temperature "
                         f"{sub.melting_temperature:g} K", file=sc.source, key="substrate.temperature", unit="K")
    dim, dx = sc.dim, sc.dx
    x, is_drop, thick = positions(sc)
    mat = np.where(is_drop, 0, 1).astype(np.int32)
    dom = Domain.open()
    geometry = _geometry(sc, dom)
    # the geometry's particle volume: dx^dim, or the ring's 2 pi r dx^2 (ring masses)
    vol = np.broadcast_to(geometry.particle_volume(x, dx), (len(x),))
    T0 = solid_parts(sc, x, is_drop, vol, steel, np.where(is_drop, sc.drop.temperature, sc.substrate.temperature))
    p = make_particles(x, vol, [steel, sub], mat, T0, dim)
    p["v"] = np.zeros((p.n, 3))
    p["v"][is_drop, dim - 1] = -sc.drop.velocity
    kern = REGISTRY.get("kernel", sc.physics.kernel)
    h = kern.h_factor * dx
    sub_spec = sc.substrate
    clamp = np.zeros(len(x), bool)
    if sub_spec.bottom == "fixed":
        clamp |= x[:, dim - 1] < -thick + kern.support * h
    below = np.zeros(len(x), bool)
    if sub_spec.mechanical_depth is not None:        # the substrate moves only near the impact
        below = (~is_drop) & (x[:, dim - 1] < -sub_spec.mechanical_depth)
        clamp |= below
    if sub_spec.mechanical_radius is not None:
        clamp |= np.linalg.norm(x[:, :dim - 1], axis=1) > sub_spec.mechanical_radius
    if clamp.any():
        p["fixed"] = (~is_drop) & clamp
    interface = sub_spec.mechanical_interface != "clamped"
    if interface:        # below the interface: thermal only, and to the mechanics not there (a free surface)
        p["thermal_only"] = below
    springs = "viscous-spring" in (sub_spec.bottom, sub_spec.mechanical_interface)
    if sub_spec.bottom in ("absorbing", "viscous-spring") or interface:
        from .boundaries import absorbing_layer, elastic_wave_speeds
        # the dashpots over the mechanical substrate's lowest rows: above the bottom, or above the interface
        depth = sub_spec.mechanical_depth if interface else thick
        g = absorbing_layer(x, -depth, dx, dim - 1, *elastic_wave_speeds(sub, scene_eos(sc)),
                            rows=sub_spec.absorbing_rows)
        g[is_drop | below] = 0.0
        p["absorb"] = g
        if springs:      # and their springs on the same rows, with the static stiffness of the iron below
            p["anchor"], p["x_anchor"] = _springs(sc, x, -depth, dx, dim, sub, is_drop | below)
    if sub_spec.sides == "absorbing":
        p["absorb"] = (p["absorb"] if "absorb" in p.fields else 0.0) + _absorbing_sides(sc, x, dx, dim, sub,
                                                                                         is_drop | below)
    mech = REGISTRY.plugin("mechanics", "seed")
    kinds = {kind: REGISTRY.from_spec(kind, getattr(sc.physics, kind), source=sc.source, key=f"physics.{kind}")
             for kind in PRESET_OPTIONS if getattr(sc.physics, kind) is not None}
    kinds = {{"density": "density_model", "eos": "eos_model"}.get(k, k): v for k, v in kinds.items()}
    modules = [mech.obj(kern, h, dim, dom, [steel, sub], **kinds,
                        **mech.options(sc.physics.mechanics, source=sc.source, key="physics.mechanics"))]
    if sc.physics.thermal:
        th = REGISTRY.plugin("thermal", sc.physics.thermal)
        modules.append(th.obj(kern, h, dim, dom, **th.options(sc.physics.thermal_options, source=sc.source,
                                                                 key="physics.thermal_options")))
    kw = dict(kernel=kern, h=h, domain=dom, integrator=sc.physics.integrator, phase=sc.physics.phase,
              geometry=geometry)
    return p, modules, kw, (steel, sub)


def _absorbing_sides(sc, x, dx, dim, sub, off):
    """The absorbing layers of the block's outer side faces, x_a = +-half for each lateral axis a (in
    a quarter and in (r, z) only the + faces: the others are symmetry planes or the axis), summed
    where they meet; none on the particles ``off``."""
    from .boundaries import absorbing_layer, elastic_wave_speeds
    half = _half_width(sc)
    one_sided = sc.geometry in ("quarter", "axisymmetric")
    cp, cs = elastic_wave_speeds(sub, scene_eos(sc))
    g = np.zeros((len(x), 3))
    for a in range(dim - 1):
        for plane, facing in ((half, -1), (-half, 1))[:1 if one_sided else 2]:
            g += absorbing_layer(x, plane, dx, a, cp, cs, rows=sc.substrate.absorbing_rows, facing=facing)
    g[off] = 0.0
    return g


def _springs(sc, x, at, dx, dim, sub, off):
    """The viscous-spring boundary's spring rates (n, 3), 1/s^2, and rest positions (n, 3), m, on the
    plane ``x[dim - 1] = at`` below the substrate's surface (at 0): Boussinesq's normal stiffness for
    a load on the impact axis, Liu et al.'s tangential one (sphv.boundaries.boussinesq_stiffness);
    none on the particles ``off`` (the drop, the thermal-only iron)."""
    from .boundaries import boussinesq_stiffness, poisson_ratio, spring_layer
    eos = scene_eos(sc)
    G = float(sub.shear_modulus or 0.0)
    r = np.abs(x[:, 0]) if sc.geometry == "axisymmetric" else np.linalg.norm(x[:, :2], axis=1)
    kn, kt = boussinesq_stiffness(r, -at, G, poisson_ratio(sub, eos))
    kappa = spring_layer(x, at, dx, dim - 1, kn, kt, sub.density, rows=sc.substrate.absorbing_rows)
    kappa[off] = 0.0
    rest = np.zeros((len(x), 3))
    rest[:, :dim] = x
    return kappa, rest


def explain(sc: Scene) -> dict:
    """The resolved scene in SI plus estimates: particle counts, time step, impact time, cost."""
    from .registry import REGISTRY
    steel, sub = resolve_material(sc, "drop"), resolve_material(sc, "substrate")
    _check_sigma(sc, steel)
    x, is_drop, _ = positions(sc)
    kern = REGISTRY.get("kernel", sc.physics.kernel)
    h = kern.h_factor * sc.dx
    # the reference sound speed of each material from the scene's own EOS (which names a missing constant)
    eos = scene_eos(sc)
    c = max(float(eos.sound_speed(m, m.density)) for m in (steel, sub))
    cfl = REGISTRY.plugin("mechanics", "seed").options(sc.physics.mechanics)["cfl"]
    dt = cfl * h / (c + sc.drop.velocity)
    if sc.geometry == "axisymmetric":      # the axis limit: half the step beside the axis (Mechanics.stable_dt_parts)
        dt *= 0.5
    # the impact stage's length in D0 / V, measured (150 m/s, 2026-12-16): quarter 3D 1.1-1.6 (2.1 with a
    # thermal-only substrate below 2 um), (r, z) 1.3, 2D plane strain 2.6-3.1 (a cylinder spreads longer)
    taus = 3.0 if sc.geometry == "2d" else 1.5
    t_imp = min(sc.stop.max_time, taus * sc.drop.diameter / sc.drop.velocity)
    evals = REGISTRY.get("integrator", sc.physics.integrator).evaluations
    n = len(x)
    # measured throughput of the full thermo-mechanical step on this 2-core machine (sphv bench mechanics),
    # scaled by the neighbour count of the kernel: a rough guide only
    nbr = {2: np.pi, 3: 4.0 / 3.0 * np.pi}[sc.dim] * (kern.support * kern.h_factor * 1.2) ** sc.dim
    rate = 6.0e5 * 113.0 / nbr if sc.dim == 3 else 6.0e5 * 113.0 / nbr / 2
    mem = scene_memory(sc)
    solid = 0.0
    if sc.drop.solid_core is not None or sc.drop.inclusions is not None:
        from .neighbours import Domain
        vol = np.broadcast_to(_geometry(sc, Domain.open()).particle_volume(x, sc.dx), (n,))
        T = solid_parts(sc, x, is_drop, vol, steel, np.full(n, sc.drop.temperature))
        solid = float(vol[is_drop & (T < sc.drop.temperature)].sum() / vol[is_drop].sum())
    from .stability import scene_warnings
    return {"scene": sc.model_dump(exclude={"base_dir"}), "dx_m": sc.dx, "h_m": h, "particles": n,
            "initial_solid_fraction": solid, "warnings": scene_warnings(sc),
            "memory_estimate_bytes": mem["peak_bytes"], "memory_bytes_per_particle": mem["bytes_per_particle"],
            "drop_particles": int(is_drop.sum()), "substrate_particles": int((~is_drop).sum()),
            "time_step_s": dt, "impact_time_estimate_s": t_imp, "steps_estimate": int(t_imp / dt),
            "cost_estimate_s": n * t_imp / dt * evals / rate,
            "reynolds": steel.density * sc.drop.velocity * sc.drop.diameter / (steel.viscosity or np.inf)}
