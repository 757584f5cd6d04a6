# Pure iron substrate at room temperature. The seed names only "an iron substrate".
name: iron (pure, alpha-Fe)
description: substrate of the seed study
density: 7870 kg/m^3
heat_capacity: 447 J/(kg*K)
conductivity: 80.2 W/(m*K)
melting_temperature: 1811 K
latent_heat: 247 kJ/kg
viscosity: 5.5 mPa*s
youngs_modulus: 211 GPa
shear_modulus: 82 GPa
yield_stress: 175 MPa
references:
  density: Incropera & DeWitt, Fundamentals of Heat and Mass Transfer, Table A.1, pure iron at 300 K
  heat_capacity: Incropera & DeWitt, Table A.1, pure iron at 300 K
  conductivity: Incropera & DeWitt, Table A.1, pure iron at 300 K
  melting_temperature: pure iron, standard handbook value (CRC Handbook of Chemistry and Physics)
  latent_heat: pure iron heat of fusion ~247 kJ/kg (docs/references.md §0, [M]; CRC Handbook)
  viscosity: liquid iron near its melting point, ~5.5 mPa s (Assael et al. 2006, J. Phys. Chem. Ref. Data 35:285) [M]
  youngs_modulus: pure iron, ~211 GPa (CRC Handbook) [M]
  shear_modulus: pure iron, ~82 GPa (CRC Handbook) [M]
  yield_stress: Johnson & Cook (1983) Armco iron, A = 175 MPa (docs/references.md §5e) [M]
  jc_hardening: Johnson & Cook (1983) Armco iron, B = 380 MPa (docs/references.md §5e) [M]
  jc_hardening_exponent: Johnson & Cook (1983) Armco iron, n = 0.32 (docs/references.md §5e) [M]
  jc_rate: Johnson & Cook (1983) Armco iron, C = 0.060 (docs/references.md §5e) [M]
  jc_softening: Johnson & Cook (1983) Armco iron, m = 0.55 (docs/references.md §5e; Uintah lists 1.44, needs checking) [M]
  jc_reference_temperature: room temperature, taken as 300 K (the paper's T_room; the substrate's initial temperature)
  jc_reference_strain_rate: 1 /s, Johnson & Cook's normalisation
  sound_speed: Fe, Meyers, as collected in docs/references.md §6 (valid above 13 GPa)
  hugoniot_slope: Fe, Meyers (docs/references.md §6)
  gruneisen: Fe, Meyers (docs/references.md §6)
# Mie-Gruneisen: Fe above the 13 GPa alpha-epsilon transition (Meyers, docs/references.md §6); below it
# pure iron's Hugoniot has a kink, so these overstate the low-pressure compressibility.
sound_speed: 3570 m/s
hugoniot_slope: 1.92
gruneisen: 1.8
# Johnson-Cook flow stress (used by physics.constitutive: johnson-cook; the seed's solid ignores them)
jc_hardening: 380 MPa
jc_hardening_exponent: 0.32
jc_rate: 0.060
jc_softening: 0.55
jc_reference_temperature: 300 K
jc_reference_strain_rate: 1 1/s
