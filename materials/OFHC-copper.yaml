# Oxygen-free high-conductivity (OFHC) copper at room temperature: the Taylor-cylinder experiments'
# material (Johnson & Cook 1983; House et al. 1995), with the Johnson-Cook flow stress fitted to it.
# Johnson and Cook fitted their constants partly to the same cylinder tests: a Taylor case run with this
# file against those tests is a consistency check, not a blind prediction (House et al.'s are independent).
# [V]: read in a stored copy of the source named; [M]: a handbook value given from memory, to be checked;
# [C]: computed here from the values beside it.
name: OFHC copper
description: Taylor-impact cylinders (verification, issue 49); Johnson-Cook constants after Johnson & Cook (1983)
density: 8960 kg/m^3
heat_capacity: 383 J/(kg*K)
conductivity: 386 W/(m*K)
melting_temperature: 1356 K
latent_heat: 205 kJ/kg
viscosity: 4.0 mPa*s
youngs_modulus: 123.3 GPa
shear_modulus: 46 GPa
bulk_modulus: 129 GPa
yield_stress: 90 MPa
# Johnson-Cook flow stress: (A + B eps_p^n)(1 + C ln(rate / rate0))(1 - T*^m), A = yield_stress
jc_hardening: 292 MPa
jc_hardening_exponent: 0.31
jc_rate: 0.025
jc_softening: 1.09
jc_reference_temperature: 294 K
jc_reference_strain_rate: 1 1/s
# Mie-Gruneisen (linear U_s - u_p Hugoniot)
sound_speed: 3940 m/s
hugoniot_slope: 1.49
gruneisen: 2.0
references:
  density: Uintah, src/StandAlone/inputs/MPM/MaterialData/MaterialConstOFHCCopper.xml (rho = 8960 kg/m^3) [V, docs/references.md §5c]
  heat_capacity: Uintah MaterialConstOFHCCopper.xml, c_p = 383 J/(kg K) [V, docs/references.md §5c]
  conductivity: Uintah MaterialConstOFHCCopper.xml, k = 386 W/(m K) [V, docs/references.md §5c]
  melting_temperature: Uintah JohnsonCookPlasticOFHCCopper.xml, T_melt = 1356 K [V, docs/references.md §5c]
  latent_heat: copper's heat of fusion, about 205 kJ/kg (CRC Handbook of Chemistry and Physics) [M]
  viscosity: liquid copper near its melting point, about 4 mPa s (Assael et al. 2010, J. Phys. Chem. Ref. Data 39:033105) [M]; no Taylor case melts it
  youngs_modulus: E = 9 K G / (3 K + G) from K = 129 GPa and G = 46 GPa (nu = 0.341) [C]
  shear_modulus: Uintah Cu_BU/IsotropicElasticOFHCCopper.xml, G = 46 GPa [V, docs/references.md §5c]
  bulk_modulus: Uintah Cu_BU/IsotropicElasticOFHCCopper.xml, K = 129 GPa [V, docs/references.md §5c]
  yield_stress: Johnson-Cook A = 90 MPa (Uintah JohnsonCookPlasticOFHCCopper.xml; Johnson & Cook 1983) [V, docs/references.md §5c]
  jc_hardening: Johnson-Cook B = 292 MPa (Uintah JohnsonCookPlasticOFHCCopper.xml) [V, docs/references.md §5c]
  jc_hardening_exponent: Johnson-Cook n = 0.31 (Uintah JohnsonCookPlasticOFHCCopper.xml) [V, docs/references.md §5c]
  jc_rate: Johnson-Cook C = 0.025 (Uintah JohnsonCookPlasticOFHCCopper.xml) [V, docs/references.md §5c]
  jc_softening: Johnson-Cook m = 1.09 (Uintah JohnsonCookPlasticOFHCCopper.xml) [V, docs/references.md §5c]
  jc_reference_temperature: T_room = 294 K (Uintah JohnsonCookPlasticOFHCCopper.xml) [V, docs/references.md §5c]
  jc_reference_strain_rate: 1 /s, Johnson & Cook's normalisation [V, docs/references.md §5c]
  sound_speed: bulk sound speed about 3940 m/s (docs/references.md §5c); Hugoniot intercept of copper, Marsh (1980) LASL Shock Hugoniot Data, c0 = 3.94 km/s [M]
  hugoniot_slope: copper, Marsh (1980) LASL Shock Hugoniot Data, s = 1.49 [M]
  gruneisen: copper, Gamma0 about 2.0 (Marsh 1980; Steinberg 1996 gives 2.02) [M]
