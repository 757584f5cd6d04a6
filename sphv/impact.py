"""``sphv run``: the drop-impact and crystallization study, end to end.

Two stages, each paying only for the physics it needs:

1. *impact*: full thermo-mechanics (EOS, viscous melt, elastic-plastic solid, conduction, phase
   change) with the acoustic time step, until the fastest particle attached to the substrate is
   slower than ``stop.max_speed`` (the seed's 50 m/s) and than half the impact speed (the seed's
   criterion at its slowest case, 100 m/s: without it a drop at or below 50 m/s "stops" as soon
   as the first compression wave has crossed it), or ``stop.max_time``;
2. *thermal* (optional): conduction and phase change only, positions frozen, with the diffusion time
   step, until every attached drop particle has crystallized or ``thermal_stage.max_time``.

Outputs in the run folder: ``particles.pvd`` + ``frames/*.vtu`` (ParaView), ``checkpoint.npz``
(``sphv run --restart``), ``summary.json``, ``history.json`` and the figures ``cross_section.png``,
``energy.png``, ``spread.png``.  Ctrl-C writes a checkpoint and stops cleanly; a run that blows up
stops with the step, time and particle and keeps the last good checkpoint and the frames.
"""
from __future__ import annotations

import json
import signal
import time
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from .output import FrameWriter, load_checkpoint, save_checkpoint
from .particles import Particles
from .scene import Scene, build, explain, scene_from_dict, scene_to_dict
from .solver import Solver
from .splat import attached_mask, measures, particle_scale_kinetic

MEASURE_EVERY = 10          # steps between splat measures (connectivity, stop criterion) in the impact stage


def _shares(budget, ke0):
    """The budget's entries (J, nested mappings too) as fractions of the impact energy ke0 (J)."""
    if not budget or not ke0:
        return None
    return {k: (_shares(v, ke0) if isinstance(v, dict) else v / ke0) for k, v in budget.items()}


def budget_channels(sv) -> dict:
    """Where the impact energy is now, as fractions of it: the kinetic energy and each channel that
    takes it irreversibly so far (the pair dissipation's heat, plastic work, the melt's viscous heat,
    and where the scene has them the regularisation's correction, the surface energy and what an
    absorbing bottom radiated); besides, the part of the drop's kinetic energy at the particle scale
    (``kinetic_particle_scale_drop``: sphv.splat.particle_scale_kinetic), the motion a dissipation
    term damps.  The history keeps one per measure, so the budget is a time series
    (``energy.png``'s second panel)."""
    mech, ke0 = sv._mech, sv.KE0
    if mech is None or not ke0:
        return {}
    b = mech.budget
    out = {"kinetic": mech.kinetic_energy(sv.p) / ke0,
           "pair_dissipation": b.get(mech.dissipation.budget_key, 0.0) / ke0,
           "plastic": b.get("plastic_J", 0.0) / ke0, "viscous": b.get("viscous_J", 0.0) / ke0}
    if "regularisation_J" in b:
        out["regularisation"] = b["regularisation_J"] / ke0
    if mech.surface_tension.active:
        out["surface"] = mech.surface_energy(sv.p) / ke0
    if "radiated_J" in b:
        out["radiated"] = b["radiated_J"] / ke0
    if mech.has("anchor"):           # a viscous-spring boundary's stored energy (it returns it)
        out["spring"] = mech.spring_energy(sv.p) / ke0
    p, nr = sv.p, sv.p.n_real
    nl = getattr(mech, "_nl", None)
    if nl is not None:               # the drop's particle-scale kinetic energy (within 2 h; sphv.splat)
        e = particle_scale_kinetic(p.x[:, :sv.geometry.dim], p["v"], p.m, p.mat, nl.off, nl.nbr, nr, 2.0 * sv.h)
        out["kinetic_particle_scale_drop"] = float(np.sum(e[p.mat[:nr] == 0])) / ke0
    # the two maps' split by material (the scene's 0: drop, 1: substrate)
    heat, work = (np.bincount(p.mat[:nr], weights=p.m[:nr] * p[key][:nr], minlength=len(mech.names))
                  for key in ("q_diss", "w_plastic"))
    out["by_material"] = {name: {"pair_dissipation": float(heat[k]) / ke0, "plastic": float(work[k]) / ke0}
                          for k, name in enumerate(("drop", "substrate")[:len(mech.names)])}
    return out


def surface_energy_floor(sigma: float, diameter: float, volume: float, dim: int) -> float:
    """The least surface energy a drop can reach from its first shape, J: -sigma A0, A0 its free area at
    the start (a sphere's 6 V / D in 3D and (r, z), a circle's 4 V / D per unit depth in 2D; V the volume
    the scene simulates, so a quarter scene's quarter).  The capillary force books its work as surface
    energy, sigma (A - A0) with A >= 0 the free area now (the melt on the substrate is no free surface:
    the contact angle is 90 degrees), so a booked surface energy below this is a force that did work
    no surface could: the check that caught the half reading's defect in the (r, z) impact (docs/journal,
    "The half reading's impact defect")."""
    return -sigma * (2.0 * dim / diameter) * volume


def at_time(history, key, t):
    """``key``'s value in the run's history at time ``t`` (s), interpolated linearly between the two
    measures around it; None where the history does not reach ``t`` (a run stopped earlier) or the
    key is missing."""
    rows = [(h["t"], h[key]) for h in history if h.get(key) is not None]
    if not rows or t < rows[0][0] or t > rows[-1][0]:
        return None
    ts, vs = np.array(rows, dtype=float).T
    return float(np.interp(t, ts, vs))


#: the measures taken at a fixed moment after contact, which unlike the end of the impact stage (a speed criterion)
#: does not move with resolution: summary key -> (history key, the moment in units of tau = D0/V).  The largest
#: spread is reached when the stage stops; the spread at contact + D0/V is the one that converges.  Once a run's
#: history has passed a moment its measure is final (a ladder point still running contributes it: sphv.accuracy)
FIXED_MOMENT = {"crystallized_fraction_at_half_tau": ("crystallized_fraction", 0.5),
                "crystallized_fraction_at_tau": ("crystallized_fraction", 1.0),
                "crystallized_fraction_at_2tau": ("crystallized_fraction", 2.0),
                "spread_factor_rms_at_tau": ("spread_factor_rms", 1.0)}


def fixed_moments(history, tau: float, t_c: float, keys=None) -> dict:
    """The :data:`FIXED_MOMENT` measures (or those named in ``keys``) read from a run's history with
    :func:`at_time` (None where it does not reach the moment)."""
    return {k: at_time(history, FIXED_MOMENT[k][0], t_c + FIXED_MOMENT[k][1] * tau) for k in (keys or FIXED_MOMENT)}


def symmetry_break_time(history, limit=None):
    """The first time (s) at which a 3D splat's azimuthal asymmetry (sphv.splat) exceeds ``limit``
    (default sphv.splat.ASYMMETRY_BREAK), interpolated linearly between measures; None when it never does
    or the history has no such measure (a 2D or (r, z) scene)."""
    from .splat import ASYMMETRY_BREAK
    limit = ASYMMETRY_BREAK if limit is None else limit
    rows = [(h["t"], h["azimuthal_asymmetry"]) for h in history if h.get("azimuthal_asymmetry") is not None]
    for (t0, a0), (t1, a1) in zip(rows, rows[1:]):
        if a1 > limit >= a0:
            return float(t0 + (limit - a0) * (t1 - t0) / (a1 - a0))
    if rows and rows[0][1] > limit:
        return float(rows[0][0])
    return None


def _threads() -> int:
    """The numba threads the run's sweeps ran on (its wall times are of this many)."""
    import numba
    return int(numba.get_num_threads())


def impact_time_scale(sc) -> tuple[float, float]:
    """tau = D0 / V, s, the impact's own time scale, and the time of first contact, gap / V, s.
    A measure taken at contact + tau compares the same physical moment at every resolution, where the
    end of the impact stage (a speed criterion) moves with it."""
    V = float(sc.drop.velocity)
    return float(sc.drop.diameter) / V, float(sc.drop.gap) / V


def impact_stop_speed(sc) -> float:
    """The speed below which the impact stage ends, m/s: ``stop.max_speed`` (the seed's 50 m/s), or half
    the impact speed if that is lower.  The two agree at the seed's slowest case (100 m/s) and the
    seed's criterion binds above it; below it an absolute 50 m/s would be met by a 50 m/s drop as soon
    as its first compression wave had crossed it (8/D: after 30 steps, 1.6 ns, with 99 % of its
    kinetic energy left)."""
    return min(float(sc.stop.max_speed), 0.5 * float(sc.drop.velocity))


class Interrupted(Exception):
    """Ctrl-C during a run: a checkpoint was written."""

    exit_code = 130

    def __init__(self, checkpoint):
        self.checkpoint = checkpoint
        super().__init__(f"interrupted; checkpoint written to {checkpoint} (resume with sphv run --restart {checkpoint})")


@contextmanager
def _sigint_flag():
    """Turn Ctrl-C into a flag the step loop checks between steps (the state is then consistent)."""
    flag = {"hit": False}

    def handler(signum, frame):
        flag["hit"] = True
    try:
        old = signal.signal(signal.SIGINT, handler)
    except ValueError:                      # not the main thread
        old = None
    try:
        yield flag
    finally:
        if old is not None:
            signal.signal(signal.SIGINT, old)


class _Progress:
    def __init__(self, quiet, label, total):
        self.quiet = quiet
        self.bar = None
        if not quiet:
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn
            self.bar = Progress(TextColumn("[bold]{task.description}"), BarColumn(),
                                TextColumn("t {task.fields[t]} / {task.fields[T]}"),
                                TextColumn("dt {task.fields[dt]}"), TextColumn("|v|max {task.fields[v]}"),
                                TextColumn("dE {task.fields[dE]}"), TimeElapsedColumn(), TextColumn("ETA"),
                                TimeRemainingColumn(), transient=False)
            self.bar.start()
            self.task = self.bar.add_task(label, total=total, t="0", T=f"{total * 1e9:.0f} ns", dt="-", v="-", dE="-")

    def update(self, t, dt, vmax, de):
        if self.bar is not None:
            self.bar.update(self.task, completed=t, t=f"{t * 1e9:.1f} ns", dt=f"{dt:.2e} s",
                            v=f"{vmax:.0f} m/s", dE=f"{de:+.2e}")

    def close(self):
        if self.bar is not None:
            self.bar.stop()


class ImpactRun:
    """One scene's run in folder ``out``; :meth:`run` returns the summary."""

    def __init__(self, scene: Scene, out, *, quiet=False, echo=print, interrupt_at=None):
        self.sc, self.out, self.quiet, self.echo = scene, Path(out), quiet, echo
        self.interrupt_at = interrupt_at        # (stage, step): act as if Ctrl-C came then (tests)
        self.out.mkdir(parents=True, exist_ok=True)
        self.history = []
        self.stage = "impact"
        self.wall = {"impact": 0.0, "thermal": 0.0}
        self.next_frame = 0.0
        self.meta_extra = {}

    # ----------------------------------------------------------------------------------------------
    def _meta(self, writer):
        return {"scene": scene_to_dict(self.sc), "stage": self.stage, "frames": writer.frames, "history": self.history,
                "wall": self.wall, "next_frame": self.next_frame, **self.meta_extra}

    def _checkpoint(self, solver, writer):
        solver._check_finite()                  # never overwrite the last good checkpoint with a bad state
        return save_checkpoint(self.out / "checkpoint.npz", solver.state(), self._meta(writer))

    def _maybe_checkpoint(self, sv, writer, interrupted, bar, stage, wall):
        """Every ``checkpoint_every`` steps, and on Ctrl-C (then stop with :class:`Interrupted`)."""
        if sv.stats.steps % self.sc.output.checkpoint_every == 0 or interrupted:
            self.wall[stage] = wall
            ck = self._checkpoint(sv, writer)
            if interrupted:
                bar.close()
                raise Interrupted(ck)

    def run(self, restart=None) -> dict:
        sc = self.sc
        p, modules, kw, mats = build(sc)
        self.mats = mats
        # the simulated drop's volume at the material's density (masses do not change: a restart's too)
        self.drop_volume = float(np.sum(p.real("m")[p.real("mat") == 0])) / mats[0].density
        state = None
        if restart is not None:
            state, meta = restart
            self.stage, self.history, self.wall = meta["stage"], meta["history"], meta["wall"]
            self.next_frame, frames = meta["next_frame"], meta["frames"]
            self.meta_extra = {k: v for k, v in meta.items() if k not in ("scene", "stage", "frames", "history", "wall",
                                                                           "next_frame")}
        else:
            frames = []
            (self.out / "scene.json").write_text(json.dumps(explain(sc), indent=1, default=float))
        writer = FrameWriter(self.out, frames, sc.output.revolve)    # > 0 only in (r, z) (scene check)
        self.dx, self.dim = sc.dx, sc.dim
        if self.stage == "impact":
            if state is not None:
                p = Particles(sc.dim, state["fields"], len(state["fields"]["x"]), None, list(mats))
            solver = Solver(p, modules, restart=state, **kw)
            self._impact(solver, writer)
            state = None
            impact_p = solver.p
            self.impact_solver = solver
        else:
            impact_p = Particles(sc.dim, state["fields"], len(state["fields"]["x"]), None, list(mats))
            if self.stage == "thermal-start":      # checkpoint taken between the stages: a fresh thermal solver
                state = None
        if sc.thermal_stage.enabled and sc.physics.thermal:
            ts = self._thermal_solver(impact_p, modules, kw, state)
            self._thermal(ts, writer)
            final = ts
        else:
            final = getattr(self, "impact_solver", None)
        return self._summary(final, writer)

    # ----------------------------------------------------------------------------------------------
    def _impact(self, s: Solver, writer):
        sc = self.sc
        dim, dx = sc.dim, sc.dx
        is_drop = s.p.real("mat") == 0
        half = 0.5 * sc.substrate.width
        D = sc.drop.diameter
        box_lo = np.r_[[-half - 20 * D] * (dim - 1), -sc.substrate.thickness - 2 * D]
        box_hi = np.r_[[half + 20 * D] * (dim - 1), 20 * D]
        # the solver's guards (sphv.guards) watch the time step, the state and this box
        s.guards.box, s.guards.box_name = (box_lo, box_hi), "the domain (20 drop diameters around the substrate)"
        s.guards.dump_dir = self.out
        bar = _Progress(self.quiet, f"impact V={sc.drop.velocity:g} m/s", sc.stop.max_time)
        info = {"vmax": sc.drop.velocity, "dE": 0.0, "stop": None}
        stop_speed = impact_stop_speed(sc)
        tau, t_c = impact_time_scale(sc)
        moments = (t_c + 0.5 * tau, t_c + tau)
        t_start = time.perf_counter()
        wall0 = self.wall["impact"]

        def measure(sv):
            m, att = measures(sv.p, dim, dx, D, geometry=sv.geometry)
            m.update(t=sv.stats.t, step=sv.stats.steps, dt=sv.stats.dt, energy_error=sv.energy_error(),
                     ke_over_ke0=sv._mech.kinetic_energy(sv.p) / sv.KE0, stage="impact",
                     budget_share=budget_channels(sv))
            self.history.append(m)
            return m, att

        if not self.history:
            m, att = measure(s)
            writer.write(s.p, 0.0, att)
            self.next_frame = sc.output.frame_every

        with _sigint_flag() as sig:
            def cb(sv):
                st = sv.stats
                if self.interrupt_at == ("impact", st.steps):
                    sig["hit"] = True
                stop = False
                # a frame at the moments the figures show (contact + D0/(2V), + D0/V), at the step that reaches
                # one; written only (the history and the stop test keep their own steps: the same answers)
                if any(st.t - st.dt < tm <= st.t for tm in moments):
                    writer.write(sv.p, st.t, measures(sv.p, dim, dx, D, geometry=sv.geometry)[1])
                if st.steps % MEASURE_EVERY == 0 or st.t >= sc.stop.max_time * (1 - 1e-12) or sig["hit"]:
                    m, att = measure(sv)
                    info["vmax"], info["dE"] = m["max_speed_attached"], m["energy_error"]
                    bar.update(st.t, st.dt, info["vmax"], info["dE"])
                    if m["max_speed_attached"] < stop_speed and is_drop.any():
                        info["stop"] = "max_speed"
                        stop = True
                    if st.t >= self.next_frame or stop:
                        writer.write(sv.p, st.t, att)
                        while self.next_frame <= st.t:
                            self.next_frame += sc.output.frame_every
                self._maybe_checkpoint(sv, writer, sig["hit"], bar, "impact", wall0 + time.perf_counter() - t_start)
                return stop
            try:
                s.run(sc.stop.max_time, callback=cb)
            finally:
                bar.close()
                self.wall["impact"] = wall0 + time.perf_counter() - t_start
        if info["stop"] is None:
            m, att = measure(s)
            writer.write(s.p, s.stats.t, att)
            info["stop"] = "max_time"
        self.meta_extra["impact_stop"] = info["stop"]
        self.meta_extra["impact_steps"] = s.stats.steps
        self.meta_extra["impact_particle_steps_per_s"] = s.p.n_real * s.stats.steps / max(self.wall["impact"], 1e-9)
        self.meta_extra["impact_energy_budget"] = s._mech.energy_budget(s.p)
        self.meta_extra["impact_energy_J"] = s.KE0
        self.meta_extra["impact_time_s"] = s.stats.t
        self.meta_extra["symmetry_reflections"] = s.stats.reflections
        self.meta_extra["impact_summary"] = self._final_measures(s)
        if not self.quiet:
            self.echo(f"impact stage: stopped by {info['stop']} at t = {s.stats.t * 1e9:.1f} ns after {s.stats.steps} "
                      f"steps ({self.wall['impact']:.1f} s)")
        self.stage = "thermal-start"
        self.next_frame = s.stats.t + sc.thermal_stage.max_time / max(sc.output.thermal_frames, 1)
        self._checkpoint(s, writer)

    def _final_measures(self, s):
        m, _ = measures(s.p, self.dim, self.dx, self.sc.drop.diameter, geometry=s.geometry)
        return m

    # ----------------------------------------------------------------------------------------------
    def _thermal_solver(self, p_imp, modules, kw, state):
        nr = p_imp.n_real
        fields = {k: v[:nr].copy() for k, v in p_imp.fields.items()} if state is None else state["fields"]
        p = Particles(self.sc.dim, fields, nr, None, list(self.mats))
        thermal = [m for m in modules if not m.carries_momentum]
        kw = dict(kw)
        kw["integrator"] = "euler"          # conduction alone: forward Euler at its own stable step
        from .guards import Guards
        return Solver(p, thermal, restart=state, guards=Guards(dump_dir=self.out), **kw)

    def _thermal(self, s: Solver, writer):
        sc = self.sc
        tmax = sc.thermal_stage.max_time
        t_base = self.meta_extra.get("impact_time_s", 0.0)
        is_drop = s.p.real("mat") == 0
        att = attached_mask(s.p.real("x")[:, :sc.dim], is_drop, 1.5 * sc.dx)
        ad = att & is_drop
        every = tmax / max(sc.output.thermal_frames, 1)
        self.stage = "thermal"
        nxt = [self.next_frame - t_base]
        bar = _Progress(self.quiet, "thermal", tmax)
        t_start = time.perf_counter()
        wall0 = self.wall["thermal"]
        info = {"stop": "max_time"}
        with _sigint_flag() as sig:
            def cb(sv):
                st = sv.stats
                if self.interrupt_at == ("thermal", st.steps):
                    sig["hit"] = True
                liquid = sv.p.real("f")[ad].max() if ad.any() else 0.0
                stop = bool(liquid <= 0.0)
                if st.steps % 20 == 0 or stop:
                    bar.update(st.t, st.dt, 0.0, 0.0)
                if st.t >= nxt[0] or stop:
                    m, _ = measures(sv.p, sc.dim, sc.dx, sc.drop.diameter, att, geometry=sv.geometry)
                    m.update(t=t_base + st.t, step=st.steps, dt=st.dt, stage="thermal")
                    self.history.append(m)
                    if sc.output.thermal_frames:
                        writer.write(sv.p, t_base + st.t, att)
                    while nxt[0] <= st.t:
                        nxt[0] += every
                    self.next_frame = t_base + nxt[0]
                self._maybe_checkpoint(sv, writer, sig["hit"], bar, "thermal", wall0 + time.perf_counter() - t_start)
                if stop:
                    info["stop"] = "crystallized"
                return stop
            try:
                s.run(tmax, callback=cb)
            finally:
                bar.close()
                self.wall["thermal"] = wall0 + time.perf_counter() - t_start
        self.meta_extra["thermal_stop"] = info["stop"]
        self.meta_extra["thermal_time_s"] = s.stats.t
        self.meta_extra["thermal_steps"] = s.stats.steps
        if not self.quiet:
            self.echo(f"thermal stage: stopped ({info['stop']}) after {s.stats.t * 1e9:.0f} ns, {s.stats.steps} steps "
                      f"({self.wall['thermal']:.1f} s)")
        self._checkpoint(s, writer)

    # ----------------------------------------------------------------------------------------------
    def _surface_energy_check(self, e) -> dict:
        """The impact's booked surface energy against :func:`surface_energy_floor` (shares of the impact
        energy), with a warning where it lies below."""
        budget, ke0 = e.get("impact_energy_budget") or {}, e.get("impact_energy_J")
        sigma = self.mats[0].surface_tension
        if "surface_J" not in budget or not ke0 or not sigma:
            return {}
        space_dim = 3 if self.sc.geometry == "axisymmetric" else self.sc.dim       # (r, z) is a 3D drop
        floor = surface_energy_floor(sigma, self.sc.drop.diameter, self.drop_volume, space_dim) / ke0
        ok = budget["surface_J"] / ke0 >= floor
        if not ok and not self.quiet:
            self.echo(f"warning: the capillary force booked a surface energy of {budget['surface_J'] / ke0:+.2%} of "
                      f"the impact energy, below the least a drop can reach ({floor:+.2%}: its whole free area at the "
                      f"start); the force did work no surface could (docs/journal, \"The half reading's impact defect\")")
        return {"surface_energy_floor_share": floor, "surface_energy_above_floor": bool(ok)}

    def _summary(self, final: Solver, writer) -> dict:
        from .plots import run_figures
        sc = self.sc
        imp = [h for h in self.history if h["stage"] == "impact"]
        fin, _ = measures(final.p, sc.dim, sc.dx, sc.drop.diameter, geometry=final.geometry)
        e = self.meta_extra
        tau, t_c = impact_time_scale(sc)
        summ = {
            "name": sc.name, "velocity_m_s": sc.drop.velocity, "particles_per_diameter": sc.drop.particles_per_diameter,
            "geometry": sc.geometry, "particles": int(final.p.n_real),
            "crystallized_fraction": fin["crystallized_fraction"], "detached_fraction": fin["detached_fraction"],
            "melt_on_substrate_fraction": fin["melt_on_substrate_fraction"],
            "crystallized_fraction_end_of_impact": e.get("impact_summary", {}).get("crystallized_fraction"),
            "spread_factor_max": max(h["spread_factor"] for h in imp),
            "spread_factor_end": fin["spread_factor"], "splat_thickness_m": fin["splat_thickness_m"],
            "spread_factor_rms_max": max(h.get("spread_factor_rms", 0.0) for h in imp),
            "spread_factor_rms_end": fin["spread_factor_rms"],
            # the measures at fixed physical moments after contact (FIXED_MOMENT; None where the run ends before
            # one): unlike the end of the impact stage, they do not move with resolution
            "tau_s": tau, **fixed_moments(self.history, tau, t_c),
            "energy_error_max": max(abs(h["energy_error"]) for h in imp),
            # 3D scenes: how far the splat is from axisymmetric (sphv.splat.azimuthal_asymmetry) at the end of
            # the impact, and when it first passed ASYMMETRY_BREAK (None: never, or not a 3D scene)
            "azimuthal_asymmetry_end_of_impact": imp[-1].get("azimuthal_asymmetry"),
            "symmetry_break_time_s": symmetry_break_time(imp),
            "impact_time_s": e.get("impact_time_s"), "impact_stop": e.get("impact_stop"),
            "impact_steps": e.get("impact_steps"), "thermal_time_s": e.get("thermal_time_s"),
            "thermal_stop": e.get("thermal_stop"), "simulated_time_s": (e.get("impact_time_s") or 0)
            + (e.get("thermal_time_s") or 0), "wall_s": dict(self.wall),
            "impact_particle_steps_per_s": e.get("impact_particle_steps_per_s"),
            "threads": _threads(),
            "energy_budget_J": e.get("impact_energy_budget"), "impact_energy_J": e.get("impact_energy_J"),
            "energy_budget_share": _shares(e.get("impact_energy_budget"), e.get("impact_energy_J")),
            "frames": len(writer.frames),
            "symmetry_reflections": e.get("symmetry_reflections", 0),
        }
        summ.update(self._surface_energy_check(e))
        # every answer with its error bar: the error model's estimate at this resolution (sphv.accuracy)
        from . import accuracy
        summ["error_estimates"] = accuracy.error_bars(summ, default_scene=accuracy.is_default_scene(sc),
                                                      tolerance=sc.tolerance)
        (self.out / "summary.json").write_text(json.dumps(summ, indent=1, default=float))
        (self.out / "history.json").write_text(json.dumps(self.history, default=float))
        run_figures(final.p, sc, self.history, self.out, summ)
        return summ


#: Every field of ``summary.json``: name -> (SI unit, meaning).  The docs' outputs page is generated from it,
#: and ``tests/test_run.py`` checks that a run writes no field it does not name.
SUMMARY_FIELDS = {
    "name": ("", "the scene's name"),
    "threads": ("1", "numba threads the run ran on (the wall times are of this many)"),
    "error_estimates": ("", "each measure's estimated relative error at this resolution and how it was obtained "
                            "(the error model, sphv.accuracy; (r, z) runs only): {available, tolerance, default_scene, "
                            "model_stamp, model_fitted, measures: {KEY: {relative, converged, order, order_observed, "
                            "how}}}"),
    "velocity_m_s": ("m/s", "impact speed V"),
    "particles_per_diameter": ("1", "resolution: particles across the drop diameter D0"),
    "geometry": ("", "quarter, full, 2d or axisymmetric"),
    "particles": ("1", "real particles at the end (drop and substrate; no images)"),
    "crystallized_fraction": ("1", "at the end: solid mass of the attached drop / drop mass"),
    "detached_fraction": ("1", "at the end: drop mass not connected to the substrate / drop mass (sphv.splat)"),
    "melt_on_substrate_fraction": ("1", "at the end: liquid mass of the attached drop / drop mass"),
    "crystallized_fraction_end_of_impact": ("1", "the crystallized fraction when the impact stage ended"),
    "spread_factor_max": ("1", "largest D/D0 over the impact stage (the attached drop's outermost particle)"),
    "spread_factor_end": ("1", "D/D0 at the end"),
    "splat_thickness_m": ("m", "the attached drop's height at the axis at the end"),
    "spread_factor_rms_max": ("1", "largest equivalent-disc spread factor over the impact (second radial moment)"),
    "spread_factor_rms_end": ("1", "equivalent-disc spread factor at the end"),
    "tau_s": ("s", "the impact time scale D0/V"),
    "crystallized_fraction_at_half_tau": ("1", "crystallized fraction at contact + D0/(2V) (null if the run ended "
                                                "before)"),
    "crystallized_fraction_at_tau": ("1", "crystallized fraction at contact + D0/V (null if the run ended before)"),
    "spread_factor_rms_at_tau": ("1", "equivalent-disc spread factor at contact + D0/V (null if the run ended before)"),
    "crystallized_fraction_at_2tau": ("1", "crystallized fraction at contact + 2 D0/V (null if the run ended before)"),
    "energy_error_max": ("1", "largest |total energy change| / impact energy over the impact stage"),
    "azimuthal_asymmetry_end_of_impact": ("1", "3D: largest azimuthal harmonic amplitude of the splat at the end "
                                               "of the impact (sphv.splat.azimuthal_asymmetry); null otherwise"),
    "symmetry_break_time_s": ("s", "3D: when that amplitude first passed sphv.splat.ASYMMETRY_BREAK; null: never"),
    "impact_time_s": ("s", "simulated length of the impact stage"),
    "impact_stop": ("", "why the impact stage ended: max_speed (the seed's criterion) or max_time"),
    "impact_steps": ("1", "time steps of the impact stage"),
    "thermal_time_s": ("s", "simulated length of the thermal stage (null if off)"),
    "thermal_stop": ("", "why the thermal stage ended: crystallized or max_time"),
    "simulated_time_s": ("s", "impact + thermal stage"),
    "wall_s": ("s", "wall time by stage: {setup, impact, thermal, ...}"),
    "impact_particle_steps_per_s": ("1/s", "throughput of the impact stage: particles x steps / wall time"),
    "energy_budget_J": ("J", "where the impact energy went at the end of the impact: kinetic, internal, "
                             "dissipated, plastic work, surface, radiated through absorbing boundaries, ..."),
    "impact_energy_J": ("J", "the drop's kinetic energy at contact"),
    "energy_budget_share": ("1", "energy_budget_J as fractions of impact_energy_J"),
    "frames": ("1", "particle frames written"),
    "symmetry_reflections": ("1", "particles reflected back across a symmetry plane (0 in a healthy run)"),
    "surface_energy_floor_share": ("1", "with surface tension: the least surface energy a drop can reach "
                                        "(-sigma x its whole free area at the start) / impact energy"),
    "surface_energy_above_floor": ("", "with surface tension: whether the booked surface energy lies above that "
                                       "floor (false: the force did work no surface could)"),
}


def run_scene(scene: Scene, out, *, quiet=False, echo=print, interrupt_at=None) -> dict:
    return ImpactRun(scene, out, quiet=quiet, echo=echo, interrupt_at=interrupt_at).run()


def resume(checkpoint, *, out=None, quiet=False, echo=print) -> dict:
    state, meta = load_checkpoint(checkpoint)
    sd = meta["scene"]
    sc = scene_from_dict(sd, sd.get("source", str(checkpoint)), sd.get("base_dir"))
    out = Path(out) if out else Path(checkpoint).resolve().parent
    return ImpactRun(sc, out, quiet=quiet, echo=echo).run(restart=(state, meta))
