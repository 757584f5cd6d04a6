# The (r, z) substrate's width, free sides against absorbing ones (150 m/s, 9 um of iron on the
# absorbing bottom, impact stage only, every point run to 80 ns so that all reach contact + D0/V = 53 ns).
# A free side in (r, z) is a cylinder about the impact axis: what it reflects converges back onto the
# splat, so a free block must be wide before its answer stops moving, and an absorbing ring
# (substrate.sides: absorbing) gives that answer on a narrow one (docs/journal, "(r, z): the side ring").
# The figures at 0.5 and 1 D0/V are read from each point's history.json (sphv.impact.at_time).
#   sphv sweep docs/sweeps/substrate_width_rz.yaml --workers 2
name: substrate-width-rz
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  drop.velocity: 150 m/s
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
  substrate.thickness: 9 um
  substrate.bottom: absorbing
  stop.max_speed: 1 m/s
  stop.max_time: 80 ns
  thermal_stage.enabled: false
vary:
  drop.particles_per_diameter: [16, 32]
points:
  - {substrate.width: 32 um, substrate.sides: free}
  - {substrate.width: 64 um, substrate.sides: free}
  - {substrate.width: 128 um, substrate.sides: free}
  - {substrate.width: 256 um, substrate.sides: free}    # 19 000 particles at 32/D
  - {substrate.width: 20 um, substrate.sides: absorbing}
  - {substrate.width: 24 um, substrate.sides: absorbing}
  - {substrate.width: 32 um, substrate.sides: absorbing}
  - {substrate.width: 48 um, substrate.sides: absorbing}
  - {substrate.width: 64 um, substrate.sides: absorbing}
out: runs/substrate-width-rz
