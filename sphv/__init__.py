"""sphv: verification-first SPH for thermo-mechanics with phase change.

Layout: ``kernels`` (smoothing kernels), ``neighbours`` (cell lists), ``pairs`` (the pair engine:
shared pair geometry, composable terms), ``particles`` (state), ``geometry`` (coordinates: weights,
mirrors, source terms), ``boundaries`` (walls, ghosts), ``eos``, ``dissipation/``,
``regularisation/`` (particle shifting), ``mechanics/``
(the seed preset), ``thermal/`` (conduction schemes), ``phase`` (energy laws), ``integrators``,
``solver`` (assembles modules), ``materials`` and ``units`` (YAML input), ``registry`` (plug-ins by
kind and name), ``jit`` (how the terms compile into the sweeps), ``cli`` (the ``sphv`` command).
"""
from . import _cache  # noqa: F401  (a numba cache index naming a plug-in that is gone is a miss, not a crash)

__version__ = "0.1.0"
