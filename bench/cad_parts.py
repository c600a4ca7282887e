#!/usr/bin/python3
"""Benchmark: real CAD parts, crackmesh against gmsh, part by part, in one run.

usage: cad_parts.py [PARTS...] [--dir DIR]... [--divisor 25] [--angle 30] [--timeout 300]
                    [--tools crackmesh,gmsh] [--json OUT.json] [--build build]

Every STEP / IGES / BREP file given (or found in the --dir folders; by default
../shared/corpus and the stress parts that `make_stress_parts` writes to build/stress-parts) is
meshed at --size = bounding-box diagonal / --divisor by
  crackmesh  `crackmesh volume PART -o OUT.msh --size H --angle A --json S.json`
  gmsh       its OpenCASCADE kernel, Mesh.MeshSize{Min,Max} = H, MeshSizeFromCurvature =
             360 / A elements per 2 pi, Delaunay 2D and 3D, one thread (bench/gmsh_cad.py)
Each run is timed as a whole process (import, surface, volume, write) and its mesh checked by
shared/tools/meshcheck.py. Prints one row a part: tets, seconds, alpha min / mean, the ratios to
gmsh, and the status (ok, the error's first line, or timeout). Never part of crackmesh.
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
CAD_EXT = (".step", ".stp", ".igs", ".iges", ".brep")


def run(cmd, timeout):
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, time.perf_counter() - t0, "timeout"
    return p, time.perf_counter() - t0, None


def check(mesh):
    p, _, err = run(["/usr/bin/python3", os.path.join(SHARED, "tools", "meshcheck.py"), mesh], 600)
    if err or p.returncode != 0:
        return None
    try:
        return json.loads(p.stdout)
    except ValueError:
        return None


def cad_info(part, build):
    """(bounding-box diagonal, volume) of the part in its file's units, from `crackmesh info`."""
    p, _, _ = run([os.path.join(build, "apps", "crackmesh"), "info", part], 120)
    if p is None or p.returncode != 0:
        return None, None
    diag = volume = None
    for line in p.stdout.splitlines():
        if line.strip().startswith("box"):
            nums = [float(x) for x in re.findall(r"-?[0-9.]+(?:e[-+]?[0-9]+)?", line)]
            lo, hi = nums[:3], nums[3:6]
            diag = sum((b - a) ** 2 for a, b in zip(lo, hi)) ** 0.5
        if line.strip().startswith("volume"):
            volume = float(line.split()[1])
    return diag, volume


def first_error_line(p):
    text = (p.stderr or p.stdout).strip().splitlines()
    return text[0][:160] if text else "exit %d" % p.returncode


def measured(p, seconds, err, out):
    """The row of one tool's run: its status and time, and the mesh's counts and quality."""
    row = {"seconds": seconds}
    if err:
        row["status"] = err
        return row
    if p.returncode != 0:
        row["status"] = first_error_line(p)
        return row
    row["status"] = "ok"
    q = check(out)
    if q:
        row.update(tets=q.get("tets"), alpha_min=q.get("alpha_min"), alpha_mean=q.get("alpha_mean"),
                   volume=q.get("volume"))
    return row


def mesh_crackmesh(part, size, angle, work, build, timeout):
    out = os.path.join(work, "crackmesh.msh")
    cmd = [os.path.join(build, "apps", "crackmesh"), "volume", part, "-o", out, "--size", "%.6g" % size,
           "--angle", "%g" % angle, "-q"]
    return measured(*run(cmd, timeout), out)


def mesh_gmsh(part, size, angle, diag, work, timeout):
    out = os.path.join(work, "gmsh.msh")
    cmd = ["/usr/bin/python3", os.path.join(ROOT, "bench", "gmsh_cad.py"), part, out, "%.6g" % size,
           "%g" % (360.0 / angle), "%.9g" % diag]
    p, seconds, err = run(cmd, timeout)
    row = measured(p, seconds, err, out)
    if row["status"] == "ok":
        for token in p.stdout.split():
            if token.startswith("triangles="):
                row["triangles"] = int(token.split("=")[1])
    return row


def fmt(x, spec):
    return spec % x if isinstance(x, (int, float)) else "-"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("parts", nargs="*")
    ap.add_argument("--dir", action="append")
    ap.add_argument("--divisor", type=float, default=25.0)
    ap.add_argument("--angle", type=float, default=30.0, help="degrees per element on curved faces")
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--tools", default="crackmesh,gmsh")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--json")
    args = ap.parse_args()
    parts = list(args.parts)
    dirs = args.dir if args.dir else [os.path.join(SHARED, "corpus"), os.path.join(args.build, "stress-parts")]
    if not args.parts:
        if not args.dir and not os.path.isdir(dirs[1]):
            subprocess.run([os.path.join(args.build, "samples", "make_stress_parts"), dirs[1]], check=True,
                           stdout=subprocess.DEVNULL)
        for d in dirs:
            parts += sorted(f for f in glob.glob(os.path.join(d, "*")) if f.lower().endswith(CAD_EXT))
    tools = args.tools.split(",")
    rows = []
    print("%-40s %9s %8s %6s %6s %7s | %9s %8s %6s %6s | %6s %6s  %s" %
          ("part", "tets", "s", "amin", "amean", "dV %", "gmsh tets", "s", "amin", "amean", "x tets", "x time",
           "status"))
    for part in parts:
        name = os.path.basename(part)
        diag, cad_volume = cad_info(part, args.build)
        if diag is None:
            print("%-40s cannot read its bounding box" % name)
            continue
        size = diag / args.divisor
        row = {"part": name, "size": size, "cad_volume": cad_volume}
        with tempfile.TemporaryDirectory() as work:
            if "crackmesh" in tools:
                row["crackmesh"] = mesh_crackmesh(part, size, args.angle, work, args.build, args.timeout)
            if "gmsh" in tools:
                row["gmsh"] = mesh_gmsh(part, size, args.angle, diag, work, args.timeout)
        c, g = row.get("crackmesh", {}), row.get("gmsh", {})
        xt = c["tets"] / g["tets"] if c.get("tets") and g.get("tets") else None
        xs = c["seconds"] / g["seconds"] if c.get("status") == "ok" and g.get("status") == "ok" else None
        dv = c["volume"] / cad_volume - 1.0 if c.get("volume") and cad_volume else None
        print("%-40s %9s %8s %6s %6s %7s | %9s %8s %6s %6s | %6s %6s  %s" %
              (name[:40], fmt(c.get("tets"), "%d"), fmt(c.get("seconds"), "%.2f"), fmt(c.get("alpha_min"), "%.3f"),
               fmt(c.get("alpha_mean"), "%.3f"), fmt(100 * dv if dv is not None else None, "%.2f"),
               fmt(g.get("tets"), "%d"), fmt(g.get("seconds"), "%.2f"),
               fmt(g.get("alpha_min"), "%.3f"), fmt(g.get("alpha_mean"), "%.3f"), fmt(xt, "%.2f"), fmt(xs, "%.2f"),
               c.get("status", "-") + ("" if g.get("status", "ok") == "ok" else " / gmsh: " + g["status"])))
        sys.stdout.flush()
        rows.append(row)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
