# The substrate temperature (the seed gives none; 300 K is sphv's assumption) at 150 m/s, (r, z), 48/D.
#   sphv sweep docs/sweeps/substrate_temperature.yaml
name: substrate-temperature
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 48
  drop.velocity: 150 m/s
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
vary:
  substrate.temperature: [300 K, 500 K, 700 K]
out: runs/substrate-temperature
store: runs/seed-three-velocities/points
