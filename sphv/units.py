"""Units: every dimensional value in a YAML file carries its unit (``7.87 g/cm^3``); sphv converts it
to SI with pint once, at load time, and works in plain SI floats from then on.
"""
from __future__ import annotations

import math

import pint

#: The one pint registry sphv uses (pint wants one per application).
ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
ureg.formatter.default_format = "~P"


def to_si(value, unit: str) -> float:
    """Convert ``value`` (a string such as ``"84 J/g"`` or a pint Quantity) to a float in ``unit``.

    Raises ``ValueError`` with a readable message when the value has no unit, the wrong dimension,
    or is not finite.  ``unit`` is the SI unit the caller wants, e.g. ``"J/kg"``.
    """
    target = ureg.Unit(unit)
    if isinstance(value, bool):
        raise ValueError(f"got {value!r}, not a quantity")
    if isinstance(value, (int, float)):
        if target.dimensionless:
            q = ureg.Quantity(float(value))
        else:
            raise ValueError(f"got the bare number {value!r}; write the unit too, e.g. '{value} {unit}'")
    elif isinstance(value, str):
        try:
            q = ureg.Quantity(value.strip())
        except Exception as exc:  # pint raises several types for unparsable strings
            raise ValueError(f"cannot read {value!r} as a quantity ({type(exc).__name__})") from None
        if not isinstance(q, pint.Quantity):
            q = ureg.Quantity(float(q))
    elif isinstance(value, pint.Quantity):
        q = value
    else:
        raise ValueError(f"got {value!r} of type {type(value).__name__}, not a quantity")
    if q.dimensionality != target.dimensionality:
        have = "dimensionless" if q.dimensionless else f"{q.units:~P}"
        raise ValueError(f"got {value!r} ({have}, dimension {q.dimensionality}), which is not convertible to {unit}")
    out = float(q.to(target).magnitude)
    if not math.isfinite(out):
        raise ValueError(f"got {value!r}, which is not finite")
    return out
