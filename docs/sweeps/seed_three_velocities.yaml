# The seed's question at its three speeds, converged in resolution: (r, z) rings, the seed's
# Monaghan dissipation beside the low-dissipation Riemann solver, four resolutions.
#   sphv sweep docs/sweeps/seed_three_velocities.yaml            (resumable; --dry-run lists the points)
name: seed-three-velocities
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
points:
  - {physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}}   # the seed's preset
  - {physics.dissipation: riemann}
vary:
  drop.velocity: [100 m/s, 150 m/s, 200 m/s]
  drop.particles_per_diameter: [16, 24, 32, 48]
out: runs/seed-three-velocities
