# The hub portion of samples/parts (made by make_cad_samples).
model: ../parts/hub.step
units: mm
mesh:
  size: 2.0
outputs:
  - ../../out/hub/hub.msh
report: ../../out/hub/hub.html
