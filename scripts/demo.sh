#!/usr/bin/env bash
# The bundled demo: `crackmesh run` on samples/scenarios/demo.yaml, the L-bracket of
# samples/parts (made with OpenCASCADE by make_cad_samples) with a corner crack at a bolt
# hole, meshed end to end: import, triangulate, cracks, volume, improve, validate, write
# (.msh .vtu .inp), an HTML report and a JSON summary under out/demo/.
set -euo pipefail
build=${1:-build}
"$build/apps/crackmesh" run samples/scenarios/demo.yaml --json out/demo/bracket.summary.json
echo
echo "demo: a corner crack at a bolt hole of the bracket; meshes in out/demo/bracket.{msh,vtu,inp}, report out/demo/bracket.html, summary out/demo/bracket.summary.json"
