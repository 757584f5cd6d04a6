# The drop scene on the substrate that gives the deep, wide substrate's answer at 0.44 of its wall
# time (0.36 of its particle-steps): 9 um of iron (converged in depth with the absorbing bottom: 9 and 12 um agree) and
# 20 um wide instead of 32 with absorbing side faces (README, "Paying for the substrate only where it
# acts"; the spreads at D0/V within 0.4 %, the crystallized fraction within 0.7 %, the plastic work
# share within 0.6 % of the 9 um x 32 um substrate at 12 per diameter, 150 m/s, quarter 3D).  Not for
# geometry: axisymmetric, where an absorbing side ring moved the rms spread at D0/V by +1.1 to +1.5 %
# at any width (20, 24, 32 um): there keep the sides free (9 x 20 um with free sides: within 0.3 %).
#   sphv run materials/36NHTU.yaml --scene docs/scenes/narrow_absorbing_substrate.yaml --out runs/narrow
substrate:
  thickness: 9 um
  width: 20 um
  bottom: absorbing
  sides: absorbing
