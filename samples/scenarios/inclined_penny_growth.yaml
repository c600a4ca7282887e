# Fatigue growth of a penny crack whose normal is at 45 degrees to the load: mixed mode I
# and II along its front, so it kinks (maximum tangential stress) and turns into the plane
# normal to the load. `crackmesh grow samples/scenarios/inclined_penny_growth.yaml`.
model: {primitive: box, size: [20, 20, 20]}
units: mm
mesh:
  size: 2.0
cracks:
  - name: penny
    type: penny
    center: [10, 10, 10]
    normal: [0, 1, 1]
    radius: 1.0
    front_size: 0.1
analysis:
  material: {E: 210000, nu: 0.3}
  loads:
    - {faces: [z_max], traction: [0, 0, 100]}
    - {faces: [z_min], traction: [0, 0, -100]}
growth:
  steps: 6
  da_max: 0.1
  law: {paris: {C: 1.0e-12, m: 3.0}}
  direction: mts
  zone: 3
outputs:
  - ../../out/inclined_penny_growth/inclined_penny.msh
