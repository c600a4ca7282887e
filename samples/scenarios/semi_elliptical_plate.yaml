# A semi-elliptical surface crack in a plate under remote tension (the Newman-Raju case):
# plate 2b = 100 wide, h = 100 long, t = 10 thick; the crack in the plane x = 50, from the
# top face z = 10, depth a = 3, half length c = 5 (a/c = 0.6, a/t = 0.3, c/b = 0.1).
model: {primitive: plate, size: [100, 100, 10]}
units: mm
mesh:
  size: 4.0
cracks:
  - name: surface
    type: semi_ellipse
    center: [50, 50, 10]
    normal: [1, 0, 0]
    depth_dir: [0, 0, -1]
    a: 3.0
    c: 5.0
    front_size: 0.2
analysis:
  material: {E: 210000, nu: 0.3}
  loads:
    - {faces: [x_max], traction: [100, 0, 0]}
    - {faces: [x_min], traction: [-100, 0, 0]}
outputs:
  - ../../out/semi_elliptical_plate/plate.msh
  - ../../out/semi_elliptical_plate/plate.inp
report: ../../out/semi_elliptical_plate/plate.html
