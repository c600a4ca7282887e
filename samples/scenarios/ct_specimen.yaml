# An ASTM E399 compact-tension specimen, W = 50, B = 25, notched to 0.45 W; the load holes
# are named for the analysis. (The fatigue crack ahead of the notch comes with crack insertion.)
model: {primitive: ct_specimen, width: 50, thickness: 25}
units: mm
mesh:
  size: 3.0
analysis:
  material: {E: 210000, nu: 0.3}
  loads:
    - {faces: [load_holes], traction: [0, 100, 0]}
outputs:
  - ../../out/ct_specimen/ct_specimen.inp
report: ../../out/ct_specimen/ct_specimen.html
