# The seed's Monaghan viscosity (alpha = 1, beta = 2, Balsara) on the reconstructed velocity jump
# (sphv.dissipation.reconstruction), impact stage only: the comparison with monaghan.yaml.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/monaghan_reconstruction.yaml --resolution 12,16 --out runs/monaghan_rec
physics:
  surface_tension: null             # as run (2026-12-14..16): without surface tension
  dissipation: {model: monaghan, alpha: 1.0, beta: 2.0, balsara: true, reconstruction: linear}
thermal_stage:
  enabled: false
