# The flanged housing of samples/parts (made by make_cad_samples), with a finer bore.
model: ../parts/housing.step
units: mm
mesh:
  size: 3.0
  max_size: 5.0
outputs:
  - ../../out/housing/housing.msh
report: ../../out/housing/housing.html
