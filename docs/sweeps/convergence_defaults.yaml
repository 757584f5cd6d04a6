# Today's default scene, converged in resolution: the data the error model of each reported measure is fitted
# to (issue 48). (r, z) rings, every other key at its default (Monaghan dissipation with Balsara's switch,
# half-pair sweep, balanced CSF surface tension); the seed's three speeds at 16-64 particles per diameter,
# and 128/D at 150 m/s (the level the tolerance's promise is checked against: stopped after 95 min on two
# threads at 92.6 ns, before its impact stage ended; its fixed-moment measures are in the model, and the sweep
# resumes it from its checkpoint).
#   sphv sweep docs/sweeps/convergence_defaults.yaml --workers 2        (resumable; --dry-run lists the points)
#   python -m sphv.accuracy fit runs/convergence-defaults               (refits sphv/data/error_model.json)
name: convergence-defaults
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
points:
  - {drop.particles_per_diameter: 128, drop.velocity: 150 m/s}
  - {drop.particles_per_diameter: 64, drop.velocity: 150 m/s}
  - {drop.particles_per_diameter: 64, drop.velocity: 100 m/s}
  - {drop.particles_per_diameter: 64, drop.velocity: 200 m/s}
  - {drop.particles_per_diameter: 48, drop.velocity: 150 m/s}
  - {drop.particles_per_diameter: 48, drop.velocity: 100 m/s}
  - {drop.particles_per_diameter: 48, drop.velocity: 200 m/s}
  - {drop.particles_per_diameter: 32, drop.velocity: 150 m/s}
  - {drop.particles_per_diameter: 32, drop.velocity: 100 m/s}
  - {drop.particles_per_diameter: 32, drop.velocity: 200 m/s}
  - {drop.particles_per_diameter: 24, drop.velocity: 150 m/s}
  - {drop.particles_per_diameter: 24, drop.velocity: 100 m/s}
  - {drop.particles_per_diameter: 24, drop.velocity: 200 m/s}
  - {drop.particles_per_diameter: 16, drop.velocity: 150 m/s}
  - {drop.particles_per_diameter: 16, drop.velocity: 100 m/s}
  - {drop.particles_per_diameter: 16, drop.velocity: 200 m/s}
out: runs/convergence-defaults
