# A box primitive, 40 x 20 x 10 mm, corner at the origin.
model: {primitive: box, size: [40, 20, 10]}
units: mm
mesh:
  size: 2.5
outputs:
  - ../../out/box/box.msh
report: ../../out/box/box.html
