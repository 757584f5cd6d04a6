"""The seed's thermo-mechanics as one solver module (registry kind ``mechanics``).

Each evaluation, over the real particles:
  1. pressure and sound speed from the EOS of each particle's material (energy above its initial
     state, field ``e0``);
  2. the stress: sigma = -P I + s where the particle is solid or mushy (phase label 0/1, or
     everywhere when no phase model runs), sigma = -P I + 2 mu dev(D) where it is liquid, or
     everywhere with ``strength: false`` (the seed's viscous melt, eq. 5, read as the Newtonian
     2 mu; D from the previous evaluation's velocity gradient, a lag of one evaluation);
  3. the momentum sweep (seed eq. 11 + artificial viscosity) giving dv/dt, the velocity gradient L
     and the viscosity's heating;
  4. the rates: drho/dt = -rho tr L (continuity), ds/dt = 2 G dev(D) + Jaumann terms (solid only),
     de/dt = sigma : L / rho + artificial-viscosity heating.
After each step: the J2 radial return at Y0; molten particles drop their deviatoric stress.  The
plastic work needs no extra term: de/dt = sigma : L / rho already holds the full stress power of the
trial (elastic) step, and the return removes the stress that the yield surface does not allow, so
the work done against it stays in e as heat.  (The elastic strain energy also sits in e, so
T = e / c counts it as heat: Y^2/(6 G rho) ~ 0.4 J/kg for the seed's steel, negligible.)  Time step: C h / (c + |v|) and 0.125 rho h^2 / mu, C = ``cfl``.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..module import Module, carried_state, restore_carried
from ..registry import REGISTRY, Param, register
from ..eos import pressure as _p
from ..eos import sound_speed as _c
from ..boundaries import sync_mirrors
from ..pairs import box_of
from ..thermal.pairwise import PairHeat
from .momentum import (XSPH, ArtificialStress, PairViscosity, artificial_stress_tensor, corrected_gradient_matrix,
                       dormant_rows, heat_rows, momentum_sweep)
from ..jit import INLINE


@njit(parallel=True, cache=True)
def assemble_stress(rho, e, e0, mat, phase, eos, eosc, G, mu, S, L, n, P, cs, sig, has_phase, strength, p_floor,
                    mu_iso=None):
    """Pressure and sound speed from the EOS ``eos`` (sphv.eos: 0 for sphv's own, a plug-in's named
    tuple) with the material rows ``eosc``; the stress sigma = -P I + s (solid) or -P I + 2 mu dev(D)
    in the melt, plus ``mu_iso`` tr(D) I there (per material; the pairwise viscosity's
    (mu/3) div v, whose Laplacian part is a pair term; None: nothing)."""
    for i in prange(n):
        c = eosc[mat[i]]
        from_e = e[i] - e0[i]
        P[i] = _p(eos, c, rho[i], from_e)
        cs[i] = _c(eos, c, rho[i], from_e)
        liquid = (not strength) or (has_phase and phase[i] == 2)
        if liquid and P[i] < p_floor:      # cavitation: the melt cannot carry more tension
            P[i] = p_floor
        if liquid:
            tr = (L[i, 0] + L[i, 4] + L[i, 8]) / 3.0
            m2 = 2.0 * mu[mat[i]]
            sig[i, 0] = -P[i] + m2 * (L[i, 0] - tr)
            sig[i, 1] = -P[i] + m2 * (L[i, 4] - tr)
            sig[i, 2] = -P[i] + m2 * (L[i, 8] - tr)
            sig[i, 3] = m2 * 0.5 * (L[i, 1] + L[i, 3])
            sig[i, 4] = m2 * 0.5 * (L[i, 2] + L[i, 6])
            sig[i, 5] = m2 * 0.5 * (L[i, 5] + L[i, 7])
            if mu_iso is not None:
                b = mu_iso[mat[i]] * 3.0 * tr
                sig[i, 0] += b
                sig[i, 1] += b
                sig[i, 2] += b
        else:
            sig[i, 0] = -P[i] + S[i, 0]
            sig[i, 1] = -P[i] + S[i, 1]
            sig[i, 2] = -P[i] + S[i, 2]
            sig[i, 3] = S[i, 3]
            sig[i, 4] = S[i, 4]
            sig[i, 5] = S[i, 5]


@njit(parallel=True, cache=True)
def mechanics_rates(rho, sig, S, L, mat, phase, G, n, has_phase, strength, drhodt, dSdt, dedt, de_av):
    for i in prange(n):
        Dxx, Dyy, Dzz = L[i, 0], L[i, 4], L[i, 8]
        tr = Dxx + Dyy + Dzz
        drhodt[i] = -rho[i] * tr
        Dxy = 0.5 * (L[i, 1] + L[i, 3])
        Dxz = 0.5 * (L[i, 2] + L[i, 6])
        Dyz = 0.5 * (L[i, 5] + L[i, 7])
        dedt[i] = (sig[i, 0] * Dxx + sig[i, 1] * Dyy + sig[i, 2] * Dzz
                   + 2.0 * (sig[i, 3] * Dxy + sig[i, 4] * Dxz + sig[i, 5] * Dyz)) / rho[i] + de_av[i]
        solid = strength and not (has_phase and phase[i] == 2)
        if not solid:
            for k in range(6):
                dSdt[i, k] = 0.0
            continue
        g2 = 2.0 * G[mat[i]]
        t3 = tr / 3.0
        Wxy = 0.5 * (L[i, 1] - L[i, 3])
        Wxz = 0.5 * (L[i, 2] - L[i, 6])
        Wyz = 0.5 * (L[i, 5] - L[i, 7])
        sxx, syy, szz, sxy, sxz, syz = S[i, 0], S[i, 1], S[i, 2], S[i, 3], S[i, 4], S[i, 5]
        dSdt[i, 0] = g2 * (Dxx - t3) + 2.0 * (sxy * Wxy + sxz * Wxz)
        dSdt[i, 1] = g2 * (Dyy - t3) + 2.0 * (-sxy * Wxy + syz * Wyz)
        dSdt[i, 2] = g2 * (Dzz - t3) + 2.0 * (-sxz * Wxz - syz * Wyz)
        dSdt[i, 3] = g2 * Dxy + (syy - sxx) * Wxy + syz * Wxz + sxz * Wyz
        dSdt[i, 4] = g2 * Dxz + (szz - sxx) * Wxz + syz * Wxy - sxy * Wyz
        dSdt[i, 5] = g2 * Dyz + (szz - syy) * Wyz - sxz * Wxy - sxy * Wxz


@njit(parallel=True, cache=True)
def plastic_return(S, mat, phase, G, Y, n, has_phase, eps_p):
    """Radial return of the deviatoric stress to the yield surface sqrt(3 J2) = Y[i] (one yield stress
    per particle: the constitutive kind's, constant or Johnson-Cook); eps_p gains the plastic strain."""
    for i in prange(n):
        if has_phase and phase[i] == 2:
            for k in range(6):
                S[i, k] = 0.0
            continue
        m = (S[i, 0] + S[i, 1] + S[i, 2]) / 3.0
        S[i, 0] -= m
        S[i, 1] -= m
        S[i, 2] -= m
        J2 = 0.5 * (S[i, 0] ** 2 + S[i, 1] ** 2 + S[i, 2] ** 2) + S[i, 3] ** 2 + S[i, 4] ** 2 + S[i, 5] ** 2
        q = np.sqrt(3.0 * J2)
        y = Y[i]
        if q > y:
            f = y / q
            for k in range(6):
                S[i, k] *= f
            eps_p[i] += (q - y) / (3.0 * G[mat[i]])


@njit(cache=True)
def viscous_power(L, V, mu, liquid, n, pairwise):
    """The melt's viscous dissipation rate, W: sum over the ``liquid`` real particles of V 2 mu D':D'
    (D' the deviatoric strain rate from the velocity gradient L, row-major 3 x 3 in 9 columns), or, for
    the pairwise viscosity (whose pair term books its own heat), of V (mu / 3) (tr L)^2, its (mu/3) div v
    stress.  A serial loop in particle order: the same sum whatever the thread count (it replaced a NumPy
    expression that cost 24 ms a step, 10-15 % of the 3D benchmark's step, in temporaries)."""
    acc = 0.0
    for i in range(n):
        if not liquid[i]:
            continue
        tr = L[i, 0] + L[i, 4] + L[i, 8]
        if pairwise:
            acc += V[i] * mu[i] / 3.0 * tr * tr
            continue
        t = tr / 3.0
        d0 = L[i, 0] - t
        d1 = L[i, 4] - t
        d2 = L[i, 8] - t
        d01 = 0.5 * (L[i, 1] + L[i, 3])
        d02 = 0.5 * (L[i, 2] + L[i, 6])
        d12 = 0.5 * (L[i, 5] + L[i, 7])
        acc += V[i] * 2.0 * mu[i] * (d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (d01 * d01 + d02 * d02 + d12 * d12))
    return acc


@njit(cache=True, inline=INLINE)
def _nmax(a, b):
    """max(a, b) with NaN sticky, as NumPy's max and maximum (a blow-up's NaN must reach the time step's guard)."""
    return b if (b > a or b != b) else a


@njit(cache=True, inline=INLINE)
def _nmin(a, b):
    return b if (b < a or b != b) else a


@njit(parallel=True, cache=True)
def hoop_terms(x, v, sig, rho, nr, rmin, L, dvdt):
    """(r, z): L_tt = v_r / r into L's out-of-plane slot and -sigma_tt / (rho r) onto dv_r/dt, r floored
    at ``rmin`` (see ``Mechanics._hoop``); the NumPy form's operations in its order, so its bits."""
    for i in prange(nr):
        r = _nmax(x[i, 0], rmin)
        L[i, 8] = v[i, 0] / r
        dvdt[i, 0] -= sig[i, 2] / (rho[i] * r)


@njit(parallel=True, cache=True)
def axis_work(sig, axis_q, rho, nr, dedt):
    """(r, z): the work of the r-row's signed ring weight behind the axis, -2 (sigma_rr q_0 + sigma_rz q_1) / rho,
    onto de/dt (momentum_sweep's axis_q); the NumPy form's operations in its order."""
    for i in prange(nr):
        dedt[i] -= 2.0 * (sig[i, 0] * axis_q[i, 0] + sig[i, 3] * axis_q[i, 1]) / rho[i]


@njit(parallel=True, cache=True)
def zero_rows(a, mask, nr):
    """a[i] = 0 for the real rows where ``mask`` (the clamped particles) holds."""
    for i in prange(nr):
        if mask[i]:
            for k in range(a.shape[1]):
                a[i, k] = 0.0


@njit(cache=True)
def step_limits(cs, v, dvdt, rho, mu, x, nr, h, axis):
    """The reductions of the time-step limits in one pass (serial; min and max are exact in any order, and a NaN
    anywhere is kept, as NumPy's min and max keep it):
    (max of c + |v|, max |dv/dt|^2, min of rho / mu over the viscous particles (inf: none), and in (r, z)
    (``axis``) min of h / ((c + |v|)(1 + h / (2 r))), r floored at 1e-3 h)."""
    smax = -np.inf
    a2 = -np.inf
    visc = np.inf
    ax = np.inf
    for i in range(nr):
        sp = cs[i] + np.sqrt(v[i, 0] * v[i, 0] + v[i, 1] * v[i, 1] + v[i, 2] * v[i, 2])
        smax = _nmax(smax, sp)
        a2 = _nmax(a2, dvdt[i, 0] * dvdt[i, 0] + dvdt[i, 1] * dvdt[i, 1] + dvdt[i, 2] * dvdt[i, 2])
        if mu[i] > 0:
            visc = _nmin(visc, rho[i] / mu[i])
        if axis:
            r = _nmax(x[i, 0], 1e-3 * h)
            ax = _nmin(ax, h / (sp * (1.0 + h / (2.0 * r))))
    return smax, a2, visc, ax


@register("mechanics", "seed", params=[
    Param("eos", "linear", "1", "equation of state by name (sphv list eos)"),
    Param("strength", True, "1", "elastic-plastic deviatoric stress in the solid (False: a fluid)"),
    Param("alpha", 1.0, "1", "Monaghan artificial viscosity, linear term", low=0.0,
          why="a negative artificial viscosity would feed energy into every compression (anti-dissipation)"),
    Param("beta", 2.0, "1", "Monaghan artificial viscosity, quadratic term", low=0.0,
          why="a negative artificial viscosity would feed energy into every compression (anti-dissipation)"),
    Param("cfl", 0.3, "1", "Courant number of the time step h / (c + |v|)", low=0.0, low_open=True, high=1.0,
          why="above 1 a sound wave crosses more than h in one step, beyond the stable limit 1 of an explicit "
          "scheme (the stable Courant number of a given kernel and integrator is lower still)"),
    Param("artificial_stress", 0.0, "1", "Monaghan's artificial stress epsilon against the tensile instability "
          "(0.3 in Gray et al. 2001; 0 switches it off)", low=0.0, high=1.0,
          why="epsilon is the fraction of the tensile stress turned into repulsion (0.2-0.3 in Monaghan 2000, "
          "Gray et al. 2001): negative attracts, above 1 repels with more than the whole tension"),
    Param("artificial_stress_exponent", 4.0, "1", "exponent n of f = W(r)/W(dp), dp = h / (the kernel's h/dx)",
          low=0.0, low_open=True, why="f = (W(r)/W(dp))^n must fall off with distance, so n > 0 (4 in Monaghan 2000)"),
    Param("melt_min_pressure", None, "Pa", "cavitation / spall floor: the melt's pressure is held at or above this "
          "(negative: the tension the melt can carry); None switches it off (the seed has none)",
          kind="float", optional=True, high=0.0,
          why="the floor is the tension the melt can carry; a positive floor would push a melt at rest apart"),
    Param("xsph", 0.0, "1", "XSPH epsilon (Monaghan 1989): particles move with v + eps sum m_b/rhobar (v_b - v_a) W; "
          "0 switches it off (it then no longer conserves energy exactly)", low=0.0, high=1.0,
          why="XSPH moves a particle between its own and its neighbours' mean velocity (Monaghan 1989: "
          "0 <= eps <= 1); outside that it overshoots the mean or moves against it"),
    Param("density", "continuity", "1", "continuity (drho/dt = -rho div v, the seed's) or summation (rho = sum m W, "
          "each evaluation; deficient at free surfaces)", choices=("continuity", "summation")),
    Param("balsara", False, "1", "Balsara switch on the artificial viscosity (off in shear and rotation, on in "
          "compression): keeps the shock capturing without the viscosity it adds to a spreading melt"),
    Param("fuse_conduction", True, "1", "with the pairwise conduction scheme (same kernel and h), accumulate its rate in "
          "the momentum sweep: one pair loop a thermo-mechanical evaluation instead of two (same result)"),
    Param("accel_factor", 0.25, "1", "acceleration limit of the time step: dt <= accel_factor sqrt(h / max|a|)",
          low=0.0, high=1.0, why="a particle starting from rest moves accel_factor^2 h / 2 in one step: above 1, "
          "more than half a smoothing length (0 switches the limit off)"),
    Param("gradient", "standard", "1", "standard (the seed's kernel gradient) or corrected (Randles & Libersky 1996, "
          "Bonet & Lok 1999: the inverse moment matrix, exact for linear velocity fields; in the stress term too, so "
          "momentum, angular momentum and energy stay exact)", choices=("standard", "corrected")),
    Param("pair_loop", "half", "1", "half (each real pair once, written to both by the pair terms' symmetry, in slabs "
          "run two-coloured so the result does not depend on the thread count; equal to gather to round-off; "
          "sphv.mechanics.halfpair; not with the Riemann continuity term or a dormant zone, where gather runs) or "
          "gather (each particle visits its neighbours and writes to itself: every pair twice).  half is the default "
          "since 2026-12-16: 1.3-1.7x faster on one thread, 1.0-1.5x on two (docs/journal, Performance)",
          choices=("gather", "half")),
])
class Mechanics(Module):
    """The seed's symmetrised SPH mechanics: EOS, elastic-plastic solid, viscous melt, eq. (11)."""

    carries_momentum = True
    geometries = ("cartesian", "axisymmetric")
    reads = ("x", "v", "m", "rho", "e", "mat")
    optional_reads = ("f", "fixed", "absorb", "anchor", "x_anchor", "thermal_only")   # a phase model's liquid
    # fraction; clamped particles; an absorbing layer's damping rates (1/s per axis); a viscous-spring
    # boundary's spring rates (1/s^2 per axis) and rest positions (m); particles outside the mechanics (clamped,
    # conducting, and to the mechanical particles not there: the substrate below an absorbing interface)
    writes = ("dvdt", "drhodt", "dSdt", "dedt_mech", "sig", "P", "cs", "L")

    def __init__(self, kernel, h, dim, domain, materials, eos="linear", strength=True, alpha=1.0, beta=2.0,
                 cfl=0.3, artificial_stress=0.0, artificial_stress_exponent=4.0, melt_min_pressure=None, xsph=0.0,
                 accel_factor=0.25, balsara=False, fuse_conduction=True, density="continuity", gradient="standard",
                 dissipation=None, density_model=None, constitutive=None, viscosity=None, eos_model=None,
                 regularisation=None, surface_tension=None, pair_loop="half"):
        """The seed preset: its options build one plug-in of each kind (sphv.mechanics.kinds),
        unless the plug-in object is given: ``dissipation`` (default Monaghan with ``alpha``,
        ``beta``, ``balsara``), ``density_model`` (from ``density``), ``constitutive`` (elastic-plastic
        if ``strength``, else none), ``viscosity`` (newtonian), ``eos_model`` (the EOS ``eos`` with its
        defaults), ``regularisation`` (none: the seed's; sphv.regularisation), ``surface_tension``
        (none: the seed's; sphv.surface_tension)."""
        from ..dissipation.monaghan import Monaghan
        from ..errors import InputError
        from ..regularisation import NoRegularisation
        from ..surface_tension import NoSurfaceTension
        from .kinds import Continuity, ElasticPlastic, Newtonian, NoStrength, Summation
        if density not in ("continuity", "summation"):
            raise InputError(f"unknown density method '{density}'", key="density", expected="continuity or summation")
        if gradient not in ("standard", "corrected"):
            raise InputError(f"unknown gradient '{gradient}'", key="gradient", expected="standard or corrected")
        self.corrected = gradient == "corrected"
        if pair_loop not in ("gather", "half"):
            raise InputError(f"unknown pair_loop '{pair_loop}'", key="pair_loop", expected="gather or half")
        self.pair_loop = pair_loop
        self.half_fallbacks = 0             # half-pair evaluations that found a pair longer than a slab (gather ran)
        self.density_model = density_model or (Summation() if density == "summation" else Continuity())
        self.summation = not self.density_model.evolved
        self.constitutive = constitutive or (ElasticPlastic() if strength else NoStrength())
        self.viscosity = viscosity or Newtonian()
        self.dissipation = Monaghan(alpha, beta, balsara) if dissipation is None else dissipation
        self.regularisation = regularisation or NoRegularisation()
        self.surface_tension = surface_tension or NoSurfaceTension()
        self._nl = None                     # the neighbour lists of the last build (the regularisation's)
        self._p_abs = 0.0                   # the absorbed power at the end of the last step (W)
        self._rows = self._dormant = None    # the real particles swept and the dormant ones (prepare)
        self._mech_mask = self._rows_t = self._dormant_t = None   # the thermal-only particles (prepare)
        self.fuse_conduction = bool(fuse_conduction)
        self.conduction = None
        self.xsph = float(xsph)
        self.p_floor = -np.inf if melt_min_pressure is None else float(melt_min_pressure)
        self.accel_factor = float(accel_factor)
        self.evolves = (("v", "dvdt"), ("x", "xdot" if self.xsph > 0 else "v"), ("rho", "drhodt"), ("S", "dSdt"),
                        ("e", "dedt_mech"))
        if self.summation:
            self.evolves = tuple(e for e in self.evolves if e[0] != "rho")
        if self.surface_tension.active:     # the surface energy per unit mass, integrated like e (sphv.surface_tension)
            self.evolves = self.evolves + (("e_st", "dedt_st"),)
        if self.xsph > 0:
            self.writes = self.writes + ("xdot",)
        self.kernel, self.h, self.dim = kernel, float(h), int(dim)
        self.box = box_of(domain.length, self.dim)
        self.s = kernel.norm(self.dim, self.h) / self.h ** 2
        model = eos_model if eos_model is not None else REGISTRY.plugin("eos", eos).obj()
        self.eos_model = model.model
        self.eosc = np.array([model.constants(m) for m in materials])
        self.G = np.array([m.shear_modulus or 0.0 for m in materials])
        self.Y = np.array([m.yield_stress if m.yield_stress is not None else np.inf for m in materials])
        self.mu = self.viscosity.mu(materials)
        # with a pairwise viscosity the stress carries none (mu_stress = 0) and the sweep's pair term does it
        self.mu_stress = np.zeros_like(self.mu) if self.viscosity.pairwise else self.mu
        self.L = np.array([m.latent_heat or 0.0 for m in materials])
        self.strength, self.cfl = self.constitutive.strength, float(cfl)
        self.budget = {"plastic_J": 0.0, "viscous_J": 0.0, self.dissipation.budget_key: 0.0}
        if self.regularisation.active:
            self.budget["regularisation_J"] = 0.0
        self.names = [getattr(m, "name", f"material {k}") for k, m in enumerate(materials)]
        self.dissipation_by_group = {}      # "material/melt|solid" -> J of the pair dissipation's heat
        self.art_eps = float(artificial_stress)
        self.art_n = float(artificial_stress_exponent) if self.art_eps > 0 else 0.0
        self.w_dp = kernel.shape(self.dim, 1.0 / kernel.h_factor)
        self.constitutive.check(self.G, materials)
        self.constitutive.setup(materials)
        self.surface_tension.setup(self, materials)

    @property
    def axisymmetric(self) -> bool:
        return getattr(self.geometry, "name", "cartesian") == "axisymmetric"

    def _check_axisymmetric(self):
        """The options the (r, z) form does not cover yet are refused, by name (nothing falls back)."""
        from ..errors import InputError
        bad = [name for name, on in (("density: summation", self.summation),
                                     ("artificial_stress", self.art_eps > 0), ("xsph", self.xsph > 0),
                                     ("riemann continuity", getattr(self.dissipation, "continuity", False)),
                                     ("regularisation", self.regularisation.active),
                                     ("viscosity: pairwise", self.viscosity.pairwise)) if on]
        if bad:
            raise InputError(f"the axisymmetric mechanics does not support {', '.join(bad)} yet", key="geometry",
                             expected="cartesian geometry for these options")

    def allocate(self, p):
        """The state and work fields this module owns, created before the solver checks them."""
        if "thermal_only" in p and np.any(p["thermal_only"]):
            # the moment matrices and the summation density would still count the thermal-only neighbours,
            # which the momentum sums leave out: refused rather than inconsistent at the interface.  (A
            # surface tension is not refused: its concentration counts the thermal-only iron as matter, as it
            # counts every solid, and its force acts on the melt only, so it is the clamped interface's
            # force; tests/test_dormant.py)
            bad = [k for k, on in (("gradient: corrected", self.corrected),
                                   ("density: summation", self.summation), ("regularisation", self.regularisation.active))
                   if on]
            if bad:
                from ..errors import InputError
                raise InputError(f"a thermal-only substrate (mechanical_interface: absorbing) does not support "
                                 f"{', '.join(bad)} yet", key="substrate.mechanical_interface",
                                 expected="clamped, or the standard gradient, continuity density and no shifting")
        if self.axisymmetric:
            self._check_axisymmetric()
            p.add("axis_q", (2,))
        for name, shape in (("v", (3,)), ("S", (6,)), ("sig", (6,)), ("L", (9,)), ("dvdt", (3,)), ("dSdt", (6,)),
                            ("R_art", (6,)), *((("xdot", (3,)),) if self.xsph > 0 else ())):
            p.add(name, shape)
        if self.corrected:                  # inverse moment matrices: identity until the first evaluation
            p.add("B_corr", (6,))[:, :3] = 1.0
        for name in ("P", "cs", "drhodt", "dedt_mech", "de_av", "eps_p", *(("de_visc",) if self.viscosity.pairwise
                                                                          else ())):
            p.add(name)
        # where the impact energy went, particle by particle (J/kg since the start): the pair
        # dissipation's heat (sum m q_diss is the budget's pair-dissipation entry) and the plastic work
        # (sum m w_plastic is plastic_J); written to the frames, so a budget can be mapped
        p.add("q_diss")
        p.add("w_plastic")
        self.dissipation.allocate(p)
        self.regularisation.allocate(p)
        if self.surface_tension.active:
            gname = getattr(self.geometry, "name", "cartesian")
            if gname not in self.surface_tension.geometries:
                from ..errors import InputError
                raise InputError(f"the {self.surface_tension.name} surface tension does not support the {gname} "
                                 f"geometry (it supports: {', '.join(self.surface_tension.geometries)})",
                                 key="physics.surface_tension", expected="csf for an axisymmetric scene")
            self.surface_tension.allocate(p, self)
            p.add("e_st")
            p.add("dedt_st")
        if "e0" not in p:
            p["e0"] = p.e.copy()
        p.add("phase", dtype=np.int8)

    def prepare(self, p, nl):
        self._nl = nl          # the lists of this build (a restart rebuilds them before any evaluation)
        self._rows = self._dormant = None
        self._slabs = None
        if self.pair_loop == "half":
            # the half-pair sweep's slabs, once per build from the build's positions (a restart rebuilds at
            # them): a pair of any list cut from this build's (sphv.neighbours.within) was no longer than the
            # build's reach then, so with slabs that wide (10 % margin) it spans at most adjacent slabs for as
            # long as the lists last, and the order of every sum is fixed by the build's positions.  Made at
            # each evaluation instead they cost 10 ms of a 135 ms step (3D benchmark, 2 threads: a sort).
            self._slabs = self._make_slabs(p)
        # the clamped particles with only clamped neighbours in this build's lists (which cover every
        # pair that can come within reach before the next build) skip the momentum sweep (not with a
        # continuity term: compute)
        if self.has("fixed"):
            fixed = p["fixed"][:p.n].astype(np.bool_)
            active, dormant = dormant_rows(fixed, p.n_real, nl.off, nl.nbr)
            if dormant.size:
                self._rows, self._dormant = active, dormant
        # thermal-only particles are never swept (not even under a continuity term), and the mechanical
        # particles' sums leave them out (momentum_sweep's mech)
        self._mech_mask = self._rows_t = self._dormant_t = None
        to = p["thermal_only"][:p.n].astype(np.bool_) if self.has("thermal_only") else None
        if to is not None and to.any():
            self._mech_mask = ~to
            real = to[:p.n_real]
            self._rows_t, self._dormant_t = np.flatnonzero(~real), np.flatnonzero(real)
            drm = real.copy()                # with the clamped rows that are dormant by the rule above
            if self._dormant is not None:
                drm[self._dormant] = True
            self._rows, self._dormant = np.flatnonzero(~drm), np.flatnonzero(drm)

    @property
    def dormant(self) -> int:
        """How many real particles the momentum sweep skips (clamped among clamped neighbours)."""
        return 0 if self._dormant is None else int(self._dormant.size)

    def fuse(self, modules):
        """Take over a pairwise conduction module's pair loop (same kernel and h): its rate is then
        accumulated in the momentum sweep and the module's own compute does nothing."""
        from ..thermal.pairwise import Pairwise
        if not self.fuse_conduction:
            return
        for mod in modules:
            if isinstance(mod, Pairwise) and mod.kernel is self.kernel and mod.h == self.h:
                self.conduction = mod
                mod.fused = True

    def _heat(self, p, ring=None):
        """The fused conduction pair term (``ring``: the (r, z) ring radii, or None), or None."""
        c = self.conduction
        if c is None:
            return None
        u, mat, kir = c.kirchhoff_args(p)
        return PairHeat(p.T, p.k, u, mat, kir, p["M_lap"], c.eta2, ring)

    def compute(self, p, nl):
        nr = p.n_real
        has_phase = self.has("f")
        kid = self.kernel.kid
        self.density_model.update(p, nl, self)
        axi = self.axisymmetric
        # over ghosts too (mirror ghosts carry their sources' reflected state, so theirs is the reflected stress)
        assemble_stress(p.rho, p.e, p["e0"], p.mat, p["phase"], self.eos_model, self.eosc, self.G, self.mu_stress, p["S"],
                        p["L"], p.n, p["P"], p["cs"], p["sig"], has_phase, self.strength, self.p_floor,
                        self.mu / 3.0 if self.viscosity.pairwise else None)
        # the density of the pair sums: rho, or in (r, z) the areal density eta = 2 pi r rho, with the ring radii
        # and the ring-weighted stress of the sweep, in one pass
        rho_s, ring, sig_s = self.geometry.ring_weighted(p, p["sig"]) if axi else (p.rho, None, p["sig"])
        B = None
        if self.corrected:
            B = p["B_corr"]
            corrected_gradient_matrix(p.x, p.m, rho_s, nr, nl.off, nl.nbr, self.box, kid, self.h, self.s, B)
            if p.ghosts is not None and p.ghosts.n:
                sync_mirrors(p, ("B_corr",))
        st = self.surface_tension
        art = None
        if self.art_eps > 0:
            artificial_stress_tensor(p["sig"], p.rho, self.art_eps, p.n, p["R_art"])
            art = ArtificialStress(p["R_art"], self.art_n, self.w_dp)
        self.dissipation.prepare(p, self.h)
        xsph = XSPH(self.xsph, self.kernel.norm(self.dim, self.h)) if self.xsph > 0 else None
        heat = self._heat(p, ring)
        cont = None if self.summation else self.dissipation.continuity_term(p, self.h)
        # a continuity term (the Riemann solver's U*) is a pressure-difference flux even at rest: no dormant rows
        rows, dormant = (self._rows, self._dormant) if cont is None else (self._rows_t, self._dormant_t)
        visc = None
        if self.viscosity.pairwise:       # each particle's viscosity where it is melt (the rule of assemble_stress)
            visc = PairViscosity(self.mu[p.mat[:p.n]] * self.liquid(p))
        if (self.pair_loop == "half" and cont is None and dormant is None
                and self._half(p, nl, rho_s, sig_s, B, heat, art, xsph, ring, visc)):
            pass
        else:
            momentum_sweep(self.box, p.x, p["v"], p.m, rho_s, sig_s, B, nr, nl.off, nl.nbr, kid, self.h, self.s,
                           self.dissipation.term(p, self.h, ring), art, heat, xsph, p["dvdt"], p["L"], p["de_av"],
                           None if heat is None else p.add("dedt"), p["xdot"] if xsph is not None else None,
                           cont, None if cont is None else p["drho_d"], p["axis_q"] if axi else None, rows,
                           visc, None if visc is None else p["de_visc"], self._mech_mask)
        if dormant is not None:             # the skipped rows: exact zeros, and their conduction
            d = dormant
            for name in ("dvdt", "L", "de_av", *(("xdot",) if xsph is not None else ()), *(("axis_q",) if axi else ()),
                         *(("de_visc",) if visc is not None else ()), *(("drho_d",) if cont is not None else ())):
                p[name][d] = 0.0
            if heat is not None:
                heat_rows(self.box, p.x, p.m, rho_s, d, nl.off, nl.nbr, kid, self.h, self.s, heat, p["dedt"])
        if st.active:
            st.apply(p, nl, self, self.liquid(p))
        if axi:
            self._hoop(p)
        mechanics_rates(p.rho, p["sig"], p["S"], p["L"], p.mat, p["phase"], self.G, nr, has_phase, self.strength,
                        p["drhodt"], p["dSdt"], p["dedt_mech"], p["de_av"])
        if visc is not None:       # the pairwise viscosity's heating (its stress power is not in sigma : L)
            p["dedt_mech"][:nr] += p["de_visc"][:nr]
        if axi:     # the work of the r-row's signed ring weight behind the axis (momentum_sweep, axis_q)
            axis_work(p["sig"], p["axis_q"], p.rho, nr, p["dedt_mech"])
        if st.active:          # the surface energy's rate: minus the capillary force's power
            p["dedt_st"][:nr] = -np.sum(p["a_st"][:nr] * p["v"][:nr], axis=1)
        if cont is not None:
            p["drhodt"][:nr] += p["drho_d"][:nr]
        if self.has("absorb"):           # an absorbing boundary: the dashpot traction as a drag on its layer
            p["dvdt"][:nr] -= p["absorb"][:nr] * p["v"][:nr]
        if self.has("anchor"):           # a viscous-spring boundary: its springs, on the same layer
            p["dvdt"][:nr] -= p["anchor"][:nr] * (p.x[:nr] - p["x_anchor"][:nr])
        if self.has("fixed"):            # clamped particles: held in place, their stress still evolves
            zero_rows(p["dvdt"], p["fixed"], nr)
            if self.xsph > 0:
                zero_rows(p["xdot"], p["fixed"], nr)

    def _make_slabs(self, p):
        """The half-pair sweep's slabs from the positions now, 1.1 x this build's reach wide."""
        from .halfpair import slabs
        return slabs(p.x, p.n_real, 1.1 * self._nl.radius, self.dim)

    def _half(self, p, nl, rho_s, sig_s, B, heat, art, xsph, ring=None, visc=None) -> bool:
        """The half-pair sweep (sphv.mechanics.halfpair) into the gather sweep's outputs; False when a listed
        pair is longer than the slabs are wide (the caller then runs the gather sweep)."""
        from .halfpair import momentum_sweep_half
        nr = p.n_real
        if self._slabs is None:          # switched to the half sweep after the build: slabs from the positions now
            self._slabs = self._make_slabs(p)
        slab, order, start = self._slabs
        ok = momentum_sweep_half(self.box, p.x, p["v"], p.m, rho_s, sig_s, B, nr, nl.off, nl.nbr, self.kernel.kid,
                                 self.h, self.s, self.dissipation.term(p, self.h, ring), art, heat, xsph, p["dvdt"],
                                 p["L"], p["de_av"], None if heat is None else p.add("dedt"),
                                 p["xdot"] if xsph is not None else None, slab, order, start,
                                 p["axis_q"] if ring is not None else None, visc,
                                 None if visc is None else p["de_visc"])
        if not ok:
            self.half_fallbacks += 1
        return bool(ok)

    def pressure_defect(self, p, nl, rows=None) -> np.ndarray:
        """D (n_real, 3): the acceleration that a uniform unit pressure exerts on each real particle under
        this mechanics' own stress operator (its kernel, corrected gradient and geometry: in (r, z) the
        ring weights, the signed r-row behind the axis and the hoop stress).  Zero in the bulk of a
        regular lattice; at a free surface the missing neighbours leave ~ -2 grad C / rho (Cartesian),
        the discrete delta function of the surface (sphv.surface_tension.balanced).  Needs the mirrors
        synced (it runs after the evaluation's own sweep).  ``rows``: the real particles to compute (int64;
        None: all), zero elsewhere."""
        nr, n = p.n_real, p.n
        axi = self.axisymmetric
        ring = self.geometry.ring_radius(p) if axi else None
        rho_s = self.geometry.pair_density(p) if axi else p.rho
        sig = np.zeros((n, 6))
        sig[:, :3] = -1.0
        if axi:
            sig *= (2.0 * np.pi * ring)[:, None]
        out = np.zeros((n, 3))
        B = p["B_corr"] if self.corrected else None
        momentum_sweep(self.box, p.x, p["v"], p.m, rho_s, sig, B, nr, nl.off, nl.nbr, self.kernel.kid, self.h, self.s,
                       None, None, None, None, out, np.zeros((n, 9)), np.zeros(n), None, None, None, None,
                       np.zeros((n, 2)) if axi else None, None if rows is None else np.asarray(rows, np.int64))
        if axi:                        # the hoop stress -sigma_tt / (rho r) with sigma_tt = -1
            on = slice(None) if rows is None else rows
            out[:nr, 0][on] += 1.0 / (p.rho[:nr][on] * np.maximum(p.x[:nr, 0][on], 1e-3 * self.h))
        return out[:nr]

    def liquid(self, p):
        """int8 over all particles: 1 where a particle is melt (the rule of ``assemble_stress``: every
        particle without strength, else the phase model's melt label)."""
        if not self.strength:
            return np.ones(p.n, np.int8)
        if self.has("f"):
            return (p["phase"][:p.n] == 2).astype(np.int8)
        return np.zeros(p.n, np.int8)

    def surface_energy(self, p) -> float:
        """The surface energy gained since the start, J: sum m e_st (0 without surface tension)."""
        if not self.surface_tension.active:
            return 0.0
        nr = p.n_real
        return float(np.sum(p.m[:nr] * p["e_st"][:nr]))

    def _hoop(self, p):
        """The hoop terms of (r, z) after the sweep: the hoop strain rate L_tt = v_r / r in the
        out-of-plane slot of L (so the continuity -rho tr L, the stress power sigma : L / rho, the
        Jaumann rate and the melt's viscous stress all see it), and the hoop stress's
        acceleration -sigma_tt / (rho r) on v_r (rho r dv_r/dt = d(r sigma_rr)/dr + d(r sigma_rz)/dz
        - sigma_tt; the pair sweep gives the divergence).  Their powers cancel particle by particle:
        -m v_r sigma_tt / (rho r) + m sigma_tt L_tt / rho = 0.  r is floored at 1e-3 h against a
        division by zero on the axis (where v_r = 0 by symmetry)."""
        hoop_terms(p.x, p["v"], p["sig"], p.rho, p.n_real, 1e-3 * self.h, p["L"], p["dvdt"])

    def absorbed_power(self, p) -> float:
        """The power the absorbing layer takes out of the body, W: sum m gamma v^2 (0 without one)."""
        if not self.has("absorb"):
            return 0.0
        nr = p.n_real
        return float(np.sum(p.m[:nr, None] * p["absorb"][:nr] * p["v"][:nr] ** 2))

    def spring_energy(self, p) -> float:
        """The energy stored in a viscous-spring boundary's springs, J: sum m kappa |x - x_anchor|^2 / 2
        (0 without one)."""
        if not self.has("anchor"):
            return 0.0
        nr = p.n_real
        return 0.5 * float(np.sum(p.m[:nr, None] * p["anchor"][:nr] * (p.x[:nr] - p["x_anchor"][:nr]) ** 2))

    def radiated_energy(self) -> float:
        """The energy carried out through an absorbing boundary since the start, J."""
        return self.budget.get("radiated_J", 0.0)

    def post_step(self, p, dt):
        nr = p.n_real
        V = self.volume(p)
        b = self.budget
        if self.has("absorb"):           # the trapezoid of the power at the step's ends (second order, as Heun)
            now = self.absorbed_power(p)
            b["radiated_J"] = b.get("radiated_J", 0.0) + 0.5 * dt * (self._p_abs + now)
            self._p_abs = now
        heat = p.m[:nr] * p["de_av"][:nr]
        b[self.dissipation.budget_key] += dt * float(np.sum(heat))
        p["q_diss"][:nr] += dt * p["de_av"][:nr]
        # the pair dissipation's heat by material and phase state (melt / solid), J
        melt = (p["phase"][:nr] == 2) if self.has("f") else np.zeros(nr, bool)
        by = np.bincount(2 * p.mat[:nr] + (~melt), weights=heat, minlength=2 * len(self.names))
        for k, name in enumerate(self.names):
            for state, col in (("melt", 0), ("solid", 1)):
                key = f"{name}/{state}"
                self.dissipation_by_group[key] = self.dissipation_by_group.get(key, 0.0) + dt * float(by[2 * k + col])
        mu = self.mu[p.mat[:nr]]
        liquid = (mu > 0) & ((not self.strength) | (self.has("f") & (p["phase"][:nr] == 2)))
        if self.viscosity.pairwise:       # the pair term's heating (>= 0 pair by pair) and the (mu/3) div v stress's
            b["viscous_J"] += dt * float(np.sum(p.m[:nr] * p["de_visc"][:nr]))
        if liquid.any():
            b["viscous_J"] += dt * viscous_power(p["L"], V, mu, liquid, nr, self.viscosity.pairwise)
        if self.strength:
            before = p["eps_p"][:nr].copy()
            Y = self.constitutive.yield_stress(p, self, nr)
            plastic_return(p["S"], p.mat, p["phase"], self.G, Y, nr, self.has("f"), p["eps_p"])
            dep = p["eps_p"][:nr] - before
            yielded = dep > 0
            w = V[yielded] * Y[yielded] * dep[yielded]
            b["plastic_J"] += float(np.sum(w))
            p["w_plastic"][:nr][yielded] += w / p.m[:nr][yielded]
        if self.regularisation.active and self._nl is not None:
            b["regularisation_J"] += self.regularisation.apply(p, self._nl, self, dt)

    def state(self) -> dict:
        return {"budget": dict(self.budget), "dissipation_by_group": dict(self.dissipation_by_group),
                "absorbed_power": self._p_abs, **carried_state(self),
                "plugins": {k: carried_state(getattr(self, k)) for k in self._PLUGINS}}

    def set_state(self, state: dict) -> None:
        self.budget.update(state.get("budget", {}))
        self.dissipation_by_group.update(state.get("dissipation_by_group", {}))
        self._p_abs = state.get("absorbed_power", 0.0)
        restore_carried(self, state)
        plugins = state.get("plugins", {})
        for k in self._PLUGINS:          # every one is set in __init__ (a no-op kind where the scene has none)
            if k in plugins:
                restore_carried(getattr(self, k), plugins[k])

    #: the sub-plug-ins whose ``carried`` attributes a restart restores
    _PLUGINS = ("surface_tension", "dissipation", "regularisation", "viscosity", "constitutive")

    def energy_budget(self, p) -> dict:
        """Energies now (J, per unit length in 2D, per unit area in 1D) and the work dissipated so far:
        kinetic; internal (sum m e: thermal + latent + stored), split into its latent part (sum m f L,
        with the liquid fraction f) and the elastic (deviatoric) strain energy; the running plastic,
        viscous and artificial-viscosity dissipation.  Fixed (clamped) particles have v = 0, so the
        boundary does no work (``fixed_boundary_work_J`` is 0 by construction) and kinetic + internal
        is the invariant."""
        nr = p.n_real
        V = self.volume(p)
        S = p["S"][:nr]
        G = np.where(self.G[p.mat[:nr]] > 0, self.G[p.mat[:nr]], np.inf)
        s2 = np.sum(S[:, :3] ** 2, axis=1) + 2 * np.sum(S[:, 3:] ** 2, axis=1)
        internal = float(np.sum(p.m[:nr] * p.e[:nr]))
        latent = float(np.sum(p.m[:nr] * p["f"][:nr] * self.L[p.mat[:nr]])) if self.has("f") else 0.0
        elastic = float(np.sum(V * s2 / (4 * G)))
        return {"kinetic_J": self.kinetic_energy(p), "internal_J": internal, "latent_J": latent,
                "elastic_deviatoric_J": elastic, "thermal_J": internal - latent - elastic,
                "fixed_boundary_work_J": 0.0, **self.budget,
                **({"surface_J": self.surface_energy(p)} if self.surface_tension.active else {}),
                **({"spring_J": self.spring_energy(p)} if self.has("anchor") else {}),
                "dissipation_by_material_and_state_J": dict(self.dissipation_by_group)}

    def stable_dt_parts(self, p, nl=None) -> dict:
        """Each limit of the time step separately (s): acoustic CFL, viscous, acceleration (inf
        where it does not apply)."""
        nr = p.n_real
        if nr == 0:
            return {"acoustic": np.inf}
        mu = self.mu[p.mat[:nr]]
        smax, a2, visc, ax = step_limits(p["cs"], p["v"], p["dvdt"], p.rho, mu, p.x, nr, self.h, self.axisymmetric)
        amax = float(np.sqrt(a2))
        parts = {}
        if self.axisymmetric:
            # (r, z): the hoop stress adds a stiffness ~ rho c^2 / r^2 (a ring's own breathing, frequency
            # ~ c / r) to the pair term's ~ 2 c / h, so the step shrinks by 1 / (1 + h / (2 r)) beside the
            # axis (half at r = dx / 2; measured: a strained drop without dissipation gained energy
            # exponentially at cfl 0.3, ran stable at 0.15)
            parts["axis"] = self.cfl * float(ax)
        if self.surface_tension.active:
            parts.update(self.surface_tension.dt_parts(p, self))
        return {**parts, "acoustic": self.cfl * self.h / smax,
                "viscous": 0.125 * visc * self.h ** 2 if visc != np.inf else np.inf,
                "acceleration": self.accel_factor * np.sqrt(self.h / amax) if amax > 0 and self.accel_factor > 0
                else np.inf}

    def kinetic_energy(self, p):
        nr = p.n_real
        return 0.5 * float(np.sum(p.m[:nr] * np.sum(p["v"][:nr] ** 2, axis=1)))
