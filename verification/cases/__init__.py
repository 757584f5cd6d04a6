"""Verification cases, one module per physics area; importing them registers them (kind ``case``).

Every module of this package is imported (``pkgutil``), so a new case is a new file here with its
``@register("case", NAME)`` function: nothing else to edit.
"""
import importlib
import pkgutil

for _m in sorted(m.name for m in pkgutil.iter_modules(__path__)):
    importlib.import_module(f"{__name__}.{_m}")
