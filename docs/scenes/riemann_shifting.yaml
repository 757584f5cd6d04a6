# As riemann.yaml, with particle shifting in the melt (sphv.regularisation.shifting: the melt only,
# tangential at the free surface).
#   sphv run materials/36NHTU.yaml --scene docs/scenes/riemann_shifting.yaml --resolution 12,16 --out runs/riemann_shifting
physics:
  surface_tension: null             # as run (2026-12-14..16): without surface tension
  dissipation: riemann
  regularisation: shifting
thermal_stage:
  enabled: false
