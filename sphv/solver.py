"""The solver: assembles the modules a scene names, checks what they read and write, and steps.

A module (thermal scheme now; EOS, stress, ... later) has ``reads``, ``writes``, ``prepare(p, nl)``
(geometry-dependent set-up after each neighbour rebuild), ``compute(p, nl)`` (fills its writes for
the real particles) and ``stable_dt(p, nl)`` (the limit it owns).  The solver runs only the modules
it was given: a conduction scene runs one pair loop a step and nothing else.
"""
from __future__ import annotations

import time as _time
from dataclasses import dataclass, field

import numpy as np

from . import neighbours
from .boundaries import Wall, add_ghosts, add_mirrors, sync_mirrors, update_scalar
from .errors import InputError, SimulationError
from .module import Module
from .particles import Particles
from .registry import REGISTRY

#: when particles move, a costly time-step bound is re-evaluated at each neighbour rebuild and every
#: DT_REFRESH-th step; only at the rebuilds while it lies FAR_BOUND times above the step (Solver.stable_dt)
DT_REFRESH, FAR_BOUND, DT_REFRESH_FAR = 10, 20.0, 10 ** 9


@dataclass
class RunStats:
    steps: int = 0
    evaluations: int = 0
    t: float = 0.0
    dt: float = 0.0
    wall_s: float = 0.0
    neighbour_s: float = 0.0
    history: list = field(default_factory=list)
    reflections: int = 0


class Solver:
    """Explicit SPH solver over one particle set.

    ``modules``: objects with the module protocol, run in order each evaluation; each lists in
    ``evolves`` the (field, rate) pairs it contributes (rates of one field add), and may have
    ``post_step(p, dt)`` (corrections after a step, such as the plastic return).
    ``frozen``: fields held at their initial values (prescribed kinematics: ``("v",)`` moves the
    particles with their initial velocities, a homogeneous deformation for an affine field).
    ``skin``: neighbour lists reach (1 + skin) times the kernel support and are rebuilt when a
    particle has moved more than half the skin since the last build (nothing moves: never).
    ``symmetry``: :class:`~sphv.boundaries.Symmetry` planes for moving particles (mirror ghosts
    re-created at each rebuild, refreshed at each evaluation).  ``geometry``: a geometry object
    (sphv.geometry; default: Cartesian in the particles' dimension with these planes as its
    mirrors): its weights, its source terms after the modules' sweeps, its mirrors; every module
    gets it as ``module.geometry``.
    ``restart``: a :meth:`state` dictionary: the solver resumes exactly where that state was taken
    (same neighbour lists, rates, counters and energy reference), so a resumed run matches an
    uninterrupted one bit for bit.
    """

    def __init__(self, particles: Particles, modules, *, kernel, h, domain=None, walls=(),
                 integrator="euler", phase="none", phase_options=None, skin=0.2, frozen=(),
                 symmetry=(), restart=None, geometry=None, guards=None):
        from .guards import Guards
        self.guards = guards if guards is not None else Guards()
        self.kernel, self.h = kernel, float(h)
        self.domain = domain or neighbours.Domain.open()
        self.skin = float(skin)
        self.radius = kernel.support * self.h
        self.walls = list(walls)
        if geometry is None:
            from .geometry import Cartesian
            geometry = Cartesian(particles.dim, self.domain, symmetry)
        elif symmetry:
            raise InputError("give the symmetry planes to the geometry (its mirrors), not to the solver as well")
        self.geometry = geometry
        self.symmetry = list(geometry.mirrors)
        if self.walls and self.symmetry:
            raise InputError("a scene has either mirror-ghost walls (fixed particles) or symmetry planes, not both")
        self.p = add_ghosts(particles, self.walls, self.radius) if self.walls else particles.copy()
        self.modules = list(modules)
        for mod in self.modules:
            if not isinstance(mod, Module):
                raise TypeError(f"{type(mod).__name__} is not a sphv.module.Module (the module protocol)")
            gname = getattr(geometry, "name", "cartesian")
            if gname not in mod.geometries:
                raise InputError(f"the {type(mod).__name__} module does not support the {gname} geometry "
                                 f"(it supports: {', '.join(mod.geometries)})", key="geometry",
                                 expected=" or ".join(mod.geometries))
        if sum(mod.carries_momentum for mod in self.modules) > 1:
            raise InputError("two modules carry the momentum (two mechanics modules in one scene)")
        for mod in self.modules:           # a module may take over another's pair loop (fused sweeps),
            mod.fused = False              # within this solver only (a module object may be reused)
        for mod in self.modules:
            mod.fuse(self.modules)
        self.integrator = REGISTRY.get("integrator", integrator)() if isinstance(integrator, str) else integrator
        if isinstance(phase, str):
            plug = REGISTRY.plugin("phase", phase)
            self.phase = plug.obj(particles.materials, **plug.options(phase_options))
        else:
            self.phase = phase
        self.evolve = [pair for mod in modules for pair in mod.evolves if pair[0] not in frozen]
        # the integrator's rates that are not themselves evolved: outputs of an evaluation, written at the
        # real rows and never read at a ghost's, so the mirror sync leaves them out
        self._rates_only = frozenset(r for _, r in self.evolve) - {y for y, _ in self.evolve}
        self.stats = RunStats()
        if "e" not in self.p.fields:          # a new run: energy from the initial temperature
            self.phase.energy(self.p, self.p["f"] if "f" in self.p else 1.0)
        self._allocated = {}               # fields a module allocates count as its writes
        for mod in self.modules:
            mod.geometry = self.geometry
            before = set(self.p.fields)
            mod.allocate(self.p)
            self._allocated[id(mod)] = tuple(f for f in self.p.fields if f not in before)
        provided = set(self.p.fields) | set(self.phase.writes) | {f for mod in self.modules for f in mod.writes}
        for mod in self.modules:
            mod.present = {f: f in provided for f in mod.optional_reads}
        self._check()
        if self.moves:                      # modules whose time-step bound costs a pair loop may reuse it
            for mod in self.modules:
                mod.dt_refresh = DT_REFRESH
        self._mech = next((m for m in self.modules if m.carries_momentum), None)
        if restart is None:
            self.rebuild()
            self.evaluate(self.p)
            self.E0 = self.total_energy()
            self.KE0 = self._mech.kinetic_energy(self.p) if self._mech is not None else 0.0
        else:                       # the saved rates belong to the saved state: no re-evaluation
            self.rebuild(x_at=restart["x_built"])
            # what the modules prepared at that build from the then state (M_lap from the then rho)
            nr = self.p.n_real
            for k, v in restart["fields"].items():
                self.p.fields[k][:nr] = v
            if self.symmetry:
                sync_mirrors(self.p)
            elif self.p.ghosts is not None and "M_lap" in self.p:
                self.p["M_lap"][nr:] = self.p["M_lap"][self.p.ghosts.src]
            st = restart["stats"]
            self.stats = RunStats(st["steps"], st["evaluations"], st["t"], st["dt"], st["wall_s"], st["neighbour_s"],
                                  list(st["history"]), st.get("reflections", 0))
            self.E0, self.KE0 = restart["E0"], restart["KE0"]
            for mod, ms in zip(self.modules, restart["modules"]):
                mod.set_state(ms)
            g = restart.get("guards", {})
            self.guards.dt0 = g.get("dt0", self.guards.dt0)
            self.guards.median_neighbours = g.get("median_neighbours", self.guards.median_neighbours)

    def state(self) -> dict:
        """Everything a restart needs besides the scene: the real particles' fields (rates included),
        the positions of the last neighbour build, counters, the energy reference, module state."""
        nr = self.p.n_real
        st = self.stats
        return {"fields": {k: v[:nr].copy() for k, v in self.p.fields.items()},
                "x_built": None if self._x_built is None else self._x_built.copy(),
                "stats": {"steps": st.steps, "evaluations": st.evaluations, "t": st.t, "dt": st.dt,
                          "wall_s": st.wall_s, "neighbour_s": st.neighbour_s, "history": list(st.history),
                          "reflections": st.reflections},
                "E0": self.E0, "KE0": self.KE0,
                "modules": [mod.state() for mod in self.modules],
                "guards": {"dt0": self.guards.dt0, "median_neighbours": self.guards.median_neighbours}}

    def _check(self):
        """Every field a module reads exists or is written before it; no field has two writers (the
        fields a module allocates count as its writes)."""
        allocated = {f for fs in self._allocated.values() for f in fs}
        have = set(self.p.fields) - allocated
        writer = {}
        for mod in [self.phase, *self.modules]:
            name = type(mod).__name__
            for f in mod.reads:
                if f not in have and f not in writer:
                    raise InputError(f"module {name} reads field '{f}', which no particle array or earlier module provides")
            for f in dict.fromkeys((*mod.writes, *self._allocated.get(id(mod), ()))):
                if f in writer:
                    raise InputError(f"field '{f}' is written by both {writer[f]} and {name}")
                writer[f] = name
        for y, r in self.evolve:
            if y not in have and y not in writer:
                raise InputError(f"the integrator evolves '{y}', which the particles do not have")
            if r not in writer and r not in have:
                raise InputError(f"the integrator needs the rate '{r}', which no module writes")
        if self.walls and self.moves:
            raise InputError("mirror-ghost walls (a temperature boundary) are built for fixed particles; for moving "
                             "particles use symmetry planes (sphv.boundaries.Symmetry) or clamped particles")

    @property
    def moves(self) -> bool:
        return any(y == "x" for y, _ in self.evolve)

    def rebuild(self, x_at=None):
        """New neighbour lists (and mirror ghosts) for the current positions, or, on a restart, for
        the real positions ``x_at`` of the last build, so the lists and the geometry the modules
        prepare are the ones the interrupted run had."""
        t0 = _time.perf_counter()
        reach = self.radius * (1.0 + self.skin) if self.moves else self.radius
        nr = self.p.n_real
        x_now = None
        if x_at is not None:
            x_now = self.p.fields["x"][:nr].copy()
            self.p.fields["x"][:nr] = x_at
        self._guard_extent(reach)
        if self.symmetry:
            add_mirrors(self.p, self.symmetry, reach)
        # the pair geometry of a 1D or 2D run uses its in-plane coordinates only (sphv.pairs), so the
        # lists do too: out-of-plane motion (a transverse shear wave) does not move particles apart
        dim = self.geometry.dim
        self.nl = neighbours.build(self.p.x if dim == 3 else self.p.x[:, :dim], reach, self.domain, self.p.n_real)
        self._x_built = self.p.real("x").copy() if self.moves else None
        self._nl_cut = self._x_cut = None
        if x_now is None and self.moves:
            self.guards.check_neighbours(self, self.nl)
        for mod in self.modules:
            mod.prepare(self.p, self.nl)
        if x_now is not None:
            self.p.fields["x"][:nr] = x_now
            if self.symmetry:
                sync_mirrors(self.p, ("x",))
        self.stats.neighbour_s += _time.perf_counter() - t0

    def evaluate(self, p):
        self.phase.update(p)
        if self.symmetry:
            sync_mirrors(p, skip=self._rates_only)
        update_scalar(p, "T", True)
        if self.phase.changes_k:
            update_scalar(p, "k", False)
        if p.ghosts is not None and p.ghosts.n and "kirchhoff" in self.phase.writes and not self.symmetry:
            self.phase.potential(p, p.n_real)     # wall ghosts: u of their (wall-rule) temperature
        nl = self.nl_now(p)
        for mod in self.modules:
            mod.compute(p, nl)
        self.geometry.source_terms(p)
        self.stats.evaluations += 1

    def nl_now(self, p=None):
        """The neighbour lists the evaluations sweep: the rebuild's lists (support plus skin) cut to
        (1 + CUT_SKIN) times the kernel's support (sphv.neighbours.within), and cut again once a
        particle has moved half the inner skin since the last cut; or the rebuild's lists themselves
        when nothing moves.  Every pair within the support is in it, and a pair beyond adds an exact
        zero, so the sums are the rebuild lists' sums bit for bit, over 1.04^3 / 1.2^3 = 0.65 of the
        candidates in 3D (0.75 in 2D), at one cheap pass over the pairs every few steps."""
        if self._x_built is None or self.skin <= 0.0:
            return self.nl
        p = self.p if p is None else p
        x = p.fields["x"][:p.n_real]
        if self._nl_cut is not None and self._x_cut.shape == x.shape:
            moved = neighbours.max_displacement(x, self._x_cut)
            if moved <= 0.5 * neighbours.CUT_SKIN * self.radius / np.sqrt(3.0):
                return self._nl_cut
        self._nl_cut = neighbours.within(self.nl, p.x, self.radius * (1.0 + min(neighbours.CUT_SKIN, self.skin)),
                                         self.geometry.box)
        self._x_cut = x.copy()
        return self._nl_cut

    def _module_limits(self):
        """(module, {limit name: dt}) for every module (each names its own, ``stable_dt_parts(p, nl)``)."""
        return [(mod, mod.stable_dt_parts(self.p, self.nl)) for mod in self.modules]

    def stable_dt_parts(self) -> dict:
        """Every time-step limit of every module, s: {"Module: limit": dt}."""
        return {f"{type(mod).__name__}: {name}": float(dt) for mod, parts in self._module_limits()
                for name, dt in parts.items()}

    def stable_dt(self) -> float:
        """The smallest of every module's limits, s.  A module with a costly bound (``dt_refresh`` > 1: the
        conduction's Gershgorin row sums, a pair loop) that lies FAR_BOUND times above the step is asked
        again only at the next neighbour rebuild instead of every tenth step: within one build the
        particles move less than half the list's skin, which cannot bring a bound down by that factor
        (the impact stage's conduction bound is ~500 acoustic steps; its refresh cost 2-4 % of a run)."""
        per = [(mod, min(float(v) for v in d.values())) for mod, d in self._module_limits() if d]
        dt = min((low for _, low in per), default=np.inf)
        if self.moves:
            for mod, low in per:
                if mod.dt_refresh > 1:
                    mod.dt_refresh = DT_REFRESH_FAR if low > FAR_BOUND * dt else DT_REFRESH
        return dt

    def binding_limit(self) -> tuple[str, float]:
        """The limit that sets the time step now, and its value (s)."""
        parts = self.stable_dt_parts()
        name = min(parts, key=parts.get)
        return name, parts[name]

    def energy(self) -> float:
        """Internal energy of the real particles, J (sum m e)."""
        return float(np.sum(self.p.real("m") * self.p.real("e")))

    def total_energy(self) -> float:
        """Kinetic plus internal (thermal, latent, stored elastic) energy of the real particles, plus the
        surface energy gained since the start (a surface-tension model's, sphv.surface_tension), the
        energy stored in a viscous-spring boundary's springs and the energy radiated out through an
        absorbing boundary, J (per unit length in 2D).  Fixed particles
        do no work (v = 0), so it is invariant."""
        if self._mech is None:
            return self.energy()
        return (self._mech.kinetic_energy(self.p) + self.energy() + self._mech.surface_energy(self.p)
                + self._mech.spring_energy(self.p) + self._mech.radiated_energy())

    def energy_error(self) -> float:
        """The relative total-energy error of the seed's eqs. (13)-(14): (E - E0) / KE0, the change of
        kinetic + internal energy since the start as a fraction of the initial kinetic energy (of the
        initial internal energy when nothing moved at the start)."""
        ref = self.KE0 if self.KE0 > 0 else abs(self.E0)
        return (self.total_energy() - self.E0) / ref if ref > 0 else 0.0

    def run(self, t_end: float, dt: float | None = None, callback=None, check_every: int = 50):
        """Step to ``t_end`` (s). The last step is shortened to land on it.  ``callback(solver)`` runs
        after every step; a true return value stops the run there (a stop criterion)."""
        dt_auto = dt is None
        dt_max = self.stable_dt() if dt_auto else float(dt)
        if dt_auto:
            self.guards.check_step(self, dt_max)
        elif not np.isfinite(dt_max) or dt_max <= 0:
            raise InputError(f"the time step must be a positive number, not {dt}", key="dt", unit="s")
        t0 = _time.perf_counter()
        st = self.stats
        while st.t < t_end * (1 - 1e-14):
            dt = min(dt_max, t_end - st.t)
            self.step(dt)
            st.t += dt
            st.steps += 1
            st.dt = dt
            if self.moves and dt_auto:
                # a blow-up: a NaN step would end the loop silently (t + NaN is not < t_end)
                dt_max = self.stable_dt()
                self.guards.check_step(self, dt_max)
            elif self.guards.box is not None:
                self.guards.check_step(self, dt_max)
            if st.steps % check_every == 0 or st.t >= t_end * (1 - 1e-14):
                self.guards.check_state(self)
                st.history.append({"step": st.steps, "t": st.t, "dt": dt, "energy_error": self.energy_error()})
            if callback is not None and callback(self):
                break
        st.wall_s += _time.perf_counter() - t0
        return self.p

    def step(self, dt):
        """One step: integrate, apply the modules' post-step corrections, rebuild the neighbour
        lists if particles have moved far enough, and evaluate the rates of the new state."""
        self.integrator.step(self.p, self.evolve, dt, self.evaluate)
        for mod in self.modules:
            mod.post_step(self.p, dt)
        if self.symmetry and self.moves:
            self._reflect()
        if self._x_built is not None:
            moved = neighbours.max_displacement(self.p.real("x"), self._x_built)
            if moved > 0.5 * self.skin * self.radius / np.sqrt(3.0):
                self.rebuild()
        self.evaluate(self.p)

    def _reflect(self):
        """A mirror plane repels only as much as the stress does: a melt in tension is pulled towards
        its image and can cross.  A real particle found behind a plane is reflected back (position
        and normal velocity, specularly: its kinetic energy is kept), so the symmetric system stays
        symmetric.  The count is kept in ``stats.reflections``."""
        x = self.p.real("x")
        v = self.p.real("v") if self._mech is not None else None
        for pl in self.symmetry:
            d = x[:, pl.axis] - pl.position
            wrong = d < 0 if pl.side == "lo" else d > 0
            if wrong.any():
                x[wrong, pl.axis] = 2.0 * pl.position - x[wrong, pl.axis]
                if v is not None:
                    v[wrong, pl.axis] *= -1.0
                self.stats.reflections += int(wrong.sum())

    def _guard_extent(self, reach):
        """Before a cell list is built: finite positions, and a bounding box that does not need
        vastly more cells than there are particles (a blow-up flings particles far away)."""
        x = self.p.real("x")
        bad = ~np.isfinite(x).all(axis=1)
        st = self.stats
        if bad.any():
            raise SimulationError("a particle position is not finite", step=st.steps, time=st.t,
                                  particle=int(np.flatnonzero(bad)[0]))
        if len(x) == 0:
            return
        ext = (x.max(axis=0) - x.min(axis=0)) / reach + 1.0
        if np.prod(ext[:self.p.dim]) > 1e3 * len(x) + 1e7:
            far = int(np.argmax(np.abs(x - np.median(x, axis=0)).max(axis=1)))
            raise SimulationError(f"particles spread over {np.prod(ext[:self.p.dim]):.3g} neighbour cells (a blow-up?); "
                                  f"the farthest is at {x[far, :self.p.dim]} m", step=st.steps, time=st.t, particle=far)

    def _culprit(self):
        """A real particle whose state no time step can follow (non-positive density, non-finite sound
        speed or pressure), or None."""
        for name, bad in (("rho", lambda a: ~(a > 0)), ("cs", lambda a: ~np.isfinite(a)), ("P", lambda a: ~np.isfinite(a))):
            if name in self.p.fields:
                hit = np.flatnonzero(bad(self.p.real(name)))
                if hit.size:
                    return int(hit[0])
        return None

    def _fastest(self):
        """The real particle with the largest acceleration (where a collapsing step is bound), or None."""
        if "dvdt" not in self.p.fields or self.p.n_real == 0:
            return None
        a = np.linalg.norm(self.p.real("dvdt"), axis=1)
        return int(np.argmax(np.nan_to_num(a, nan=np.inf)))

    def _check_finite(self):
        """The state guards (sphv.guards: finite fields, physical density), e.g. before a checkpoint."""
        self.guards.check_state(self)


def thermal_solver(particles, *, scheme="pairwise", options=None, kernel="cubic", h, domain=None,
                   walls=(), integrator="euler", phase="none", phase_options=None, geometry=None) -> Solver:
    """A conduction-only solver: one thermal scheme, nothing else (``geometry``: sphv.geometry, default
    Cartesian)."""
    kern = REGISTRY.get("kernel", kernel) if isinstance(kernel, str) else kernel
    plug = REGISTRY.plugin("thermal", scheme)
    opts = plug.options(options)
    dom = domain or neighbours.Domain.open()
    mod = plug.obj(kern, h, particles.dim, dom, **opts)
    return Solver(particles, [mod], kernel=kern, h=h, domain=dom, walls=walls, integrator=integrator,
                  phase=phase, phase_options=phase_options, geometry=geometry)


__all__ = ["Solver", "thermal_solver", "Wall"]
