#!/usr/bin/env bash
# The bundled demo: until the meshing pipeline lands, it builds the structured box sample,
# validates it, writes it in every volume format and reports its quality.
set -euo pipefail
build=${1:-build}
out=out/demo
mkdir -p "$out"
"$build/samples/make_box_mesh" "$out/box.msh" 6 0.12
for ext in vtu inp mesh; do "$build/apps/crackmesh" convert "$out/box.msh" "$out/box.$ext"; done
"$build/apps/crackmesh" validate "$out/box.msh"
"$build/apps/crackmesh" quality "$out/box.msh"
"$build/apps/crackmesh" quality --json "$out/box.msh" > "$out/box.quality.json"
echo
echo "demo: mesh written to $out/box.{msh,vtu,inp,mesh}, quality report to $out/box.quality.json"
