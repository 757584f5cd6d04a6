# The seed's drop (8 um 36NHTU at 1380 K on 300 K iron, 150 m/s) in axisymmetric (r, z) coordinates,
# with the seed's dissipation (Monaghan alpha = 1, beta = 2, Balsara).
#   sphv run materials/36NHTU.yaml --scene docs/scenes/axisymmetric.yaml --resolution 16,32,64 --out runs/axi_monaghan
geometry: axisymmetric
physics:
  surface_tension: null             # as run (2026-12-14..16): without surface tension
