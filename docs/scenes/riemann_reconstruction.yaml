# The drop study with the Riemann solver dissipating only what a limited linear reconstruction of the
# velocity jump leaves (sphv.dissipation.reconstruction), impact stage only: the comparison with
# riemann.yaml and monaghan.yaml.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/riemann_reconstruction.yaml --resolution 12,16 --out runs/riemann_rec
physics:
  surface_tension: null             # as run (2026-12-14..16): without surface tension
  dissipation: {model: riemann, reconstruction: linear}
thermal_stage:
  enabled: false
