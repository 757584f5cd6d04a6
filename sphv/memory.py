"""How much memory a scene will need, and how much the machine has: a scene that cannot fit is
refused as bad input (one line, exit code 2) before any particle is generated.

    est = scene_memory(sc)              # {"particles": ..., "peak_bytes": ..., "bytes_per_particle": ...}
    check_memory(sc)                    # InputError if est["peak_bytes"] > machine_memory()[0]

Everything here is arithmetic on the scene's numbers (no lattice is built), so it costs
microseconds even for a scene that would need petabytes.  The machine's memory can be overridden
with the environment variable ``SPHV_MEMORY_LIMIT`` (bytes; ``64e9`` and ``64GiB``-style suffixes
K, M, G, T with an optional ``i``/``iB`` are read too), for tests and for a run that must stay
within less than the whole machine.
"""
from __future__ import annotations

import math
import os

import numpy as np

from .errors import InputError

ENV_LIMIT = "SPHV_MEMORY_LIMIT"

# Bytes a particle of each field takes, with where the code allocates it.  tests/test_memory.py
# compares this table with the fields of a real Solver, so a new field cannot slip past it.
_BASE_FIELDS = {        # sphv.particles.make_particles, sphv.scene.build, Solver (phase.energy)
    "x": 24, "m": 8, "rho": 8, "k": 8, "c": 8, "T": 8, "mat": 4, "v": 24, "e": 8,
}
_PHASE_FIELDS = {"f": 8, "phase": 1, "kirchhoff": 8}  # sphv.phase._PhaseBase._fields ('enthalpy', 'apparent')
_MECH_FIELDS = {        # sphv.mechanics.solid.Mechanics.allocate
    "S": 48, "sig": 48, "L": 72, "dvdt": 24, "dSdt": 48, "R_art": 48,
    "P": 8, "cs": 8, "drhodt": 8, "dedt_mech": 8, "de_av": 8, "eps_p": 8, "q_diss": 8, "w_plastic": 8, "f_av": 8, "e0": 8, "phase": 1,
}
_THERMAL_FIELDS = {"pairwise": {"M_lap": 8, "dedt": 8}, "seed": {"q": 24, "dedt": 8}}
_SURFACE_FIELDS = {     # sphv.surface_tension: the model's allocate, and the mechanics' e_st, dedt_st
    "csf": {"a_st": 24, "st_n": 24, "kappa": 8, "st_Z": 8, "e_st": 8, "dedt_st": 8},
    "pairwise": {"a_st": 24, "P_st": 8, "V0": 8, "e_st": 8, "dedt_st": 8},
    # csf's and the spread curvature (pressure_defect's temporaries, 168 B a particle, live only within
    # an evaluation, beside the neighbour list's far larger share)
    "balanced_csf": {"a_st": 24, "st_n": 24, "kappa": 8, "st_Z": 8, "st_kbar": 8, "e_st": 8, "dedt_st": 8},
}


def field_bytes(sc) -> dict[str, int]:
    """Field name -> bytes a particle for the scene's modules (what the impact stage's particles carry)."""
    out = dict(_BASE_FIELDS)
    sub = sc.substrate
    if sub.bottom == "fixed" or sub.mechanical_depth is not None or sub.mechanical_radius is not None:
        out["fixed"] = 1                    # clamped rows, or the clamped (or thermal-only) zone
    if sub.mechanical_interface != "clamped":
        out["thermal_only"] = 1
    if (sub.bottom in ("absorbing", "viscous-spring") or sub.mechanical_interface != "clamped"
            or sub.sides == "absorbing"):
        out["absorb"] = 24
    if "viscous-spring" in (sub.bottom, sub.mechanical_interface):
        out["anchor"], out["x_anchor"] = 24, 24
    if sc.physics.phase != "none":
        out.update(_PHASE_FIELDS)
    out.update(_MECH_FIELDS)
    if float(sc.physics.mechanics.get("xsph", 0.0) or 0.0) > 0:
        out["xdot"] = 24
    if sc.geometry == "axisymmetric":
        out["axis_q"] = 16                  # the axis ghosts' v_r gradient work (Mechanics.allocate)
    if sc.physics.mechanics.get("gradient") == "corrected":
        out["B_corr"] = 48                  # the inverse moment matrices
    if sc.physics.thermal:
        out.update(_THERMAL_FIELDS.get(sc.physics.thermal, {"dedt": 8}))
    spec = sc.physics.surface_tension
    st = spec.get("model") if isinstance(spec, dict) else spec
    if st and st != "none":
        out.update(_SURFACE_FIELDS.get(st, {"a_st": 24, "e_st": 8, "dedt_st": 8}))
        if st in ("csf", "balanced_csf"):     # a curvature read off the particle keeps the concentration
            from .registry import REGISTRY
            plug = REGISTRY.plugin("surface_tension", st)
            opts = plug.options({k: v for k, v in spec.items() if k != "model"} if isinstance(spec, dict) else {})
            if plug.obj(**opts).reads_concentration:      # the model's own rule, not a copy of its readings
                out["st_C"] = 8
    return out


def _ghosts(sc, dx, reach) -> float:
    """Mirror ghosts behind the two symmetry planes of a quarter scene (sphv.boundaries.add_mirrors):
    the images of the real particles closer than ``reach`` to x = 0, to y = 0, and (images of
    images) to both."""
    if sc.geometry not in ("quarter", "axisymmetric"):
        return 0.0
    nxh = int(np.round(0.5 * sc.substrate.width / dx))
    nz = int(np.round(sc.substrate.thickness / dx))
    ng = max(0, min(nxh, math.ceil(reach / dx - 0.5)))       # lattice columns (i + 1/2) dx < reach
    if sc.geometry == "axisymmetric":                        # the axis mirror: ng columns of block and drop
        rho = 0.5 * sc.drop.diameter / dx
        chords = 2.0 * np.sqrt(np.clip(rho * rho - (np.arange(ng) + 0.5) ** 2, 0.0, None))   # the drop's columns
        return ng * nz + float(np.sum(chords))
    sub = nz * (2 * ng * nxh + ng * ng)
    rho = 0.5 * sc.drop.diameter / dx                         # the drop in lattice units
    a = min(reach / dx, rho)
    slab = 0.5 * math.pi * (rho * rho * a - a ** 3 / 3.0)     # {0 < x < a, y > 0} inside the sphere
    u = (np.arange(64) + 0.5) / 64 * a                        # {0 < x, y < a}: midpoint rule of the chord
    X, Y = np.meshgrid(u, u)
    corner = float(np.sum(2.0 * np.sqrt(np.clip(rho * rho - X * X - Y * Y, 0.0, None)))) * (a / 64) ** 2
    return sub + 2.0 * slab + corner


def scene_memory(sc, ppd: int | None = None) -> dict:
    """Estimated peak memory of ``sphv run`` for scene ``sc`` (at ``ppd`` particles per diameter
    instead of the scene's, if given), from what the code allocates:

    * particle counts from the geometry without building it: the substrate lattice exactly
      (round(width/dx)^2 round(thickness/dx), a quarter of it in 'quarter'), the drop by volume
      (pi/6 (D/dx)^3, a quarter in 'quarter'; pi/4 (D/dx)^2 in 2D), and the mirror ghosts of the
      quarter geometry's two symmetry planes within the neighbour reach (:func:`_ghosts`);
    * particle fields, per real and ghost particle: :func:`field_bytes` (486 B for the default
      scene: 68 B of position, mass, density, conductivity, heat capacity, temperature and material,
      24 B velocity, 8 B energy, 9 B liquid fraction and phase, 1 B clamp flag, 352 B of the
      mechanics' stress, velocity gradient, rates and work fields, 16 B of conduction);
    * the neighbour list (sphv.neighbours, CSR of int64): 8 B of offset a real particle plus 8 B a
      candidate, the candidates being the lattice points within the reach support * h * (1 + skin)
      (skin: the Solver's default, 0.2, for moving particles; 0 for the frozen thermal stage):
      4/3 pi (3 * 1.0 * 1.2)^3 = 195 for the quintic kernel at h = dx in 3D, 1.56 kB;
    * the Solver's copy of the positions at the last build (24 B a real particle) and the scene's
      initial particles, which the run keeps (the base fields, 93 B);
    * the peak of the impact stage is a neighbour rebuild, when the old list is still held while the
      new one is built (two lists) with the cell sort's temporaries (16 B a particle, 8 B a query);
      Heun's start state and first rates (29 doubles, 232 B a real particle) are held during a step,
      not during a rebuild, and the larger of the two counts;
    * the peak of the thermal stage is its start: the impact solver (fields, ghosts, list) is still
      held while the thermal solver is built from a copy of the real particles' fields (copied twice:
      the stage's own copy and the Solver's), with its own ghosts and its own list (no skin).

    The larger stage peak is the estimate.  For the default scene this is about 4 kB a particle
    (docs/journal "Benchmarks": 477 B of particle arrays and 914 B of neighbour list a particle for the
    3D mechanics step with the cubic kernel, 113 candidates).  Not counted: the interpreter, numba
    and the imported libraries (a few hundred MB, fixed), the transient copies of frame output and
    checkpoints (fields of the real particles, less than a neighbour list).
    """
    import inspect

    from .registry import REGISTRY
    from .solver import Solver
    ppd = int(ppd or sc.drop.particles_per_diameter)
    D = sc.drop.diameter
    dx = D / ppd
    dim = sc.dim
    nxh = int(np.round(0.5 * sc.substrate.width / dx))
    nz = int(np.round(sc.substrate.thickness / dx))
    if dim == 2:
        n_sub, n_drop = 2.0 * nxh * nz, math.pi / 4 * ppd ** 2
        if sc.geometry == "axisymmetric":                    # the half-plane r > 0
            n_sub, n_drop = n_sub / 2, n_drop / 2
    else:
        n_sub, n_drop = 4.0 * nxh * nxh * nz, math.pi / 6 * ppd ** 3
        if sc.geometry == "quarter":
            n_sub, n_drop = n_sub / 4, n_drop / 4
    n = n_sub + n_drop
    kern = REGISTRY.get("kernel", sc.physics.kernel)
    skin = float(inspect.signature(Solver.__init__).parameters["skin"].default)
    support = kern.support * kern.h_factor                   # in units of dx
    ball = {2: math.pi, 3: 4.0 / 3.0 * math.pi}[dim]

    def candidates(reach):                                   # lattice points within the reach (dx units)
        return ball * reach ** dim

    fields = field_bytes(sc)
    F = sum(fields.values())
    base = sum(fields[k] for k in ("x", "m", "rho", "k", "c", "T", "mat", "v")) + fields.get("fixed", 0)
    reach_i, reach_t = support * (1.0 + skin), support
    g_i, g_t = _ghosts(sc, dx, reach_i * dx), _ghosts(sc, dx, reach_t * dx)
    nl_i = n * (8.0 + 8.0 * candidates(reach_i))
    nl_t = n * (8.0 + 8.0 * candidates(reach_t))
    dens = sc.physics.density
    dens = {"model": dens} if isinstance(dens, str) else (dens or {})      # a bare name or {model: NAME, ...}
    summation = dens.get("model", sc.physics.mechanics.get("density", "continuity")) == "summation"
    evolved = 14 - summation                                 # v, x, rho, S (6), e
    rates = evolved + (1 if sc.physics.thermal else 0)       # + the conduction rate of e
    multi = REGISTRY.get("integrator", sc.physics.integrator).evaluations > 1
    integ = n * 8.0 * (evolved + rates) if multi else 0.0
    sort = lambda total, query: 16.0 * total + 8.0 * query   # noqa: E731
    impact_state = F * (n + g_i) + 24.0 * n + nl_i + base * n
    impact_peak = impact_state + max(nl_i + sort(n + g_i, n), integ)
    thermal_peak = impact_state
    if sc.thermal_stage.enabled and sc.physics.thermal:
        thermal_peak = impact_state + F * n + F * (n + g_t) + nl_t + sort(n + g_t, n)
    peak = max(impact_peak, thermal_peak)
    return {"particles_per_diameter": ppd, "particles": int(round(n)), "drop_particles": int(round(n_drop)),
            "substrate_particles": int(round(n_sub)), "ghosts": int(round(g_i)),
            "field_bytes_per_particle": F, "neighbour_candidates": candidates(reach_i),
            "neighbour_list_bytes": nl_i, "impact_peak_bytes": impact_peak, "thermal_peak_bytes": thermal_peak,
            "peak_bytes": peak, "bytes_per_particle": peak / n,
            "peak_stage": "impact" if impact_peak >= thermal_peak else "thermal-start"}


def _parse_bytes(text: str) -> float:
    t = text.strip().replace(" ", "")
    mult = {"": 1, "K": 1e3, "M": 1e6, "G": 1e9, "T": 1e12, "P": 1e15,
            "KI": 2 ** 10, "MI": 2 ** 20, "GI": 2 ** 30, "TI": 2 ** 40, "PI": 2 ** 50}
    up = t.upper().removesuffix("B")
    for suffix in sorted(mult, key=len, reverse=True):
        if suffix and up.endswith(suffix):
            return float(up[:-len(suffix)]) * mult[suffix]
    return float(up)


def machine_memory() -> tuple[float, str]:
    """(bytes, where the number comes from).  ``SPHV_MEMORY_LIMIT`` if set; else the physical memory
    (``os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES')``, i.e. MemTotal), or the memory
    limit of this process's control group (cgroup v2 ``memory.max``, v1 ``memory.limit_in_bytes``)
    where that is smaller, as in a container.  Total rather than available memory: the available
    memory changes with whatever else runs (this machine is shared), which would make the same scene
    pass one minute and fail the next; a scene above the total can never fit, one that fits the
    total but not what is free now is the operating system's to page."""
    env = os.environ.get(ENV_LIMIT)
    if env:
        try:
            val = _parse_bytes(env)
        except ValueError:
            val = float("nan")
        if not (math.isfinite(val) and val > 0):
            raise InputError(f"cannot read {env!r} as a number of bytes", key=ENV_LIMIT,
                             expected="a positive number of bytes, e.g. 64e9 or 64GiB", unit="B")
        return val, f"set by {ENV_LIMIT}"
    try:
        total, where = float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")), "physical memory"
    except (ValueError, OSError, AttributeError):
        total, where = math.inf, "unknown"
    for path in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            with open(path) as fh:
                lim = float(fh.read().strip())
        except (OSError, ValueError):          # absent, or 'max' (no limit)
            continue
        if 0 < lim < total:
            total, where = lim, f"control-group limit ({path})"
    return total, where


def fmt_bytes(b: float) -> str:
    for unit, scale in (("EiB", 2 ** 60), ("PiB", 2 ** 50), ("TiB", 2 ** 40), ("GiB", 2 ** 30), ("MiB", 2 ** 20), ("KiB", 2 ** 10)):
        if b >= scale:
            return f"{b / scale:.3g} {unit}"
    return f"{b:.0f} B"


def check_memory(sc) -> dict:
    """The estimate of :func:`scene_memory`; an InputError (key ``drop.particles_per_diameter``) when
    it exceeds :func:`machine_memory`, saying how many particles and how much memory the scene would
    need, how much the machine has, and the finest resolution that fits."""
    est = scene_memory(sc)
    have, where = machine_memory()
    if est["peak_bytes"] <= have:
        return est
    lo, hi = 8, est["particles_per_diameter"]          # the estimate grows with ppd: bisect on even values
    fit = None
    if scene_memory(sc, lo)["peak_bytes"] <= have:
        while hi - lo > 2:
            mid = (lo + hi) // 4 * 2
            if scene_memory(sc, mid)["peak_bytes"] <= have:
                lo = mid
            else:
                hi = mid
        fit = lo
    hint = f"at most {fit} particles per diameter for this scene on this machine" if fit else \
        "a smaller scene: not even 8 particles per diameter fit this machine"
    n = est["particles"]
    count = f"{n:,}".replace(",", " ") if n < 1e9 else f"{n:.3g}"
    source = where if where.startswith("set by") else f"{where}; {ENV_LIMIT} overrides it"
    raise InputError(f"the scene would need about {count} particles and {fmt_bytes(est['peak_bytes'])} of memory at "
                     f"its peak ({est['bytes_per_particle']:.0f} B a particle, estimated), but this machine has "
                     f"{fmt_bytes(have)} ({source})", file=sc.source, key="drop.particles_per_diameter",
                     expected=hint, unit="1")
