# Thermal softening at 150 m/s, (r, z), 48/D: the seed's constant Y0 against Johnson-Cook
# (iron: Armco iron's A, B, n, C, m from materials/iron.yaml; 36NHTU: no published constants, so its
# Y0 = 1.2 GPa softens linearly to zero at its 1280 K melting point, m = 1, an assumption).
#   sphv sweep docs/sweeps/softening.yaml
name: softening
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 48
  drop.velocity: 150 m/s
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
points:
  - {}
  - {physics.constitutive: {model: johnson-cook, hardening: false, rate: false, default_softening: 1.0}}
  - {physics.constitutive: {model: johnson-cook, default_softening: 1.0}}
out: runs/softening
store: runs/seed-three-velocities/points
