"""sphv: verification-first SPH for thermo-mechanics with phase change.

Layout: ``kernels`` (smoothing kernels), ``neighbours`` (cell lists), ``particles`` (state),
``boundaries`` (walls, ghosts), ``thermal/`` (conduction schemes), ``phase`` (energy laws),
``integrators``, ``solver`` (assembles modules), ``materials`` and ``units`` (YAML input),
``registry`` (plug-ins by kind and name), ``cli`` (the ``sphv`` command).
"""
__version__ = "0.1.0"
