#!/usr/bin/env bash
# The bundled demo: a unit cube with an inclined cylindrical void (the paper's example),
# triangulated procedurally, filled by the advancing front, improved, validated, written
# in every volume format, with its quality report.
set -euo pipefail
build=${1:-build}
out=out/demo
mkdir -p "$out"
"$build/samples/make_surface" cube_void "$out/cube_void.off" 10
"$build/apps/crackmesh" volume "$out/cube_void.off" -o "$out/cube_void.msh"
for ext in vtu inp mesh; do "$build/apps/crackmesh" convert "$out/cube_void.msh" "$out/cube_void.$ext" > /dev/null; done
"$build/apps/crackmesh" quality "$out/cube_void.msh"
"$build/apps/crackmesh" quality --json "$out/cube_void.msh" > "$out/cube_void.quality.json"
echo
echo "demo: mesh written to $out/cube_void.{msh,vtu,inp,mesh}, quality report to $out/cube_void.quality.json"
