# The scenario of `make demo`: the L-bracket of samples/parts (an OpenCASCADE model with a
# fillet and two bolt holes), uncracked; the corner crack at a bolt hole comes with crack
# insertion.
model: ../parts/bracket.step
units: mm
mesh:
  size: 3.0
  max_size: 6.0
outputs:
  - ../../out/demo/bracket.msh
  - ../../out/demo/bracket.vtu
  - ../../out/demo/bracket.inp
report: ../../out/demo/bracket.html
