"""The plug-in registry: every physics module is registered by *kind* and *name*, and scenes select it
by name from YAML.

    from sphv.registry import register, Param

    @register("thermal", "pairwise", params=[Param("eta", 0.1, "h", "regularisation of 1/r^2")])
    class Pairwise: ...

Kinds used by sphv: ``kernel``, ``eos``, ``constitutive``, ``thermal``, ``phase``, ``integrator``
and ``case`` (verification cases).  A third-party package adds plug-ins by naming a module in the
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
    "sphv.mechanics.solid",
    "sphv.thermal.pairwise",
    "sphv.thermal.seed",
    "verification.cases",
)
ENTRY_POINT_GROUP = "sphv.plugins"


@dataclass(frozen=True)
class Param:
    """One parameter of a plug-in: name, default, unit ("1" for dimensionless), meaning."""

    name: str
    default: Any
    unit: str = "1"
    doc: str = ""


@dataclass
class Plugin:
    kind: str
    name: str
    obj: Any
    params: tuple[Param, ...] = ()
    doc: str = ""
    module: str = ""

    def options(self, given: dict | None, *, source: str | None = None) -> dict:
        """Defaults updated by ``given``; an unknown option is an InputError naming the known ones."""
        out = {p.name: p.default for p in self.params}
        for k, v in (given or {}).items():
            if k not in out:
                known = ", ".join(out) or "none"
                raise InputError(f"{self.kind} '{self.name}' has no option '{k}'; its options are {known}",
                                 file=source, key=k)
            out[k] = v
        return out


@dataclass
class Registry:
    plugins: dict[str, dict[str, Plugin]] = field(default_factory=dict)
    loaded: bool = False

    def register(self, kind: str, name: str, *, params=(), doc: str | None = None) -> Callable:
        def deco(obj):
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


#: The default registry. Plug-ins are code, not run state: a run is described by its YAML alone.
REGISTRY = Registry()
register = REGISTRY.register
get = REGISTRY.get
plugin = REGISTRY.plugin
names = REGISTRY.names
kinds = REGISTRY.kinds
