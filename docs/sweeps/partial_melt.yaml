# Partially molten drops at 150 m/s, (r, z), 48/D: fully molten (the seed's), a solid core of half the
# radius at 1180 K, and 10 % solid inclusions of 1 um at 1180 K (seed 0).
#   sphv sweep docs/sweeps/partial_melt.yaml
name: partial-melt
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 48
  drop.velocity: 150 m/s
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
points:
  - {}
  - {drop.solid_core: {radius: 2 um, temperature: 1180 K}}
  - {drop.inclusions: {volume_fraction: 0.1, diameter: 1 um, temperature: 1180 K, seed: 0}}
out: runs/partial-melt
store: runs/seed-three-velocities/points
