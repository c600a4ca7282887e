#!/usr/bin/python3
"""Benchmark: the surface stage's speed on large faces, crackmesh against gmsh's 2D, in one run.

usage: surface_speed.py [--size 0.065] [--build build] [--runs 3]

Writes a 10 mm box and a cylinder (radius 5, height 10) as STEP files with gmsh's OpenCASCADE
kernel, then triangulates each --runs times at --size by
  crackmesh  `crackmesh surface PART -o OUT.stl --remesh --size H` (its step times parsed)
  gmsh       Mesh.MeshSizeMin = Max = H, Delaunay 2D, one thread, generate(2)
and prints the median seconds, the triangles, triangles per second, the ratio to gmsh and
crackmesh's median step times. The issue's target: 100k triangles/s. Never part of crackmesh.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

GMSH_2D = r"""
import sys, time, gmsh
part, size = sys.argv[1], float(sys.argv[2])
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.option.setNumber("General.NumThreads", 1)
gmsh.option.setNumber("Mesh.Algorithm", 6)
gmsh.model.occ.importShapes(part)
gmsh.model.occ.synchronize()
gmsh.option.setNumber("Mesh.MeshSizeMin", size)
gmsh.option.setNumber("Mesh.MeshSizeMax", size)
t0 = time.perf_counter()
gmsh.model.mesh.generate(2)
seconds = time.perf_counter() - t0
_, tags, _ = gmsh.model.mesh.getElements(2)
print("triangles=%d seconds=%.6f" % (sum(len(t) for t in tags), seconds))
gmsh.finalize()
"""

MAKE_PARTS = r"""
import sys, gmsh
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.occ.addBox(0, 0, 0, 10, 10, 10)
gmsh.model.occ.synchronize()
gmsh.write(sys.argv[1])
gmsh.clear()
gmsh.model.occ.addCylinder(0, 0, 0, 0, 0, 10, 5)
gmsh.model.occ.synchronize()
gmsh.write(sys.argv[2])
gmsh.finalize()
"""


def crackmesh_run(build, part, size, work):
    out = os.path.join(work, "out.stl")
    cmd = [os.path.join(build, "apps", "crackmesh"), "surface", part, "-o", out, "--remesh", "--size", "%g" % size]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit("crackmesh failed on %s: %s" % (part, p.stderr.strip()))
    triangles = int(re.search(r"(\d+) triangles, (\d+) points", p.stdout).group(1))
    steps = {name: float(s) for name, s in re.findall(r"([A-Za-z][A-Za-z ]*?) ([0-9.]+) s", p.stdout.split("triangulation", 1)[1])}
    return triangles, seconds, steps


def gmsh_run(part, size):
    p = subprocess.run(["/usr/bin/python3", "-c", GMSH_2D, part, "%g" % size], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("gmsh failed on %s: %s" % (part, p.stderr.strip()))
    fields = dict(token.split("=") for token in p.stdout.split())
    return int(fields["triangles"]), float(fields["seconds"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=float, default=0.065)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as work:
        box, cylinder = os.path.join(work, "box.step"), os.path.join(work, "cylinder.step")
        subprocess.run(["/usr/bin/python3", "-c", MAKE_PARTS, box, cylinder], check=True, capture_output=True)
        print("%-9s %10s %9s %9s | %10s %9s %9s | %6s  %s" %
              ("part", "triangles", "s", "tri/s", "gmsh tri", "s", "tri/s", "x time", "crackmesh steps (median s)"))
        for name, part in (("box", box), ("cylinder", cylinder)):
            runs = [crackmesh_run(args.build, part, args.size, work) for _ in range(args.runs)]
            peers = [gmsh_run(part, args.size) for _ in range(args.runs)]
            triangles, seconds = runs[0][0], statistics.median(r[1] for r in runs)
            gmsh_triangles, gmsh_seconds = peers[0][0], statistics.median(r[1] for r in peers)
            steps = {k: statistics.median(r[2].get(k, 0.0) for r in runs) for k in runs[0][2]}
            print("%-9s %10d %9.2f %9.0f | %10d %9.2f %9.0f | %6.2f  %s" %
                  (name, triangles, seconds, triangles / seconds, gmsh_triangles, gmsh_seconds,
                   gmsh_triangles / gmsh_seconds, seconds / gmsh_seconds,
                   ", ".join("%s %.2f" % kv for kv in steps.items())))
            sys.stdout.flush()


if __name__ == "__main__":
    main()
