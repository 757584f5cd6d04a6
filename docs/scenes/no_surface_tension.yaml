# The seed's scene without surface tension, explicitly (the built-in scene's too for now; it is to get
# balanced_csf by default: README, "Which model is the default"), for the rows "without" of the study.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/no_surface_tension.yaml --velocity 100,150,200 --out runs/st_off
physics:
  surface_tension: null
