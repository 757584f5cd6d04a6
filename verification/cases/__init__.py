"""Verification cases, one module per physics area; importing them registers them (kind ``case``)."""
from . import conduction, fem_contact, fem_stefan, mechanics, plate, stefan  # noqa: F401
