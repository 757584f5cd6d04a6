"""Heat-conduction schemes (registry kind ``thermal``).

Each scheme computes the conduction part of de/dt (specific internal energy rate, W/kg) of the
real particles from T, k, m, rho and the neighbour list, and owns its stable time step.  To add a
scheme: a module here with a class registered as ``@register("thermal", "name", params=[...])``
that has ``reads``, ``writes``, ``prepare(p, nl)``, ``compute(p, nl)`` and ``stable_dt(p, nl)``.
"""
