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
  latent_heat: pure iron heat of fusion ~247 kJ/kg (REFERENCES.md section 0, [M]; CRC Handbook)
  viscosity: liquid iron near its melting point, ~5.5 mPa s (Assael et al. 2006, J. Phys. Chem. Ref. Data 35:285) [M]
  youngs_modulus: pure iron, ~211 GPa (CRC Handbook) [M]
  shear_modulus: pure iron, ~82 GPa (CRC Handbook) [M]
  yield_stress: Johnson & Cook (1983) Armco iron, A = 175 MPa (REFERENCES.md 5e) [M]
  sound_speed: Fe, Meyers, as collected in REFERENCES.md 6 (valid above 13 GPa)
  hugoniot_slope: Fe, Meyers (REFERENCES.md 6)
  gruneisen: Fe, Meyers (REFERENCES.md 6)
# Mie-Gruneisen: Fe above the 13 GPa alpha-epsilon transition (Meyers, REFERENCES.md 6); below it
# pure iron's Hugoniot has a kink, so these overstate the low-pressure compressibility.
sound_speed: 3570 m/s
hugoniot_slope: 1.92
gruneisen: 1.8
