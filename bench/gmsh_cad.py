#!/usr/bin/python3
"""Benchmark peer: gmsh's whole CAD-to-tets run on a STEP / IGES / BREP part.

usage: gmsh_cad.py PART OUT.msh SIZE ELEMENTS_PER_2PI [DIAGONAL]
  DIAGONAL: the part's bounding-box diagonal in crackmesh's units (the file's); gmsh reads
  STEP in mm, so SIZE is scaled by gmsh's diagonal over this one.
  Mesh.MeshSizeMin = MeshSizeMax = SIZE, MeshSizeFromCurvature = ELEMENTS_PER_2PI, the
  OpenCASCADE kernel, Delaunay in 2D and 3D, one thread; an assembly's solids are fragmented
  (BooleanFragments), as gmsh users do. Prints "gmsh triangles=<n> tets=<n>". Never part of
  crackmesh.
"""
import sys

import gmsh

part, out, size, per_2pi = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
diagonal = float(sys.argv[5]) if len(sys.argv) > 5 else None
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.option.setNumber("General.NumThreads", 1)
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", per_2pi)
gmsh.option.setNumber("Mesh.Algorithm", 6)
gmsh.option.setNumber("Mesh.Algorithm3D", 1)
gmsh.model.occ.importShapes(part)
volumes = gmsh.model.occ.getEntities(3)
if len(volumes) > 1:
    gmsh.model.occ.fragment(volumes[:1], volumes[1:])
gmsh.model.occ.synchronize()
if diagonal:
    # The box of the triangulated shape: OpenCASCADE's own box of a B-spline face holds its
    # control points (a screw's came out twice its size, and gmsh then meshed at twice the
    # size asked).
    gmsh.option.setNumber("Geometry.OCCBoundsUseStl", 1)
    b = gmsh.model.getBoundingBox(-1, -1)
    size *= ((b[3] - b[0]) ** 2 + (b[4] - b[1]) ** 2 + (b[5] - b[2]) ** 2) ** 0.5 / diagonal
gmsh.option.setNumber("Mesh.MeshSizeMin", 0.0)
gmsh.option.setNumber("Mesh.MeshSizeMax", size)
gmsh.model.mesh.generate(3)
_, tags, _ = gmsh.model.mesh.getElements(2)
triangles = sum(len(t) for t in tags)
_, tags, _ = gmsh.model.mesh.getElements(3)
tets = sum(len(t) for t in tags)
gmsh.write(out)
print("gmsh triangles=%d tets=%d" % (triangles, tets))
gmsh.finalize()
