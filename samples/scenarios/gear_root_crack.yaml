# A semi-elliptical crack at the root of the middle tooth of the gear portion of
# samples/parts: its mouth runs along the 1 mm root fillet (a curved face, cut in its CAD
# parameters), its plane holds the radial direction at 30 degrees and the gear's axis, and
# it grows 1.5 mm into the rim; half length 2.5 along the face width.
model: ../parts/gear.step
units: mm
mesh:
  size: 2.0
cracks:
  - name: root
    type: semi_ellipse
    # On the fillet: 50.1227 out and 3.6 across the tooth's centre line at 30 degrees.
    center: [41.60753481388239, 28.17904336327702, 6]
    normal: [-0.5, 0.8660254037844386, 0]
    depth_dir: [-0.8660254037844386, -0.5, 0]
    a: 1.5
    c: 2.5
    front_size: 0.12
outputs:
  - ../../out/gear_root_crack/gear.msh
report: ../../out/gear_root_crack/gear.html
