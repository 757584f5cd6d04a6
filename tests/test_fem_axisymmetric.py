"""The r-weighted (axisymmetric) scikit-fem reference that A4 judges the (r, z) SPH against is itself
checked against an analytic solution: a sphere cooling with its surface held at Ts (the Fourier series
of Carslaw & Jaeger, docs/references.md §10c), no phase change (iron below its melting point)."""
import numpy as np
import pytest

from verification.cases.axisymmetric import FO, R_BODY, T0, TS, sphere_exact
from verification.cases.common import seed_material
from verification.fem import half_disc_mesh, stefan_fem


def _sphere_error(n, axisymmetric):
    _, iron = seed_material()
    alpha = iron.conductivity / (iron.density * iron.heat_capacity)
    t = FO * R_BODY ** 2 / alpha
    m = half_disc_mesh(R_BODY, n)
    d = np.hypot(*m.p)
    bnd = np.flatnonzero(d > R_BODY * (1 - 1e-9))
    T, _, info = stefan_fem(m, np.zeros(m.t.shape[1], int), [iron], T0, t, 4 * n,
                            dirichlet=(bnd, np.full(bnd.size, TS)), axisymmetric=axisymmetric)
    w = info["W"][:, 0]                     # lumped (ring) masses: the volume-weighted L2
    return float(np.sqrt(np.sum(w * (T - sphere_exact(d, t, alpha)) ** 2) / np.sum(w)) / (T0 - TS))


def test_r_weighted_fem_converges_to_the_sphere_series_at_second_order():
    errs = np.array([_sphere_error(n, True) for n in (10, 20, 40)])
    orders = np.log2(errs[:-1] / errs[1:])
    # P1 elements, BDF2 with the step halved with h: second order (measured 1.89, 1.96; 1.8 allows the
    # pre-asymptotic coarsest level); 1e-3 of T0 - Ts at R/40 (measured 1.8e-4)
    assert np.all(orders >= 1.8), orders
    assert errs[-1] <= 1e-3, errs


def test_the_plane_weak_form_is_not_the_sphere():
    # the same section without the ring weight is an infinite prism: 5.6 % off at every mesh (so the test
    # above can fail, and the weight is what makes it pass)
    assert _sphere_error(20, False) >= 0.03


def test_axisymmetric_refuses_a_mesh_across_the_axis():
    from skfem import MeshTri
    _, iron = seed_material()
    m = MeshTri().translated((-0.5, 0.0))
    with pytest.raises(ValueError, match="half-plane"):
        stefan_fem(m, np.zeros(m.t.shape[1], int), [iron], 300.0, 1e-9, 2, axisymmetric=True)
