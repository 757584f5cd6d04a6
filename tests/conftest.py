"""Hypothesis profiles: developers explore with random examples; CI (CI=true) runs a derandomized
profile so that a landing does not hinge on which rare example a fresh machine happens to draw
(edge cases found locally get fixed in the tests or the code, as the kernel-support ones were).

Under pytest-xdist each worker runs its tests on one numba thread. Two workers that each start numba's
default two threads put four busy threads on the two cores, and numba's parallel regions then wait on
one another. Two processes at once each running 300 steps of the 256-particle ringing block
(``verification.stress.ringing_energy_gain``) took 39.5 / 37.9 s with two threads each and 1.6 / 1.5 s
with one (1.3 s with two threads alone; 2026-12-17). Results do not depend on the thread count
(``tests/test_threads.py``, and the in-process comparisons below, which set the count themselves up to
the pool's size ``numba.config.NUMBA_NUM_THREADS``). A subprocess a test starts keeps numba's default.

The suite compiles sphv's terms with ``SPHV_INLINE=never`` (:mod:`sphv.jit`; set here, before sphv is
imported, unless the environment names a flavour; subprocesses inherit it): the same bits, each term
compiled once instead of re-typed inside every sweep. The suite compiles about 80 sweep specialisations,
and from an empty numba cache the half-pair property test alone took 205 s with numba's inlining and 60 s
without (2026-12-18). ``tests/test_jit_flavours.py`` checks that the default flavour gives the same bits."""
import os

os.environ.setdefault("SPHV_INLINE", "never")

import pytest
from hypothesis import settings

settings.register_profile("ci", derandomize=True, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


#: the longest test files, from a fresh clone's `pytest --durations=0` (2026-12-25, summed per file: run 198 s,
#: quick verification 157 s, surface tension 99 s, tutorials 95 s, compile flavours 64 s of 1046 s in all):
#: collected first, so that the two xdist workers (--dist loadfile hands out files in collection order) start
#: them before the short ones and finish together (longest first) instead of one long file starting last
LONGEST_FIRST = ("test_run.py", "test_verify_quick.py", "test_surface_tension.py", "test_tutorials.py",
                 "test_jit_flavours.py", "test_sweep.py", "test_plugins.py", "test_accuracy.py",
                 "test_registry_params.py")


def pytest_collection_modifyitems(config, items):
    rank = {name: k for k, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda it: rank.get(it.path.name, len(rank)))       # stable: within a file, the file's order


@pytest.fixture(autouse=True)
def _one_numba_thread_per_xdist_worker():
    """One numba thread in each xdist worker, set in the test's own thread (numba's count is per thread)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        import numba
        numba.set_num_threads(1)
    yield
