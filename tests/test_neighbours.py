"""Cell-linked lists give exactly cKDTree's neighbour sets (ties within 1e-9 of the radius, which
either answer may round either way, excepted)."""
import numpy as np
from hypothesis import given, settings, strategies as st
from scipy.spatial import cKDTree

from sphv.neighbours import Domain, build


def _check(x, radius, domain=None, boxsize=None):
    nl = build(x, radius, domain)
    tree = cKDTree(x, boxsize=boxsize)
    ref = tree.query_ball_point(x, radius * (1 + 1e-9))
    for i in range(len(x)):
        mine = set(nl.nbr[nl.off[i]:nl.off[i + 1]].tolist())
        assert len(mine) == nl.off[i + 1] - nl.off[i], "duplicate neighbour"
        theirs = set(ref[i]) - {i}
        diff = mine ^ theirs
        for j in diff:      # only ties are allowed to differ
            d = x[i] - x[j]
            if boxsize is not None:
                d -= boxsize * np.rint(d / boxsize)
            assert abs(np.linalg.norm(d) - radius) <= 1e-9 * radius, (i, j, np.linalg.norm(d), radius)


dims = st.sampled_from([1, 2, 3])


@settings(max_examples=40, deadline=None)
@given(dim=dims, n=st.integers(1, 300), seed=st.integers(0, 2 ** 31), radius=st.floats(0.01, 0.6),
       kind=st.sampled_from(["uniform", "clustered", "one-cell", "faces", "lattice"]))
def test_open_box_matches_ckdtree(dim, n, seed, radius, kind):
    rng = np.random.default_rng(seed)
    if kind == "uniform":
        x = rng.random((n, dim))
    elif kind == "clustered":
        c = rng.random((3, dim))
        x = c[rng.integers(0, 3, n)] + 0.01 * rng.standard_normal((n, dim))
    elif kind == "one-cell":
        x = 0.5 + 0.1 * radius * rng.random((n, dim))
    elif kind == "faces":       # coordinates on multiples of the radius: on cell faces
        x = radius * rng.integers(0, 5, (n, dim)).astype(float)
    else:
        x = radius * 0.5 * np.indices([max(2, int(round(n ** (1 / dim))))] * dim).reshape(dim, -1).T.astype(float)
    _check(x, radius)


@settings(max_examples=40, deadline=None)
@given(dim=dims, n=st.integers(1, 300), seed=st.integers(0, 2 ** 31), frac=st.floats(0.01, 0.5),
       kind=st.sampled_from(["uniform", "clustered", "faces"]))
def test_periodic_box_matches_ckdtree(dim, n, seed, frac, kind):
    rng = np.random.default_rng(seed)
    L = np.array([1.0, 1.3, 0.9][:dim])
    radius = frac * L.min()
    if kind == "uniform":
        x = rng.random((n, dim)) * L
    elif kind == "clustered":
        x = (0.02 * rng.standard_normal((n, dim)) + 0.99 * L) % L
    else:
        x = (radius * rng.integers(0, 20, (n, dim))) % L
    x = np.where(x >= L, 0.0, x)
    dom = Domain.box([0.0] * dim, L, [True] * dim)
    _check(x, radius, dom, boxsize=L)


def test_order_is_deterministic_and_thread_independent():
    import numba
    rng = np.random.default_rng(3)
    x = rng.random((3000, 3))
    a = build(x, 0.08)
    old = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        b = build(x, 0.08)
    finally:
        numba.set_num_threads(old)
    assert np.array_equal(a.off, b.off) and np.array_equal(a.nbr, b.nbr)


def test_short_periodic_axis_is_refused():
    import pytest
    with pytest.raises(ValueError, match="twice the neighbour radius"):
        build(np.zeros((3, 1)), 0.6, Domain.box([0.0], [1.0], [True]))
