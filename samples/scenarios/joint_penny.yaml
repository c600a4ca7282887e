# An assembly: samples/parts/joint.step, four solids in contact (a plate 60 x 40 x 6 with two
# blocks and a pin standing on it), meshed as one conforming mesh with a region per solid;
# an embedded penny crack (radius 1.5) in the plate, beside the pin.
model: ../parts/joint.step
units: mm
mesh:
  size: 3.0
cracks:
  - name: penny
    type: penny
    center: [52, 8, 3]
    normal: [1, 0, 0]
    radius: 1.5
    front_size: 0.25
outputs:
  - ../../out/joint/joint.msh
  - ../../out/joint/joint.inp
report: ../../out/joint/joint.html
