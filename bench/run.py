#!/usr/bin/python3
"""crackmesh's volume mesher side by side with TetGen, gmsh (Delaunay, HXT) and Netgen.

usage: bench/run.py [--build BUILD] [--corpus DIR] [--res s,m,l] [--cases a,b]
                    [--tools crackmesh,tetgen,gmsh1,gmsh10,netgen] [--json OUT] [--cpu N]
                    [--repeat N]

The surfaces are those of shared/tools/make_corpus.py (generated into --corpus when
missing). Every tool meshes the same boundary triangles on one thread; the table gives
tets, meshing seconds as each tool reports them, tets/s, peak resident memory of the
process (bytes per tet) and quality from shared/tools/meshcheck.py (alpha mean / min,
% alpha < 0.1, min dihedral), plus whether the boundary was kept exactly. Then, per tool
and case over the resolutions, the exponent p of time = C N^p log N (least squares), as
section 4 of the paper does. For crackmesh, "seconds" is generation alone (octree + front,
the input check included) and tets/s is the tets generation made over it ("gen tets": the
improvement stage then removes 2-3% of them); "+improve" is the final mesh's tets over
generation plus improvement, and the p fit is over generation. The peers' times include
their own optimisation. With --repeat N, every tool meshes each surface N times, the tools
taking turns (so that a slow spell of the machine falls on all of them), and the times are
the medians of the N (memory the largest; quality from the first run, the meshes being
the same). Run by hand; the figures go in the closing notes.
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
PY = "/usr/bin/python3"


CPU = None  # --cpu: the core every tool runs on (taskset), or None


def sh(cmd, timeout=7200):
    """Runs cmd under /usr/bin/time; returns (stdout+stderr, exit code, peak KB, wall s)."""
    full = ["/usr/bin/time", "-f", "TIME %e %M"] + cmd
    if CPU is not None:
        full = ["taskset", "-c", str(CPU)] + full
    p = subprocess.run(full, capture_output=True, text=True, timeout=timeout)
    out = p.stdout + p.stderr
    m = re.findall(r"TIME ([\d.]+) (\d+)", out)
    wall, kb = (float(m[-1][0]), int(m[-1][1])) if m else (float("nan"), 0)
    return out, p.returncode, kb, wall


def build_nglib_driver(build):
    exe = os.path.join(build, "bench_nglib_driver")
    src = os.path.join(HERE, "nglib_driver.cpp")
    if os.path.exists(exe) and os.path.getmtime(exe) > os.path.getmtime(src):
        return exe
    lib = os.path.join(build, "geometry")
    cmd = ["g++", "-O2", "-std=c++20", "-I/usr/include/netgen", "-I" + os.path.join(ROOT, "geometry/include"), src,
           "-L" + lib, "-lcrackmesh_geometry", "-lpugixml", "-lgmp", "-L/usr/lib/x86_64-linux-gnu/netgen", "-lnglib",
           "-Wl,-rpath,/usr/lib/x86_64-linux-gnu/netgen", "-o", exe]
    subprocess.run(cmd, check=True)
    return exe


def run_tool(tool, case, res, corpus, work, build, info, check=True):
    base = os.path.join(corpus, "%s_%s" % (case, res))
    out_mesh = os.path.join(work, "%s_%s_%s" % (case, res, tool))
    h = info.get("h", info.get("hmax"))
    if tool == "crackmesh":
        out_mesh += ".msh"
        out, rc, kb, wall = sh([os.path.join(build, "apps/crackmesh"), "volume", base + ".off", "-o", out_mesh])
        m1 = re.search(r"octree ([\d.]+) s", out)
        m2 = re.search(r"front ([\d.]+) s", out)
        m3 = re.search(r"improvement ([\d.]+) s", out)
        seconds = float(m1.group(1)) + float(m2.group(1)) if m1 and m2 else float("nan")
        improve_seconds = float(m3.group(1)) if m3 else 0.0
        m4 = re.search(r"^\s*(\d+) tets, ", out, re.M)
        generated = int(m4.group(1)) if m4 else None
    elif tool == "tetgen":
        src = os.path.join(work, "%s_%s.smesh" % (case, res))
        subprocess.run(["cp", base + ".smesh", src], check=True)
        bound = h ** 3 / 3.0  # volume bound: a regular tet of edge ~1.4 h
        out, rc, kb, wall = sh(["tetgen", "-pYq1.414a%.6gV" % bound, src])
        tot = re.search(r"Total running seconds:\s+([\d.]+)", out)
        outs = re.search(r"Output seconds:\s+([\d.]+)", out)
        seconds = float(tot.group(1)) - (float(outs.group(1)) if outs else 0) if tot else float("nan")
        out_mesh = src[:-len(".smesh")] + ".1.ele"
    elif tool in ("gmsh1", "gmsh10"):
        out_mesh += ".msh"
        out, rc, kb, wall = sh([PY, os.path.join(HERE, "gmsh_volume.py"), base + ".mesh", out_mesh, tool[4:]])
        m = re.search(r"seconds=([\d.]+)", out)
        seconds = float(m.group(1)) if m else float("nan")
    elif tool == "netgen":
        out_mesh += ".mesh"
        out, rc, kb, wall = sh([build_nglib_driver(build), base + ".off", out_mesh])
        m = re.search(r"seconds=([\d.]+)", out)
        seconds = float(m.group(1)) if m else float("nan")
    else:
        raise SystemExit("unknown tool " + tool)
    if tool != "crackmesh":
        improve_seconds = 0.0  # the peers' times include their own optimisation
        generated = None  # (their reported mesh is the one they made)
    row = {"tool": tool, "case": case, "res": res, "ok": rc == 0, "seconds": seconds, "wall": wall, "peak_kb": kb,
           "improve_seconds": improve_seconds}
    if rc != 0:
        row["error"] = out.strip().splitlines()[-1] if out.strip() else "exit %d" % rc
        return row
    row["generated"] = generated
    if not check:
        return row
    q = subprocess.run([PY, os.path.join(SHARED, "tools/meshcheck.py"), out_mesh, "--surface", base + ".off"],
                       capture_output=True, text=True)
    if q.returncode == 0:
        d = json.loads(q.stdout)
        row.update(tets=d["tets"], alpha_mean=d["alpha_mean"], alpha_min=d["alpha_min"],
                   below01=d["alpha_lt_0.1"], dihedral_min=d["dihedral_min_deg"], conforming=d.get("conforming"))
        row["generated"] = generated or d["tets"]
        set_rates(row)
    return row


def set_rates(row):
    """tets/s of generation, and with improvement, and bytes a tet, from the row's times,
    counts and peak memory."""
    seconds, total = row["seconds"], row["seconds"] + row["improve_seconds"]
    row["tets_per_s"] = row["generated"] / seconds if seconds > 0 else float("nan")
    row["tets_per_s_with_improvement"] = row["tets"] / total if total > 0 else float("nan")
    row["bytes_per_tet"] = row["peak_kb"] * 1024.0 / row["tets"]


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def merge_runs(runs):
    """One row from the repeats of a tool on a surface: median times, largest memory,
    quality and counts from the first run."""
    row = dict(runs[0])
    if not all(r["ok"] for r in runs):
        bad = next(r for r in runs if not r["ok"])
        return dict(bad)
    if len(runs) == 1 or "tets" not in row:
        return row
    for key in ("seconds", "improve_seconds", "wall"):
        row[key + "_runs"] = [r[key] for r in runs]
        row[key] = median(row[key + "_runs"])
    row["peak_kb"] = max(r["peak_kb"] for r in runs)
    set_rates(row)
    return row


def fit_p(rows):
    """Least squares of log(t / log N) = log C + p log N."""
    pts = [(r["generated"], r["seconds"]) for r in rows if r.get("generated") and r["seconds"] > 0]
    if len(pts) < 2:
        return None
    xs = [math.log(n) for n, _ in pts]
    ys = [math.log(t / math.log(n)) for n, t in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--corpus", default=os.path.join(ROOT, "build/bench-corpus"))
    ap.add_argument("--res", default="s,m")
    ap.add_argument("--cases", default="sphere,torus,cube_void,bracket,plate,graded")
    ap.add_argument("--tools", default="crackmesh,tetgen,gmsh1,gmsh10,netgen")
    ap.add_argument("--json")
    ap.add_argument("--repeat", type=int, default=1, help="mesh each surface this many times with every tool, "
                    "the tools taking turns, and report the median times")
    ap.add_argument("--cpu", type=int, help="run every tool on this core (taskset): on a machine whose cores "
                    "differ in speed from one moment to the next, the tools' ratios then hold better")
    a = ap.parse_args()
    global CPU
    CPU = a.cpu
    res, cases, tools = a.res.split(","), a.cases.split(","), a.tools.split(",")
    index = os.path.join(a.corpus, "corpus.json")
    needed = [os.path.join(a.corpus, "%s_%s.off" % (c, r)) for c in cases for r in res]
    if not all(os.path.exists(p) for p in needed):
        os.makedirs(a.corpus, exist_ok=True)
        subprocess.run([PY, os.path.join(SHARED, "tools/make_corpus.py"), a.corpus, "--cases", ",".join(cases),
                        "--res", ",".join(res)], check=True)
    corpus = json.load(open(index))
    work = os.path.join(a.corpus, "out")
    os.makedirs(work, exist_ok=True)
    rows = []
    hdr = "%-9s %-9s %-3s %9s %9s %8s %9s %9s %8s %7s %7s %7s %6s %6s" % (
        "case", "tool", "res", "tets", "gen tets", "seconds", "tets/s", "+improve", "B/tet", "a_mean", "a_min", "%a<.1", "dmin",
        "conf")
    print(hdr)
    for case in cases:
        for r in res:
            runs = {tool: [] for tool in tools}
            for k in range(max(1, a.repeat)):
                for tool in tools:
                    runs[tool].append(run_tool(tool, case, r, a.corpus, work, a.build, corpus["%s_%s" % (case, r)],
                                               check=k == 0))
            for tool in tools:
                row = merge_runs(runs[tool])
                rows.append(row)
                if not row["ok"] or "tets" not in row:
                    print("%-9s %-9s %-3s FAILED %s" % (case, tool, r, row.get("error", "")))
                    continue
                print("%-9s %-9s %-3s %9d %9d %8.3f %9.0f %9.0f %8.0f %7.3f %7.3f %7.3f %6.1f %6s" % (
                    case, tool, r, row["tets"], row["generated"], row["seconds"], row["tets_per_s"], row["tets_per_s_with_improvement"],
                    row["bytes_per_tet"],
                    row["alpha_mean"], row["alpha_min"], 100 * row["below01"], row["dihedral_min"],
                    "yes" if row["conforming"] else "NO"))
                sys.stdout.flush()
    if len(res) > 1:
        print("\nexponent p of time = C N^p log N")
        for tool in tools:
            ps = []
            for case in cases:
                p = fit_p([x for x in rows if x["tool"] == tool and x["case"] == case])
                if p is not None:
                    ps.append("%s %.2f" % (case, p))
            print("  %-9s %s" % (tool, ", ".join(ps)))
    if a.json:
        json.dump(rows, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
