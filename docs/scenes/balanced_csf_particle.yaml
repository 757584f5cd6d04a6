# The built-in scene's surface tension as it was from 2026-12-16 to 2026-12-17: balanced_csf with the
# curvature read at the particle (since 2026-12-17 the default reads it at half the force's depth:
# README, "Reading the curvature at half the force's depth"), for the study's rows "with" run before then.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/balanced_csf_particle.yaml --velocity 100,150,200 --out runs/st_particle
physics:
  surface_tension: {model: balanced_csf, curvature_at: particle}
