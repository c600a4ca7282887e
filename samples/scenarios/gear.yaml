# The gear portion of samples/parts (made by make_cad_samples).
model: ../parts/gear.step
units: mm
mesh:
  size: 2.0
outputs:
  - ../../out/gear/gear.msh
report: ../../out/gear/gear.html
