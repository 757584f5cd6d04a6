# As axisymmetric.yaml with the low-dissipation Riemann solver (sphv.dissipation.riemann).
#   sphv run materials/36NHTU.yaml --scene docs/scenes/axisymmetric_riemann.yaml --resolution 16,32,64 --out runs/axi_riemann
geometry: axisymmetric
physics:
  surface_tension: null             # as run (2026-12-14..16): without surface tension
  dissipation: riemann
