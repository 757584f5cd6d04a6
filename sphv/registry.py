"""The plug-in registry: every physics module is registered by *kind* and *name*, and scenes select it
by name from YAML.

    from sphv.registry import register, Param

    @register("thermal", "pairwise", params=[Param("eta", 0.1, "h", "regularisation of 1/r^2")])
    class Pairwise: ...

Kinds used by sphv: ``kernel``, ``eos``, ``dissipation``, ``density``, ``constitutive``, ``viscosity``,
``regularisation``, ``surface_tension``, ``mechanics`` (the ``seed`` preset over those),
``thermal``, ``phase``, ``integrator``, ``geometry``, and ``case``: the verification cases, which register from the ``verification`` package when the
harness loads them (``verification.harness.load_cases``); the core never imports the harness.  A third-party package adds plug-ins by naming a module in the
entry-point group ``sphv.plugins`` of its own ``pyproject.toml``::

    [project.entry-points."sphv.plugins"]
    myeos = "mypackage.eos"        # importing it runs its @register decorators

An unknown name raises :class:`~sphv.errors.UnknownPluginError`, which lists what is registered.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from typing import Any, Callable

from .errors import InputError, UnknownPluginError

#: sphv's own plug-in modules, imported on first look-up.
BUILTIN_MODULES = (
    "sphv.kernels",
    "sphv.integrators",
    "sphv.phase",
    "sphv.eos",
    "sphv.dissipation",
    "sphv.regularisation",
    "sphv.surface_tension",
    "sphv.geometry",
    "sphv.mechanics.solid",
    "sphv.mechanics.kinds",
    "sphv.thermal.pairwise",
    "sphv.thermal.seed",
)
ENTRY_POINT_GROUP = "sphv.plugins"


_KINDS = ("bool", "int", "float", "str")


def _num(x) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


@dataclass(frozen=True)
class Param:
    """One parameter of a plug-in: name, default, unit ("1" for dimensionless), meaning, and what
    values it admits, declared where the parameter is::

        Param("alpha", 1.0, "1", "linear artificial viscosity", low=0.0, why="...")
        Param("cfl", 0.3, "1", "Courant number", low=0.0, low_open=True, high=1.0, why="...")
        Param("density", "continuity", "1", "...", choices=("continuity", "summation"))
        Param("melt_min_pressure", None, "Pa", "...", kind="float", optional=True, high=0.0)

    ``kind``: "bool", "int", "float" or "str" (default: the type of ``default``).  ``low`` /
    ``high``: bounds of a number, closed unless ``low_open`` / ``high_open``.  ``choices``: the
    admissible strings of a "str" parameter; for a number, named values admitted besides the range
    (``bulk_modulus: material``).  ``optional``: None (YAML ``null``) is admitted (it switches the
    feature off).  ``why``: the reason for the range, quoted when a value is refused.
    :meth:`check` validates one value; :meth:`Plugin.options` checks every given option with it.
    """

    name: str
    default: Any
    unit: str = "1"
    doc: str = ""
    kind: str | None = None
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple = ()
    optional: bool = False
    why: str = ""

    def __post_init__(self):
        if self.kind is None:
            d = self.default
            kind = "bool" if isinstance(d, bool) else "int" if isinstance(d, int) else \
                "float" if isinstance(d, float) else "str" if isinstance(d, str) else None
            if kind is None:
                raise ValueError(f"Param {self.name!r}: give kind= (the default {d!r} does not say)")
            object.__setattr__(self, "kind", kind)
        if self.kind not in _KINDS:
            raise ValueError(f"Param {self.name!r}: kind {self.kind!r} is not one of {', '.join(_KINDS)}")
        if (self.low is not None or self.high is not None) and self.kind not in ("int", "float"):
            raise ValueError(f"Param {self.name!r}: a {self.kind} parameter has no numeric range")
        object.__setattr__(self, "choices", tuple(self.choices))
        problem = self._problem(self.default)          # a declaration that refuses its own default is a bug
        if problem is not None:
            raise ValueError(f"Param {self.name!r}: the default {self.default!r} is not admissible ({problem[0]})")

    # -- what is admitted, in words ------------------------------------------------------------------
    def range_text(self) -> str:
        """The numeric range alone: '>= 0', '> 0 and <= 1', '' when unbounded."""
        parts = []
        if self.low is not None:
            parts.append(f"{'>' if self.low_open else '>='} {_num(self.low)}")
        if self.high is not None:
            parts.append(f"{'<' if self.high_open else '<='} {_num(self.high)}")
        return " and ".join(parts)

    def expected(self) -> str:
        """What the parameter admits, e.g. 'a number > 0 and <= 1', 'one of plain, differenced'."""
        if self.kind == "bool":
            text = "true or false"
        elif self.kind == "str":
            text = "one of " + ", ".join(self.choices) if self.choices else "a name (text)"
        else:
            rng = self.range_text()
            text = ("an integer" if self.kind == "int" else "a finite number") + (f" {rng}" if rng else "")
            if self.choices:
                text = " or ".join(repr(c) for c in self.choices) + " or " + text
        if self.optional:
            text += " or null (off)"
        return text

    # -- validation ----------------------------------------------------------------------------------
    def _problem(self, v):
        """None if ``v`` is admissible, else (what is wrong, whether it is a range problem)."""
        import math

        import numpy as np
        if v is None:
            return None if self.optional else ("got null (nothing)", False)
        if self.choices and isinstance(v, str):
            if v in self.choices:
                return None
            if self.kind == "str":
                return (f"got {v!r}, which is not one of its choices", False)
        if self.kind == "bool":
            return None if isinstance(v, (bool, np.bool_)) else (f"got {v!r} ({_type(v)}), not true or false", False)
        if self.kind == "str":
            return None if isinstance(v, str) else (f"got {v!r} ({_type(v)}), not text", False)
        if isinstance(v, (bool, np.bool_)):
            return (f"got {v!r} (a boolean), not a number", False)
        if self.kind == "int" and not isinstance(v, (int, np.integer)):
            return (f"got {v!r} ({_type(v)}), not an integer", False)
        if not isinstance(v, (int, float, np.integer, np.floating)):
            hint = ""
            if isinstance(v, str):
                try:
                    float(v)
                    mant, e, ex = v.strip().lower().partition("e")
                    if e:       # YAML 1.1 floats need a decimal point and a signed exponent: 1.0e+9
                        fixed = f"{mant if '.' in mant else mant + '.0'}e{ex if ex[:1] in '+-' else '+' + ex}"
                        why = "an exponent needs a decimal point and a sign"
                    else:
                        fixed, why = f"{float(v)!r}", "quoted"
                    hint = f"; YAML reads {v} as text ({why}): write {fixed}"
                except ValueError:
                    pass
            return (f"got {v!r} ({_type(v)}), not a number{hint}", False)
        x = float(v)
        if not math.isfinite(x):
            return (f"got {v!r}, which is not finite", False)
        if self.low is not None and (x < self.low or (self.low_open and x == self.low)):
            return (f"got {_num(v)}, below its range", True)
        if self.high is not None and (x > self.high or (self.high_open and x == self.high)):
            return (f"got {_num(v)}, above its range", True)
        return None

    def check(self, v, *, owner: str = "", source: str | None = None, key: str | None = None):
        """``v`` if admissible, else an InputError naming ``source`` (the file), ``key`` (default: the
        parameter's name), what was expected and the unit."""
        problem = self._problem(v)
        if problem is None:
            return v
        msg, is_range = problem
        head = f"{owner} option '{self.name}'" if owner else f"option '{self.name}'"
        if is_range and self.why:
            msg += f": {self.why}"
        raise InputError(f"{head}: {msg}", file=source, key=key or self.name, expected=self.expected(),
                         unit=self.unit)


def _type(v) -> str:
    return {str: "text", bool: "a boolean", int: "an integer", float: "a number", list: "a list",
            dict: "a mapping"}.get(type(v), type(v).__name__)


@dataclass
class Plugin:
    kind: str
    name: str
    obj: Any
    params: tuple[Param, ...] = ()
    doc: str = ""
    module: str = ""

    def options(self, given: dict | None, *, source: str | None = None, key: str | None = None) -> dict:
        """Defaults updated by ``given``, each given value checked against its :class:`Param` (type,
        finiteness, range, choices).  An unknown option or a refused value is an InputError naming
        ``source`` (the file) and the key, dotted under ``key`` when given (``physics.mechanics``
        -> ``physics.mechanics.alpha``)."""
        out = {p.name: p.default for p in self.params}
        decl = {p.name: p for p in self.params}
        if given is not None and not isinstance(given, dict):
            raise InputError(f"the options of {self.kind} '{self.name}' must be a mapping of option to value, "
                             f"got {given!r}", file=source, key=key, expected="a mapping (option: value)")
        owner = f"{self.kind} '{self.name}'"
        for k, v in (given or {}).items():
            full = f"{key}.{k}" if key else str(k)
            if k not in out:
                known = ", ".join(out) or "none"
                raise InputError(f"{owner} has no option '{k}'; its options are {known}", file=source, key=full)
            out[k] = decl[k].check(v, owner=owner, source=source, key=full)
        return out


def _narrower(want, got) -> str | None:
    """How the signature ``got`` fails to take a call made as ``want`` declares it, or None: fewer positional
    parameters (without ``*args``), an extra one without a default, or a keyword-only one missing (without
    ``**kwargs``)."""
    import inspect
    P = inspect.Parameter
    pos = (P.POSITIONAL_ONLY, P.POSITIONAL_OR_KEYWORD)
    want_pos = [q for q in want.parameters.values() if q.kind in pos]
    got_pos = [q for q in got.parameters.values() if q.kind in pos]
    kinds = {q.kind for q in got.parameters.values()}
    if len(got_pos) < len(want_pos) and P.VAR_POSITIONAL not in kinds:
        return f"does not accept '{want_pos[len(got_pos)].name}' (positional {len(got_pos)})"
    extra = [q for q in got_pos[len(want_pos):] if q.default is q.empty]
    if extra:
        return f"requires '{extra[0].name}', which the solver does not pass"
    missing = [q.name for q in want.parameters.values() if q.kind == P.KEYWORD_ONLY and q.name not in got.parameters]
    if missing and P.VAR_KEYWORD not in kinds:
        return f"does not accept the keyword '{missing[0]}'"
    return None


def check_protocol(kind: str, name: str, obj) -> None:
    """A plug-in class that overrides a public method of a base class must take every call the solver makes as
    the nearest base declares it (the same positional arguments, extra ones defaulted, the base's keywords):
    a narrower override would fail only at the first step of a run.  Checked when the plug-in registers, so
    the mismatch is named at import (kind, name, method, parameter)."""
    import inspect
    if not inspect.isclass(obj):
        return
    for attr, impl in vars(obj).items():
        if attr.startswith("_") or not callable(impl):
            continue
        base = next((b for b in obj.__mro__[1:-1] if callable(vars(b).get(attr))), None)
        if base is None:
            continue
        try:
            want, got = inspect.signature(vars(base)[attr]), inspect.signature(impl)
        except (TypeError, ValueError):         # a builtin without a signature: nothing to compare
            continue
        problem = _narrower(want, got)
        if problem:
            raise TypeError(f"{kind} '{name}': {obj.__name__}.{attr}{got} {problem}, where "
                            f"{base.__name__}.{attr}{want} is what the solver calls")


@dataclass
class Registry:
    plugins: dict[str, dict[str, Plugin]] = field(default_factory=dict)
    loaded: bool = False

    def register(self, kind: str, name: str, *, params=(), doc: str | None = None) -> Callable:
        def deco(obj):
            check_protocol(kind, name, obj)
            table = self.plugins.setdefault(kind, {})
            if name in table and table[name].obj is not obj:
                raise ValueError(f"{kind} '{name}' is registered twice ({table[name].module} and {obj.__module__})")
            text = doc if doc is not None else (obj.__doc__ or "").strip().split("\n\n")[0]
            table[name] = Plugin(kind, name, obj, tuple(params), " ".join(text.split()), obj.__module__)
            return obj
        return deco

    def load(self) -> None:
        if self.loaded:
            return
        self.loaded = True
        for mod in BUILTIN_MODULES:
            importlib.import_module(mod)
        for ep in entry_points(group=ENTRY_POINT_GROUP):
            ep.load()

    def kinds(self) -> list[str]:
        self.load()
        return sorted(self.plugins)

    def names(self, kind: str) -> list[str]:
        self.load()
        return sorted(self.plugins.get(kind, {}))

    def plugin(self, kind: str, name: str, *, source: str | None = None, key: str | None = None) -> Plugin:
        self.load()
        if kind not in self.plugins:
            raise UnknownPluginError(f"no plug-ins of kind '{kind}'; kinds are " + ", ".join(sorted(self.plugins)),
                                     file=source, key=key)
        table = self.plugins[kind]
        if name not in table:
            raise UnknownPluginError(f"unknown {kind} '{name}'; registered {kind} names are " + ", ".join(sorted(table)),
                                     file=source, key=key)
        return table[name]

    def get(self, kind: str, name: str, **kw) -> Any:
        return self.plugin(kind, name, **kw).obj

    def from_spec(self, kind: str, spec, *, source: str | None = None, key: str | None = None) -> Any:
        """A plug-in instance from a scene's ``{model: NAME, option: value, ...}`` (every option checked
        against its Param), or its bare ``NAME`` (the defaults)."""
        if isinstance(spec, str):
            spec = {"model": spec}
        if not isinstance(spec, dict) or "model" not in spec:
            raise InputError(f"a {kind} must be given as a mapping with its model's name and options",
                             file=source, key=key, expected="{model: NAME, option: value, ...} (sphv list " + kind + ")")
        opts = dict(spec)
        name = opts.pop("model")
        plug = self.plugin(kind, str(name), source=source, key=f"{key}.model" if key else "model")
        return plug.obj(**plug.options(opts, source=source, key=key))


#: The default registry. Plug-ins are code, not run state: a run is described by its YAML alone.
REGISTRY = Registry()
register = REGISTRY.register
get = REGISTRY.get
plugin = REGISTRY.plugin
names = REGISTRY.names
kinds = REGISTRY.kinds
