"""Thermo-mechanics: the seed's symmetrised momentum equation (eq. 11) with Monaghan
artificial viscosity, and the velocity gradient that makes its energy equation (eq. 8) exact."""
