# The seed's dissipation (Monaghan alpha = 1, beta = 2 with the Balsara switch: the default scene's),
# impact stage only, for the comparison with riemann.yaml.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/monaghan.yaml --resolution 12,16 --out runs/monaghan
thermal_stage:
  enabled: false
physics:
  surface_tension: null             # as run (2026-12-14..16): without surface tension
