# The built-in scene with balanced_csf reading the curvature at the particle (Morris's -div n^ there), the
# default until 2026-12-17, when half_force_depth became the default (docs/journal, "Reading the curvature at half
# the force's depth"): the study rows of the particle reading.
#   sphv run materials/36NHTU.yaml --scene docs/scenes/balanced_csf_particle.yaml --geometry axisymmetric --resolution 16,32 --velocity 100,150,200 --out runs/st_particle
physics:
  surface_tension: {model: balanced_csf, curvature_at: particle}
