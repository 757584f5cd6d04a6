# 36NHTU steel drop of the seed paper (Gerasimov, Cherepanov, Krektuleva, Barashkov,
# "Simulation of viscous melt drop crystallization by the SPH method"), values as the seed gives
# them, taken there from Kikoin, Table of Physical Quantities (Atomizdat, 1976).
# Known inconsistencies (docs/references.md §0): E and G imply nu = 0.43 and
# K = 467 GPa (about 3x real steel); T_m = 1280 K and L = 84 J/g are well below iron's values.
# sphv uses them as given, to reproduce the seed.
name: 36NHTU steel (seed values)
description: Fe-36Ni-Cr-Ti-Al precision alloy (probably 36NKhTYu); melt drop of the seed study
density: 7.87 g/cm^3
heat_capacity: 0.56 J/(g*K)
conductivity: 28 W/(m*K)
melting_temperature: 1280 K
latent_heat: 84 J/g
viscosity: 5.4 mPa*s
youngs_modulus: 200 GPa
shear_modulus: 70 GPa
yield_stress: 1.2 GPa
surface_tension: 1.8 N/m
references:
  density: seed paper, from Kikoin (1976)
  heat_capacity: seed paper ("0.56 J/g", read as J/(g K))
  conductivity: seed paper
  melting_temperature: seed paper
  latent_heat: seed paper
  viscosity: seed paper ("5.4 mPa/s", read as mPa s)
  youngs_modulus: seed paper
  shear_modulus: seed paper
  yield_stress: seed paper, dynamic yield Y0
  surface_tension: docs/references.md §4a (typical liquid steel value used there for We); not in the seed
  sound_speed: SS 304 Hugoniot, Kinslow (docs/references.md §6) [V there]; a stand-in, not 36NHTU data
  hugoniot_slope: SS 304 Hugoniot, Kinslow (docs/references.md §6)
  gruneisen: SS 304, Kinslow (docs/references.md §6)
# Mie-Gruneisen parameters: the seed gives none; a stainless steel Hugoniot (SS 304, Kinslow, as
# collected in docs/references.md §6) stands in for the Fe-Ni alloy.
sound_speed: 4569 m/s
hugoniot_slope: 1.49
gruneisen: 2.17
