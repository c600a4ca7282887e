#!/usr/bin/python3
"""Benchmark peer: gmsh's 3D meshers on a fixed discrete boundary.

usage: gmsh_volume.py SURFACE.mesh OUT.msh ALGORITHM
  SURFACE.mesh  Medit surface, triangle ref = shell id (shared/tools/make_corpus.py)
  ALGORITHM     1 (Delaunay) or 10 (HXT); one thread
Prints "gmsh tets=<n> seconds=<3D meshing time>". Never part of crackmesh.
"""
import sys
import time

import gmsh

surface, out, algorithm = sys.argv[1], sys.argv[2], int(sys.argv[3])
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.option.setNumber("General.NumThreads", 1)
gmsh.option.setNumber("Mesh.Algorithm3D", algorithm)
gmsh.merge(surface)
shells = [tag for dim, tag in gmsh.model.getEntities(2)]
# The outer shell has the largest bounding box; the others are voids.
def extent(tag):
    b = gmsh.model.getBoundingBox(2, tag)
    return (b[3] - b[0]) * (b[4] - b[1]) * (b[5] - b[2])
shells.sort(key=extent, reverse=True)
loops = [gmsh.model.geo.addSurfaceLoop([s]) for s in shells]
gmsh.model.geo.addVolume(loops)
gmsh.model.geo.synchronize()
t0 = time.perf_counter()
gmsh.model.mesh.generate(3)
seconds = time.perf_counter() - t0
types, tags, nodes = gmsh.model.mesh.getElements(3)
tets = sum(len(t) for t in tags)
gmsh.write(out)
print("gmsh tets=%d seconds=%.4f" % (tets, seconds))
gmsh.finalize()
