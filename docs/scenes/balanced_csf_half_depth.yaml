# The built-in scene with balanced_csf reading the curvature at half the force's depth (an option since
# 2026-12-17: README, "Reading the curvature at half the force's depth"), for the (r, z) study rows of that
# section; the built-in scene reads it at the particle.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/balanced_csf_half_depth.yaml --geometry axisymmetric --resolution 16,32 --velocity 100,150,200 --out runs/st_half
physics:
  surface_tension: {model: balanced_csf, curvature_at: half_force_depth}
