# As axisymmetric.yaml with the low-dissipation Riemann solver (sphv.dissipation.riemann).
#   sphv run materials/36NHTU.yaml --scene docs/scenes/axisymmetric_riemann.yaml --resolution 16,32,64 --out runs/axi_riemann
geometry: axisymmetric
physics:
  dissipation: riemann
