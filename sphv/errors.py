"""Error types that the command line turns into one clear message and exit code 2.

`InputError` is for anything a user wrote (a YAML file, a command-line value): it names the file,
the key, what was expected and the unit.  `SimulationError` is for a run that blows up: it names the
step, the time and the particle.
"""
from __future__ import annotations


class SphvError(Exception):
    """Base class of the errors sphv reports without a traceback."""

    exit_code = 1


class InputError(SphvError):
    """Bad user input. Rendered as ``FILE: KEY: MESSAGE (expected ..., unit ...)``."""

    exit_code = 2

    def __init__(self, message: str, *, file: str | None = None, key: str | None = None,
                 expected: str | None = None, unit: str | None = None):
        self.file, self.key, self.expected, self.unit = file, key, expected, unit
        self.detail = message
        parts = []
        if file:
            parts.append(str(file))
        if key:
            parts.append(f"key '{key}'")
        head = ": ".join(parts)
        tail = []
        if expected:
            tail.append(f"expected {expected}")
        if unit:
            tail.append(f"unit {unit}")
        msg = f"{head}: {message}" if head else message
        if tail:
            msg += " (" + ", ".join(tail) + ")"
        super().__init__(msg)


class UnknownPluginError(InputError):
    """A plug-in name that is not registered; the message lists the registered names."""


class SimulationError(SphvError):
    """A run that cannot go on (NaN, time-step collapse...). Names step, time and particle."""

    exit_code = 3

    def __init__(self, message: str, *, step: int | None = None, time: float | None = None,
                 particle: int | None = None):
        self.step, self.time, self.particle = step, time, particle
        where = []
        if step is not None:
            where.append(f"step {step}")
        if time is not None:
            where.append(f"t = {time:.6e} s")
        if particle is not None:
            where.append(f"particle {particle}")
        super().__init__(f"{message} at " + ", ".join(where) if where else message)
