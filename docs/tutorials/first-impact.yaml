# The first tutorial's scene: the seed's drop (8 um 36NHTU at 1380 K, 150 m/s on 300 K iron) in
# axisymmetric (r, z) coordinates at 16 particles per diameter: the whole impact and the freezing after it
# in well under a minute on one core (the resolution is coarse: docs/how-to/accuracy-and-cost.md).
#   sphv run docs/tutorials/first-impact.yaml --out runs/first
name: first-impact
geometry: axisymmetric
drop:
  particles_per_diameter: 16
