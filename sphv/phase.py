"""Energy laws T(e) (registry kind ``phase``): how temperature follows from specific internal energy.

``none``: no phase change, e = c T (c per particle). The Stefan module adds ``enthalpy`` and others.
"""
from __future__ import annotations

import numpy as np

from .registry import register


@register("phase", "none")
class NoPhase:
    """No phase change: sensible heat only, T = e / c."""

    reads = ("e", "c")
    writes = ("T",)

    def temperature(self, p):
        nr = p.n_real
        np.divide(p.e[:nr], p.c[:nr], out=p.T[:nr])

    def energy(self, p):
        """Set e from T (initial conditions)."""
        p.e[:] = p.c * p.T
