# An ASTM E399 compact-tension specimen, W = 50, B = 25, notched to 0.45 W, with a straight
# through-thickness fatigue crack 2.5 mm ahead of the notch (a/W = 0.5); the load holes
# are named for the analysis.
model: {primitive: ct_specimen, width: 50, thickness: 25}
units: mm
mesh:
  size: 3.0
cracks:
  - name: fatigue
    type: through
    start: [22.5, 0, 12.5]    # on the notch's tip face, in the crack plane y = 0
    normal: [0, 1, 0]
    direction: [1, 0, 0]
    length: 2.5
    front_size: 0.25
analysis:
  material: {E: 210000, nu: 0.3}
  loads:
    - {faces: [load_holes], traction: [0, 100, 0]}
outputs:
  - ../../out/ct_specimen/ct_specimen.msh
  - ../../out/ct_specimen/ct_specimen.inp
report: ../../out/ct_specimen/ct_specimen.html
