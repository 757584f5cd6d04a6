# The substrate's depth as a control: its clamped bottom reflects the impact's stress waves, which
# reach the splat (150 m/s, (r, z), 32/D; 6 um is the seed scene's).
#   sphv sweep docs/sweeps/substrate_depth.yaml
name: substrate-depth
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.particles_per_diameter: 32
  drop.velocity: 150 m/s
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
vary:
  substrate.thickness: [6 um, 9 um, 12 um]
out: runs/substrate-depth
store: runs/seed-three-velocities/points
