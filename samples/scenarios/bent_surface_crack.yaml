# A curved surface crack from a file: the crack surface samples/cracks/bent_semi_ellipse.obj
# (made by `make_surface bent_crack samples/cracks/bent_semi_ellipse.obj 16`) is half an
# ellipse 10 long and 3.9 deep below the plate's top face, bent by 0.5 out of its plane
# x = 50; its other half sticks out of the plate. The surface is sectioned by the plate,
# the part inside meshed again graded to its front, the mouth cut into the top face.
model: {primitive: plate, size: [100, 100, 10]}
units: mm
mesh:
  size: 4.0
cracks:
  - name: bent
    type: surface
    file: ../cracks/bent_semi_ellipse.obj
    front_size: 0.2
outputs:
  - ../../out/bent_surface_crack/plate.msh
  - ../../out/bent_surface_crack/plate.vtu
report: ../../out/bent_surface_crack/plate.html
