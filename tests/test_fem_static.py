"""The viscous-spring boundary's static stiffness (sphv.boundaries.boussinesq_stiffness), checked in
the continuum with scikit-fem (verification/fem_static.py): an elastic cylinder under a uniform
circular load settles as Johnson's half-space when it is large, and with its bottom on sphv's
springs a shallow one settles nearly as the half-space does, where a clamped bottom is far stiffer."""
import numpy as np

from verification.fem_static import half_space, settlement

G, NU, P, A = 82e9, 0.29, 1e9, 4e-6          # iron's G, a Poisson ratio of 0.29, 1 GPa over 4 um


def test_large_cylinder_settles_as_the_half_space():
    """The truncation error falls as a / L (the far field of the load decays as 1 / R): measured
    1.3e-2, 3.2e-3, 8.0e-4 at L = 40, 160, 640 a with the springs below; the mesh (4 cells on the
    load's radius, graded) is converged to 2e-4 there (8 cells)."""
    w0 = half_space(G, NU, P, A)[0]
    Ls = np.array([40.0, 160.0, 640.0])
    err = np.array([abs(settlement(G, NU, P, A, L * A, L * A, "spring", n=4)[0] / w0 - 1) for L in Ls])
    orders = np.log(err[:-1] / err[1:]) / np.log(Ls[1:] / Ls[:-1])
    assert np.all(orders >= 0.9), orders            # first order in a / L (measured 1.08, 1.00)
    assert err[-1] <= 2e-3, err                     # measured 8e-4 (1e-3 of mesh and truncation together)


def test_springs_carry_the_load_as_the_iron_below():
    """A cylinder 3-6 um deep (0.75-1.5 load radii) and 40 load radii wide: on the springs it settles
    within 10 % of the half-space (they are Boussinesq's ratio for a point load; for a load as wide
    as the depth the measured excess is +5 to +9 %), on a clamped bottom 40-67 % less (the control)."""
    w0 = half_space(G, NU, P, A)[0]
    for d in (3e-6, 4e-6, 6e-6):
        s = settlement(G, NU, P, A, 40 * A, d, "spring", n=4)[0] / w0 - 1
        c = settlement(G, NU, P, A, 40 * A, d, "clamped", n=4)[0] / w0 - 1
        assert abs(s) <= 0.10, (d, s)
        assert c <= -0.3, (d, c)
