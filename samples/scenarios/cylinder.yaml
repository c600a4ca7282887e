# A cylinder primitive: radius 10, height 30, axis z.
model: {primitive: cylinder, radius: 10, height: 30}
units: mm
mesh:
  size: 2.0
  curvature: 0.05
outputs:
  - ../../out/cylinder/cylinder.vtu
report: ../../out/cylinder/cylinder.html
