"""Hypothesis profiles: developers explore with random examples; CI (CI=true) runs a derandomized
profile so that a landing does not hinge on which rare example a fresh machine happens to draw
(edge cases found locally get fixed in the tests or the code, as the kernel-support ones were)."""
import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")
