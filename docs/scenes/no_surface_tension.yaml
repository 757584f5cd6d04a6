# The seed's scene without surface tension (the seed's own model; the built-in scene has the melt's
# surface tension since 2026-12-16: docs/journal, "Surface tension and its verification"), for the rows
# "without" of the study with it.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/no_surface_tension.yaml --velocity 100,150,200 --out runs/st_off
physics:
  surface_tension: null
