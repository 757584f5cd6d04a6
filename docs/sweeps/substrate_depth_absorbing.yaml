# The substrate-depth control with the absorbing bottom (case B1) instead of the clamped one
# (150 m/s, (r, z), 32/D).
#   sphv sweep docs/sweeps/substrate_depth_absorbing.yaml
name: substrate-depth-absorbing
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 32
  drop.velocity: 150 m/s
  substrate.bottom: absorbing
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
vary:
  substrate.thickness: [6 um, 9 um, 12 um]
out: runs/substrate-depth-absorbing
store: runs/seed-three-velocities/points
