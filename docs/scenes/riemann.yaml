# The drop study with the low-dissipation Riemann solver (issue 11) instead of the seed's Monaghan
# artificial viscosity; impact stage only (the dissipation budget, the spread, the crystallized
# fraction at the end of the impact).
#   sphv run materials/36NHTU.yaml --scene docs/scenes/riemann.yaml --resolution 12,16 --out runs/riemann
physics:
  surface_tension: null             # as run (2026-12-14..16): without surface tension
  dissipation: riemann
thermal_stage:
  enabled: false
