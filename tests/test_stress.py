"""`sphv stress`: the bisection finds a stability limit it is given, and the quick disorder sweep
runs through the command line and writes its report."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from verification.stress import bisect_stable

ROOT = Path(__file__).resolve().parents[1]


@settings(max_examples=50, deadline=None)
@given(limit=st.floats(0.06, 3.9))
def test_bisection_brackets_the_limit(limit):
    f_ok, f_bad, trials = bisect_stable(lambda f: f <= limit, lo=0.05, hi=4.0, iters=8)
    assert f_ok <= limit < f_bad
    assert f_bad / f_ok <= (4.0 / 0.05) ** (0.5 ** 8) * (1 + 1e-12)      # the log-bisection's bracket after 8 halvings
    assert all((f <= limit) == good for f, good in trials)


def test_bisection_edges():
    assert bisect_stable(lambda f: False)[0] == 0.0
    assert bisect_stable(lambda f: True)[0] == 4.0


def test_stress_disorder_through_the_cli(tmp_path):
    r = subprocess.run([sys.executable, "-m", "sphv.cli", "stress", "--quick", "--sweep", "disorder", "--out",
                        str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    rows = json.loads((tmp_path / "stress.json").read_text())
    heat = [r for r in rows if r["operator"].startswith("conduction")]
    assert [r["jitter_dx"] for r in heat] == [0.0, 0.1, 0.2, 0.3]
    # the ordered lattice meets the verified 1 % (C1's smooth-data tolerance); disorder raises the error
    assert heat[0]["L2_error"] <= 0.01 and heat[-1]["L2_error"] > heat[0]["L2_error"]
    for grad in ("standard", "corrected"):       # the elastic wave speed: M3's 2 % ordered, worse disordered
        wave = [r for r in rows if r["operator"].startswith("elastic") and grad in r["operator"]]
        assert [r["jitter_dx"] for r in wave] == [0.0, 0.1, 0.3]
        assert wave[0]["L2_error"] <= 0.02 and wave[-1]["L2_error"] > wave[0]["L2_error"]
    # S1's Stefan front on the ordered strip meets S1's 1 % and one spacing; disorder moves it further off
    front = [r for r in rows if r["operator"].startswith("Stefan")]
    assert [r["jitter_dx"] for r in front] == [0.0, 0.1, 0.3]
    assert front[0]["L2_error"] <= 0.01 and front[0]["front_max_dx"] <= 1.0
    assert front[-1]["L2_error"] > front[0]["L2_error"]
    assert "Particle disorder" in (tmp_path / "stress.md").read_text()
    assert (tmp_path / "stress_disorder.png").stat().st_size > 0


def test_unknown_stress_sweep_is_bad_input(tmp_path):
    r = subprocess.run([sys.executable, "-m", "sphv.cli", "stress", "--sweep", "nope", "--out", str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "--sweep" in r.stderr


def test_explain_warns_outside_the_mapped_region():
    from sphv.scene import explain, load_scene
    w = explain(load_scene(None, overrides={"drop.velocity": "3000 m/s", "drop.particles_per_diameter": 8,
                                             "physics.integrator": "euler"}))["warnings"]
    assert any("velocity" in x for x in w) and any("particles per diameter" in x for x in w)
    assert any("cfl" in x and "euler" in x for x in w)      # forward Euler is stable only below the default step
    # 16/D runs well but its spread is 16 % short of 32/D's (the resolution map): said; 32/D is inside
    rz = {"geometry": "axisymmetric", "substrate.sides": "absorbing"}
    w = explain(load_scene(None, overrides={"drop.particles_per_diameter": 16, **rz}))["warnings"]
    assert len(w) == 1 and "16 % below" in w[0]
    w = explain(load_scene(None, overrides={"drop.particles_per_diameter": 32, **rz}))["warnings"]
    assert w == []


def test_explain_warns_for_an_integrator_that_feeds_undamped_modes():
    """Heun (or Euler) with a pair dissipation that leaves small oscillations undamped gains energy on
    long runs (tests/test_integrators.py): explain says so and names rk3; rk3, or Monaghan's term, is quiet."""
    from sphv.scene import explain, load_scene
    base = {"drop.particles_per_diameter": 32, "geometry": "axisymmetric", "substrate.sides": "absorbing"}
    for diss in ("riemann", "none"):
        w = explain(load_scene(None, overrides={**base, "physics.dissipation": diss}))["warnings"]
        assert len(w) == 1 and "rk3" in w[0] and diss in w[0], w
        w = explain(load_scene(None, overrides={**base, "physics.dissipation": diss, "physics.integrator": "rk3"}))
        assert w["warnings"] == []
    assert explain(load_scene(None, overrides={**base, "physics.dissipation": "monaghan"}))["warnings"] == []


def test_explain_warns_that_an_absorbing_interface_moves_the_drops_answer():
    from sphv.scene import explain, load_scene
    base = {"drop.particles_per_diameter": 32, "geometry": "axisymmetric", "substrate.mechanical_depth": "4 um",
            "substrate.sides": "absorbing"}
    assert explain(load_scene(None, overrides=base))["warnings"] == []
    w = explain(load_scene(None, overrides={**base, "substrate.mechanical_interface": "absorbing"}))["warnings"]
    assert len(w) == 1 and "mechanical_interface" in w[0] and "static stiffness" in w[0]


def test_explain_warns_that_a_free_side_ring_reflects_onto_the_axis():
    """(r, z), free sides: the side ring's reflection converges on the splat; a block whose surface wave is
    back before 0.8 D0/V is warned of (measured: 32 / 64 um free read the spread at D0/V 0.9 / 0.4 % low
    against 128 / 256 um). The return time is 2 r / c_R, c_R from Viktorov's formula: checked here against
    the closed-form roots of Rayleigh's equation."""
    from sphv.scene import explain, load_scene
    from sphv.stability import rayleigh_speed, side_return_time
    # squared, Rayleigh's equation is the cubic x^3 - 8 x^2 + (24 - 16 a) x - 16 (1 - a) = 0, x = (c_R / c_s)^2,
    # a = (c_s / c_p)^2: nu = 0 (a = 1/2) factors as (x - 2)(x^2 - 6 x + 4), x = 3 - sqrt 5; nu = 1/4 (a = 1/3)
    # as (x - 4)(3 x^2 - 12 x + 8), x = 2 - 2 / sqrt 3 (Rayleigh 1885: c_R = 0.9194 c_s); nu -> 1/2 (a = 0):
    # the cubic's root in (0, 1) by numpy's companion matrix, 0.9553^2
    incompressible = [r.real for r in np.roots([1.0, -8.0, 24.0, -16.0]) if abs(r.imag) < 1e-12 and 0 < r.real < 1]
    for nu, x in ((0.0, 3.0 - np.sqrt(5.0)), (0.25, 2.0 - 2.0 / np.sqrt(3.0)), (0.5 - 1e-12, incompressible[0])):
        assert abs(rayleigh_speed(1.0, nu) - np.sqrt(x)) < 1e-9, nu
    rz = {"geometry": "axisymmetric", "drop.particles_per_diameter": 32}
    for width, sides, warned in (("32 um", "free", True), ("64 um", "free", True), ("128 um", "free", False),
                                 ("32 um", "absorbing", False)):
        sc = load_scene(None, overrides={**rz, "substrate.width": width, "substrate.sides": sides})
        w = [x for x in explain(sc)["warnings"] if "side ring" in x]
        assert bool(w) == warned, (width, sides, w)
    sc = load_scene(None, overrides=rz)
    t = side_return_time(sc)
    assert 10e-9 < t < 12e-9          # 2 x 16 um at c_R ~ 2.9 km/s (iron: G 82 GPa, 7 870 kg/m^3, nu 0.18: 2.92 km/s)
    assert not [x for x in explain(load_scene(None, overrides={"drop.particles_per_diameter": 32}))["warnings"]
                if "side ring" in x]                  # a quarter's flat faces do not focus: no warning
