# The drop scene on the substrate that gives the deep, wide substrate's answer at 0.44 of its wall
# time (0.36 of its particle-steps): 9 um of iron (converged in depth with the absorbing bottom: 9 and 12 um agree) and
# 20 um wide instead of 32 with absorbing side faces (docs/journal, "Paying for the substrate only where it
# acts"; the spreads at D0/V within 0.4 %, the crystallized fraction within 0.7 %, the plastic work
# share within 0.6 % of the 9 um x 32 um substrate at 12 per diameter, 150 m/s, quarter 3D).  In
# geometry: axisymmetric the sides matter more (a free side ring reflects back onto the axis): there a
# free block must be 128 um wide (32/D); 32 um with absorbing sides gives its rms spread at D0/V within
# 0.4 % at 0.42 of its wall time, 20 um within 0.6 %, but the crystallized fraction at D0/V moves by
# -2.7 % / -12 % (docs/journal, "(r, z): the side ring").
#   sphv run materials/36NHTU.yaml --scene docs/scenes/narrow_absorbing_substrate.yaml --out runs/narrow
substrate:
  thickness: 9 um
  width: 20 um
  bottom: absorbing
  sides: absorbing
