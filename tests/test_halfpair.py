"""The half-pair momentum sweep (pair_loop: half, sphv.mechanics.halfpair) against the gather sweep:
every output equal to round-off on random clouds, with every pair term on (stress with the plain and
the corrected gradient, each dissipation model, artificial stress, XSPH, the fused conduction); momentum
exact; the result independent of the thread count, bit for bit."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from hypothesis import given, settings, strategies as st

from sphv.dissipation.monaghan import MonaghanAV
from sphv.dissipation.riemann import RiemannAcoustic
from sphv.kernels import KERNELS
from sphv.mechanics.halfpair import momentum_sweep_half, slabs
from sphv.mechanics.momentum import XSPH, ArtificialStress, PairViscosity, artificial_stress_tensor, momentum_sweep
from sphv.neighbours import Domain, build
from sphv.pairs import box_of
from sphv.thermal.pairwise import PairHeat
from verification.cases.mechanics import _random_cloud, cloud_corrected_matrices

ROOT = Path(__file__).resolve().parents[1]
# round-off of sums of ~100 terms of both signs, against the largest entry of the field
TOL = 1e-11


def _sweeps(seed, n, dim, kernel, diss_kind, corrected, art, xsph, ghosts, with_heat=True, with_visc=False):
    x, v, m, rho, sig, cs, h = _random_cloud(seed, n, dim, False, jitter=0.3)
    n = x.shape[0]
    rng = np.random.default_rng(seed + 1)
    k = KERNELS[kernel]
    nreal = n
    if ghosts:                                    # the last fifth stand for mirror ghosts: neighbours, not swept
        nreal = n - n // 5
    nl = build(x, k.support * h, n_query=nreal)
    s = k.norm(dim, h) / h ** 2
    box = box_of(Domain.open().length, dim)
    B = cloud_corrected_matrices(x, m, rho, h, dim, kernel) if corrected else None
    diss = {"none": None,
            "monaghan": MonaghanAV(1.0, 2.0, float(h), 0.01 * h * h, cs, rng.uniform(0.2, 1.0, n)),
            "riemann": RiemannAcoustic(3.0, True, -sig[:, 0], cs, None),
            # the reconstructed jump (sphv.dissipation.reconstruction), with random velocity gradients
            "monaghan-reconstructed": MonaghanAV(1.0, 2.0, float(h), 0.01 * h * h, cs, rng.uniform(0.2, 1.0, n),
                                                 rng.normal(0.0, 1e8, (n, 9)))}[diss_kind]
    art_t = None
    if art:
        R = np.zeros((n, 6))
        artificial_stress_tensor(np.abs(sig), rho, 0.3, n, R)
        art_t = ArtificialStress(R, 4.0, 0.5)
    xs = XSPH(0.5, k.norm(dim, h)) if xsph else None
    T = rng.uniform(300, 1500, n)
    kk = rng.uniform(10, 50, n)
    mat = rng.integers(0, 2, n).astype(np.int32)
    heat = PairHeat(T, kk, kk * T, mat, True, rng.uniform(0.9, 1.1, n), (0.1 * h) ** 2, None) if with_heat else None
    visc = PairViscosity(rng.uniform(0.0, 2e-2, n) * (rng.random(n) < 0.7)) if with_visc else None
    out = {}
    for mode in ("gather", "half"):
        dvdt, L, eav, dedt, xdot = np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n), np.zeros(n), np.zeros((n, 3))
        ev = np.zeros(n)
        if mode == "gather":
            momentum_sweep(box, x, v, m, rho, sig, B, nreal, nl.off, nl.nbr, k.kid, h, s, diss, art_t, heat, xs,
                           dvdt, L, eav, dedt, xdot if xsph else None, None, None, None, None, visc,
                           ev if with_visc else None)
        else:
            slab, order, start = slabs(x, nreal, 1.01 * k.support * h, dim)
            assert momentum_sweep_half(box, x, v, m, rho, sig, B, nreal, nl.off, nl.nbr, k.kid, h, s, diss, art_t, heat,
                                       xs, dvdt, L, eav, dedt, xdot if xsph else None, slab, order, start, None, visc,
                                       ev if with_visc else None)
        out[mode] = {"dvdt": dvdt[:nreal], "L": L[:nreal], "eav": eav[:nreal], "dedt": dedt[:nreal],
                     "xdot": xdot[:nreal], "de_visc": ev[:nreal]}
    return out, m[:nreal]


#: the term combinations checked (each is a compile of both sweeps, so a few that together switch every
#: term on): (dim, dissipation, corrected gradient, artificial stress, XSPH, conduction, pairwise viscosity)
COMBOS = [(3, "monaghan", False, True, True, True, False), (2, "riemann", True, False, False, True, True),
          (2, "monaghan-reconstructed", False, False, True, False, False), (1, "none", False, True, False, True, False)]


@settings(max_examples=12, deadline=None)
@given(seed=st.integers(0, 2 ** 31), n=st.integers(20, 250), kernel=st.sampled_from(["cubic", "quintic", "wendland2"]),
       ghosts=st.booleans(), combo=st.sampled_from(COMBOS))
def test_half_pair_sweep_equals_the_gather_sweep(seed, n, kernel, ghosts, combo):
    dim, diss, corrected, art, xsph, heat, visc = combo
    out, m = _sweeps(seed, n, dim, kernel, diss, corrected, art, xsph, ghosts, heat, visc)
    for f, g in out["gather"].items():
        scale = np.abs(g).max()
        assert np.abs(out["half"][f] - g).max() <= TOL * max(scale, 1e-300), f
    if not ghosts:      # an isolated cloud: the pair forces cancel (to round-off of the largest force)
        p = (m[:, None] * out["half"]["dvdt"]).sum(0)
        assert np.abs(p).max() <= 1e-12 * np.abs(m[:, None] * out["half"]["dvdt"]).sum()


_THREADS = """
import sys, numpy as np
from tests.test_halfpair import _sweeps
out, _ = _sweeps(7, 400, int(sys.argv[1]), "quintic", "monaghan", False, True, True, True, True)
np.savez(sys.argv[2], **out["half"])
"""


def test_half_pair_sweep_does_not_depend_on_the_thread_count(tmp_path):
    for dim in (3,):                  # the 3D combination of COMBOS (compiled already)
        res = []
        for t in (1, 2):
            f = tmp_path / f"h{dim}_{t}.npz"
            env = dict(os.environ, NUMBA_NUM_THREADS=str(t))
            r = subprocess.run([sys.executable, "-c", _THREADS, str(dim), str(f)], cwd=ROOT, env=env,
                               capture_output=True, text=True, timeout=600)
            assert r.returncode == 0, r.stderr[-2000:]
            with np.load(f) as z:
                res.append({k: z[k] for k in z.files})
        for k in res[0]:
            assert np.array_equal(res[0][k], res[1][k]), (dim, k)


def test_a_pair_longer_than_a_slab_is_refused():
    x, v, m, rho, sig, cs, h = _random_cloud(3, 200, 2, True, jitter=0.3)
    n = x.shape[0]
    k = KERNELS["cubic"]
    nl = build(x, k.support * h)
    slab, order, start = slabs(x, n, 0.3 * k.support * h, 2)        # slabs narrower than the pairs
    z3, z9, z1 = np.zeros((n, 3)), np.zeros((n, 9)), np.zeros(n)
    assert not momentum_sweep_half(box_of(Domain.open().length, 2), x, v, m, rho, sig, None, n, nl.off, nl.nbr, k.kid,
                                   h, k.norm(2, h) / h ** 2, None, None, None, None, z3, z9, z1, None, None, slab, order,
                                   start)


def test_half_pair_sweep_in_rz_equals_the_gather_sweep():
    """An (r, z) drop a few steps into its impact (ring-weighted fields, ghosts behind the axis, the axis
    term): every output of the mechanics' evaluation equal to round-off."""
    from sphv.scene import build, load_scene
    from sphv.solver import Solver
    p, mods, kw, _ = build(load_scene(None, overrides={"geometry": "axisymmetric", "drop.particles_per_diameter": 16,
                                                       "physics.dissipation": "riemann"}))
    s = Solver(p, mods, **kw)
    dt = 0.5 * s.stable_dt()
    for _ in range(30):
        s.step(dt)
    mech, nl = s.modules[0], s.nl_now()
    out = {}
    # the scene's surface tension carries its curvature as state, one spreading sweep per evaluation: both
    # evaluations start from the same carried values
    kbar = s.p["st_kbar"].copy() if "st_kbar" in s.p else None
    for loop in ("gather", "half"):
        mech.pair_loop = loop
        if kbar is not None:
            s.p["st_kbar"][:] = kbar
        mech.compute(s.p, nl)
        out[loop] = {f: s.p[f][:s.p.n_real].copy() for f in ("dvdt", "L", "de_av", "dedt", "axis_q", "dedt_mech")}
    assert mech.half_fallbacks == 0
    for f, g in out["gather"].items():
        assert np.abs(out["half"][f] - g).max() <= TOL * max(np.abs(g).max(), 1e-300), f
