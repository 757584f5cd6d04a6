# The sweep tutorial: two impact speeds of the (r, z) drop at 12 particles per diameter.
#   sphv sweep docs/tutorials/sweep.yaml
name: tutorial-speeds
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 12
vary:
  drop.velocity: [100 m/s, 200 m/s]
out: runs/tutorial-speeds
