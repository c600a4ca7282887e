# A penny-shaped crack in the middle of a 10 mm cube (a/L = 0.1), normal to z, front
# elements 20 times smaller than the body's.
model: {primitive: box, size: [10, 10, 10]}
units: mm
mesh:
  size: 1.0
cracks:
  - name: penny
    type: penny
    center: [5, 5, 5]
    normal: [0, 0, 1]
    radius: 1.0
    front_size: 0.05
analysis:
  material: {E: 210000, nu: 0.3}
  loads:
    - {faces: [z_max], traction: [0, 0, 100]}
    - {faces: [z_min], traction: [0, 0, -100]}
outputs:
  - ../../out/penny_cube/penny_cube.msh
  - ../../out/penny_cube/penny_cube.inp
report: ../../out/penny_cube/penny_cube.html
