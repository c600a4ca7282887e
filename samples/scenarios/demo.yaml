# The scenario of `make demo`: the L-bracket of samples/parts (an OpenCASCADE model with a
# fillet and two bolt holes) with a quarter-elliptical corner crack where the outer bolt
# hole's bore meets the base's top face: 2.5 mm deep along the bore, 3.5 mm along the top
# face, in the plane y = 20 through the hole's axis; front elements 15 times smaller than
# the body's.
model: ../parts/bracket.step
units: mm
mesh:
  size: 3.0
  max_size: 6.0
cracks:
  - name: corner
    type: quarter_ellipse
    center: [70, 20, 10]      # on the edge between the bore (x = 65 + 5) and the top face
    normal: [0, 1, 0]
    axis_a: [0, 0, -1]        # down the bore
    axis_c: [1, 0, 0]         # along the top face, away from the hole
    a: 2.5
    c: 3.5
    front_size: 0.2
outputs:
  - ../../out/demo/bracket.msh
  - ../../out/demo/bracket.vtu
  - ../../out/demo/bracket.inp
report: ../../out/demo/bracket.html
