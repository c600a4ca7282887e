# Fatigue growth of a semi-elliptical surface crack in a plate under remote tension (the
# Newman-Raju case): plate 2b = 40 wide, 40 long, t = 10 thick; the crack in the plane
# x = 20 from the top face z = 10, depth a = 2, half length c = 5 (a/c = 0.4), grown in its
# plane until a/t is about 0.5. Its mouth lengthens along the top face each step.
# `crackmesh grow samples/scenarios/semi_elliptical_growth.yaml`.
model: {primitive: plate, size: [40, 40, 10]}
units: mm
mesh:
  size: 3.0
cracks:
  - name: surface
    type: semi_ellipse
    center: [20, 20, 10]
    normal: [1, 0, 0]
    depth_dir: [0, 0, -1]
    a: 2.0
    c: 5.0
    front_size: 0.25
analysis:
  material: {E: 210000, nu: 0.3}
  loads:
    - {faces: [x_max], traction: [100, 0, 0]}
    - {faces: [x_min], traction: [-100, 0, 0]}
growth:
  steps: 6
  da_max: 0.5
  law: {paris: {C: 1.0e-12, m: 3.0}}
  direction: plane
outputs:
  - ../../out/semi_elliptical_growth/plate.msh
