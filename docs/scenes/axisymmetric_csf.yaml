# The seed's drop in axisymmetric (r, z) coordinates with the csf surface tension (the built-in scene's is
# balanced_csf since 2026-12-16): the continuum surface force
# (sphv list surface_tension; verified in T1, T2), sigma = 1.8 N/m from materials/36NHTU.yaml, acting on
# the melt only; the seed's dissipation (Monaghan alpha = 1, beta = 2, Balsara) as in axisymmetric.yaml.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/axisymmetric_csf.yaml --resolution 16,32 --velocity 100,150,200 --out runs/axi_csf
geometry: axisymmetric
physics:
  surface_tension: csf
