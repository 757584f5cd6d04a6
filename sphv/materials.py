"""Material files: YAML with units in the values, converted to SI and validated.

A material file is a flat mapping of property names to quantities (``density: 7.87 g/cm^3``) plus
free text (``name``, ``description``) and a ``references`` mapping of property name to citation.
The table ``PROPERTIES`` below is the schema: the SI unit of each key, whether it is required, and
what it means.  Loading converts every value to SI with pint and checks it with pydantic; any
problem raises one :class:`~sphv.errors.InputError` naming the file, the key and the expected unit.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import ConfigDict, Field, ValidationError, create_model, field_validator

from .errors import InputError
from .inputs import read_yaml
from .units import to_si


@dataclass(frozen=True)
class Property:
    unit: str
    required: bool
    doc: str
    positive: bool = True


#: The schema of a material file: key -> SI unit, required?, meaning.
PROPERTIES: dict[str, Property] = {
    "density": Property("kg/m^3", True, "reference (solid) density rho0"),
    "heat_capacity": Property("J/(kg*K)", True, "specific heat capacity c_p of the solid"),
    "conductivity": Property("W/(m*K)", True, "thermal conductivity lambda of the solid"),
    "heat_capacity_liquid": Property("J/(kg*K)", False, "c_p of the melt (default: heat_capacity)"),
    "conductivity_liquid": Property("W/(m*K)", False, "lambda of the melt (default: conductivity)"),
    "melting_temperature": Property("K", False, "melting temperature T_m"),
    "latent_heat": Property("J/kg", False, "latent heat of fusion L"),
    "viscosity": Property("Pa*s", False, "dynamic viscosity of the melt mu"),
    "youngs_modulus": Property("Pa", False, "Young's modulus E"),
    "shear_modulus": Property("Pa", False, "shear modulus G"),
    "yield_stress": Property("Pa", False, "(dynamic) yield stress Y0 of the solid"),
    "surface_tension": Property("N/m", False, "surface tension of the melt sigma"),
    "jc_hardening": Property("Pa", False, "Johnson-Cook B: strain hardening (A is yield_stress)"),
    "jc_hardening_exponent": Property("1", False, "Johnson-Cook n"),
    "jc_rate": Property("1", False, "Johnson-Cook C: strain-rate sensitivity"),
    "jc_reference_strain_rate": Property("1/s", False, "Johnson-Cook reference strain rate (default 1 /s)"),
    "jc_softening": Property("1", False, "Johnson-Cook m: thermal softening exponent"),
    "jc_reference_temperature": Property("K", False, "Johnson-Cook reference (room) temperature T0 (default 300 K)"),
    "bulk_modulus": Property("Pa", False, "bulk modulus K (linear EOS; default E G / (3 (3G - E)))"),
    "sound_speed": Property("m/s", False, "bulk sound speed c0 (Hugoniot intercept; Tait reference)"),
    "hugoniot_slope": Property("1", False, "slope s of the linear U_s = c0 + s u_p Hugoniot"),
    "gruneisen": Property("1", False, "Gruneisen coefficient Gamma0"),
}


def _quantity_validator(key: str, prop: Property):
    def check(cls, v):
        if v is None:
            return v
        out = to_si(v, prop.unit)
        if prop.positive and not out > 0.0:
            raise ValueError(f"got {v!r}; must be positive")
        return out
    return field_validator(key, mode="before")(classmethod(check))


def _build_model():
    fields: dict[str, Any] = {
        "name": (str, Field(...)),
        "description": (str, ""),
        "references": (dict[str, str], Field(default_factory=dict)),
    }
    validators = {}
    for key, prop in PROPERTIES.items():
        fields[key] = (float, Field(...)) if prop.required else (float | None, None)
        validators[f"_check_{key}"] = _quantity_validator(key, prop)
    return create_model("MaterialModel", __config__=ConfigDict(extra="forbid"),
                        __validators__=validators, **fields)


MaterialModel = _build_model()


class Material:
    """A validated material: attributes are SI floats (``mat.density`` in kg/m^3) or None."""

    def __init__(self, model, source: str = "<dict>"):
        self._model = model
        self.source = source

    def __getattr__(self, key):
        if key.startswith("_"):
            raise AttributeError(key)
        return getattr(self._model, key)

    @property
    def diffusivity(self) -> float:
        """Thermal diffusivity of the solid, m^2/s."""
        return self.conductivity / (self.density * self.heat_capacity)

    def value(self, key: str) -> float:
        """A property that must be present, else an InputError naming the file and key."""
        v = getattr(self._model, key)
        if v is None:
            p = PROPERTIES[key]
            raise InputError("this material has no value for it, but the scene needs one",
                             file=self.source, key=key, expected=p.doc, unit=p.unit)
        return v

    def with_values(self, **overrides) -> "Material":
        """A copy with some properties replaced by SI floats, e.g. an inviscid melt for a verification
        case: ``melt.with_values(viscosity=0.0)``.  An unknown key is an InputError."""
        bad = [k for k in overrides if k not in PROPERTIES]
        if bad:
            raise InputError("not a material property", file=self.source, key=", ".join(bad),
                             expected="one of " + ", ".join(PROPERTIES))
        return Material(self._model.model_copy(update={k: float(v) for k, v in overrides.items()}), self.source)

    def resolved(self) -> dict[str, tuple[float | None, str]]:
        """key -> (SI value, SI unit), for `sphv explain`."""
        return {k: (getattr(self._model, k), p.unit) for k, p in PROPERTIES.items()}

    def __repr__(self):
        return f"Material({self.name!r} from {self.source})"


def material_from_dict(data: dict, source: str = "<dict>") -> Material:
    if not isinstance(data, dict):
        raise InputError("a material file must be a mapping of keys to values", file=source,
                         expected="YAML mapping")
    try:
        model = MaterialModel.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(p) for p in err["loc"]) or None
        prop = PROPERTIES.get(key) if key else None
        kind = err["type"]
        if kind == "missing":
            msg = "required key is missing"
        elif kind == "extra_forbidden":
            msg = "unknown key; known keys are " + ", ".join(["name", "description", "references", *PROPERTIES])
        else:
            msg = err["msg"].removeprefix("Value error, ")
        raise InputError(msg, file=source, key=key,
                         expected=prop.doc if prop else None, unit=prop.unit if prop else None) from None
    return Material(model, source)


def load_material(path: str | Path) -> Material:
    """Read, convert and validate a material YAML file."""
    path = Path(path)
    return material_from_dict(read_yaml(path), str(path))
