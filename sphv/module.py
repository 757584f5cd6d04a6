"""The module protocol: what a physics module (a conduction scheme, the mechanics) declares and
does, with every hook present, so the solver never probes for one.

    class MyModule(Module):
        reads = ("x", "m", "rho", "T")        # fields it needs
        writes = ("dedt",)                     # fields it sets (allocated fields count as writes)
        evolves = (("e", "dedt"),)             # (field, rate) pairs the integrator advances

        def prepare(self, p, nl): ...          # after each neighbour build
        def compute(self, p, nl): ...          # the rates of the current state
        def stable_dt_parts(self, p, nl):      # each of its time-step limits, by name (s)
            return {"conduction": ...}

``optional_reads``: fields the module uses when the scene has them (the liquid fraction of a phase
model, clamped particles): the solver sets ``present`` (field -> bool) once, after allocation, from
the particles' fields, the phase model's and the modules' writes, so a module branches on what the
scene declared, never on a field's presence during a run.

The other hooks default to doing nothing: ``allocate(p)`` (create the fields it writes),
``fuse(modules)`` (take over another module's pair loop; that module's ``fused`` becomes True),
``post_step(p, dt)`` (corrections after the integrator's step), ``state()`` / ``set_state(s)``
(what an exact restart needs besides the fields: by default the attributes named in ``carried``, the
values a module derives from the run so far or from the state at allocation, which a restart's
allocation would derive anew from a different state; tests/test_restart_state.py compares every
attribute of every module and sub-plug-in after a restart).  ``carries_momentum``: the module owns the kinetic energy
(``kinetic_energy(p)``; ``surface_energy(p)``, the surface energy gained since the start; ``spring_energy(p)``,
the energy held in a viscous-spring boundary's springs; ``radiated_energy()``, the energy carried out through
an absorbing boundary: Solver.total_energy sums them); at most one does.  ``dt_refresh``: how often a costly time-step bound is
re-evaluated (the solver sets 10 when particles move).  ``geometry``: the scene's geometry object
(sphv.geometry), set by the solver before ``allocate``; volumes and masses come from it.
``geometries``: the geometries (their registered names) the module supports; the solver refuses a
scene whose geometry a module does not support, naming the module (nothing falls back silently).
"""
from __future__ import annotations

import numpy as np


class Module:
    reads: tuple = ()
    optional_reads: tuple = ()
    writes: tuple = ()
    evolves: tuple = (("e", "dedt"),)
    carries_momentum = False
    fused = False
    dt_refresh = 1
    geometry = None
    geometries: tuple = ("cartesian",)
    present: dict = {}
    carried: tuple = ("dt_refresh",)       # the solver sets it from the run's steps (stable_dt)

    def has(self, field: str) -> bool:
        """Whether an optional read is provided in this scene (``present``, set by the solver)."""
        if field not in self.optional_reads:
            raise KeyError(f"{type(self).__name__} asks for '{field}', which is not one of its optional_reads")
        return bool(self.present.get(field, False))

    def volume(self, p):
        """Volumes of the real particles from the geometry (m / rho when none is set)."""
        if self.geometry is None:
            return p.m[:p.n_real] / p.rho[:p.n_real]
        return self.geometry.volume(p)

    def allocate(self, p) -> None:
        pass

    def fuse(self, modules) -> None:
        pass

    def prepare(self, p, nl) -> None:
        pass

    def compute(self, p, nl) -> None:
        raise NotImplementedError(f"{type(self).__name__}.compute")

    def stable_dt_parts(self, p, nl) -> dict:
        raise NotImplementedError(f"{type(self).__name__}.stable_dt_parts")

    def stable_dt(self, p, nl) -> float:
        return min(self.stable_dt_parts(p, nl).values())

    def post_step(self, p, dt) -> None:
        pass

    def state(self) -> dict:
        return carried_state(self)

    def set_state(self, state: dict) -> None:
        restore_carried(self, state)

    def kinetic_energy(self, p) -> float:
        return 0.0

    def surface_energy(self, p) -> float:
        """Surface energy gained since the start, J (a momentum-carrying module with surface tension)."""
        return 0.0


def carried_state(obj) -> dict:
    """The attributes ``obj.carried`` names, as JSON values (a checkpoint keeps module state as JSON,
    whose floats round-trip exactly; numpy scalars become Python numbers, arrays lists)."""
    out = {}
    for a in getattr(obj, "carried", ()):
        v = getattr(obj, a)
        out[a] = v.tolist() if hasattr(v, "tolist") else v
    return out


def restore_carried(obj, state: dict) -> None:
    """Set the attributes ``obj.carried`` names from a :func:`carried_state` (an array attribute again
    as an array of its dtype); a name the state lacks (an older checkpoint) keeps its value."""
    for a in getattr(obj, "carried", ()):
        if a in state:
            old = getattr(obj, a, None)
            setattr(obj, a, np.asarray(state[a], dtype=old.dtype) if isinstance(old, np.ndarray) else state[a])
