#!/usr/bin/python3
"""Benchmark: the mesh part of a crack-growth step against meshing the model from scratch.

usage: growth_zone.py [--case penny|surface] [--sizes 1.0,0.6,0.4] [--front 0.05] [--advance 2]
                      [--repeat 3] [--build build]

--case penny: a penny of radius 1 in a cube of side 10; --case surface: a semi-elliptical surface
crack (a = 2, c = 5) from the top face of a plate 40 x 40 x 10. Front size --front; the model is
meshed by `crackmesh run` at each mesh size; its front is then moved --advance front sizes
outward in its plane (the surface crack's depth by that, its half length by half of it, its ends
on the top face) and `crackmesh remesh` grows the crack there (extension, zone, refill, improvement, validation: what each step
of `crackmesh grow` does besides the solver). Prints, per size, the tets, the zone's tets and
share of the mesh, the remesh's time and the scratch run's time (volume + improve + validate
stages, the median of --repeat runs each), and their ratio. Targets (issue 28): zone below 15 %
of the tets at >= 100k tets, the mesh part below 20 % of meshing from scratch. Never part of
crackmesh.
"""
import argparse
import json
import math
import os
import re
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scenario(case, size, front):
    if case == "penny":
        return (
            "model: {primitive: box, size: [10, 10, 10]}\n"
            f"mesh: {{size: {size}}}\n"
            "cracks:\n"
            f"  - {{name: penny, type: penny, center: [5, 5, 5], normal: [0, 0, 1], radius: 1.0, front_size: {front}}}\n"
            "outputs: [p.msh]\n"
        )
    return (
        "model: {primitive: plate, size: [40, 40, 10]}\n"
        f"mesh: {{size: {size}}}\n"
        "cracks:\n"
        "  - {name: surface, type: semi_ellipse, center: [20, 20, 10], normal: [1, 0, 0], depth_dir: [0, 0, -1],\n"
        f"     a: 2.0, c: 5.0, front_size: {front}}}\n"
        "outputs: [p.msh]\n"
    )


def fronts_csv(case, advance, h):
    rows = ["crack,x,y,z"]
    if case == "penny":
        radius = 1.0 + advance
        n = math.ceil(2 * math.pi * radius / h)
        for i in range(n):
            phi = 2 * math.pi * i / n
            rows.append(f"penny,{5 + radius * math.cos(phi):.12g},{5 + radius * math.sin(phi):.12g},5")
    else:
        a, c = 2.0 + advance, 5.0 + 0.5 * advance
        n = math.ceil(math.pi * 0.5 * (a + c) / h)
        for i in range(n + 1):
            phi = math.pi * i / n
            rows.append(f"surface,20,{20 + c * math.cos(phi):.12g},{10 - a * math.sin(phi):.12g}")
    return "\n".join(rows) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", choices=["penny", "surface"], default="penny")
    ap.add_argument("--sizes", default="1.0,0.6,0.4")
    ap.add_argument("--front", type=float, default=0.05)
    ap.add_argument("--advance", type=float, default=2.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = ap.parse_args()
    exe = os.path.join(args.build, "apps", "crackmesh")
    print(f"{'size':>6} {'tets':>9} {'zone':>8} {'share':>7} {'remesh s':>9} {'scratch s':>10} {'ratio':>7}")
    with tempfile.TemporaryDirectory() as tmp:
        for size in [float(s) for s in args.sizes.split(",")]:
            with open(os.path.join(tmp, "p.yaml"), "w") as f:
                f.write(scenario(args.case, size, args.front))
            scratch, remesh, zone, tets = [], [], None, None
            for _ in range(args.repeat):
                subprocess.run([exe, "run", os.path.join(tmp, "p.yaml"), "-q", "--json", os.path.join(tmp, "s.json")],
                               check=True)
                s = json.load(open(os.path.join(tmp, "s.json")))
                stages = {st["name"]: st["seconds"] for st in s["stages"]}
                scratch.append(sum(stages.get(k, 0.0) for k in ("volume", "improve", "validate")))
                tets = s["mesh"]["tets"] if "mesh" in s else s.get("tets")
                with open(os.path.join(tmp, "f.csv"), "w") as f:
                    f.write(fronts_csv(args.case, args.advance * args.front, args.front))
                t0 = time.perf_counter()
                p = subprocess.run([exe, "remesh", os.path.join(tmp, "p.msh"), "--fronts", os.path.join(tmp, "f.csv"),
                                    "-o", os.path.join(tmp, "g.msh")], capture_output=True, text=True, check=True)
                wall = time.perf_counter() - t0
                m = re.search(r"remeshed into \d+: ([\d.]+)% of (\d+)\); .*; ([\d.]+) s", p.stdout)
                zone = float(m.group(1))
                tets = int(m.group(2))
                remesh.append(float(m.group(3)))
            r, sc = statistics.median(remesh), statistics.median(scratch)
            print(f"{size:6.2f} {tets:9d} {zone * tets / 100:8.0f} {zone:6.1f}% {r:9.3f} {sc:10.3f} {r / sc:7.2f}")


if __name__ == "__main__":
    main()
