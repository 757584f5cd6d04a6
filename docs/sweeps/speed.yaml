# The speed sweep: 50-300 m/s in 25 m/s steps, (r, z) at 48 per diameter (about 25 minutes on 2 cores).
#   sphv sweep docs/sweeps/speed.yaml
name: speed
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 48
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
vary:
  drop.velocity: [50 m/s, 75 m/s, 100 m/s, 125 m/s, 150 m/s, 175 m/s, 200 m/s, 225 m/s, 250 m/s, 275 m/s, 300 m/s]
out: runs/speed
store: runs/seed-three-velocities/points      # shares the three-velocity study's 48/D points
