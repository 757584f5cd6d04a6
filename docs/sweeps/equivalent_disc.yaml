# The seed's three speeds in (r, z) at 16 / 32 / 64 / 128 per diameter, judged by the equivalent-disc
# spread (spread_factor_rms_max) and the crystallized fraction at the fixed moment contact + D0/V
# (crystallized_fraction_at_tau): the seed's Monaghan dissipation, the half-pair sweep (equal to the
# gather sweep to round-off, 1.5x faster on one thread), the thermal stage cut at 300 ns (the
# measures are taken before it ends). The 128/D points take 60-80 minutes each on one thread.
#   sphv sweep docs/sweeps/equivalent_disc.yaml --workers 2
name: equivalent-disc
material: ../../materials/36NHTU.yaml
base:
  geometry: axisymmetric
  physics.dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true}
  physics.mechanics.pair_loop: half
  thermal_stage.max_time: 300 ns
vary:
  drop.velocity: [100 m/s, 150 m/s, 200 m/s]
  drop.particles_per_diameter: [16, 32, 64, 128]
out: runs/equivalent-disc
