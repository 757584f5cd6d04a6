# Today's default scene, converged in resolution: the data an error model of each reported measure is fitted
# to (issue 48). (r, z) rings, every other key at its default (Monaghan dissipation with Balsara's switch,
# half-pair sweep, balanced CSF surface tension), the seed's three speeds, five resolutions; 128/D at 150 m/s
# is the next level to add (about 73 min on one thread).
#   sphv sweep docs/sweeps/convergence_defaults.yaml --workers 2        (resumable; --dry-run lists the points)
name: convergence-defaults
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
vary:
  drop.particles_per_diameter: [64, 48, 32, 24, 16]
  drop.velocity: [150 m/s, 100 m/s, 200 m/s]
out: runs/convergence-defaults
