#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and runs
# samples/library_example against it (find_package(crackmesh), crackmesh::volume alone).
#   install_and_use.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in lib/cmake/crackmesh/crackmeshConfig.cmake include/crackmesh/volume/mesher.h lib/libcrackmesh_volume.a bin/crackmesh; do
  [[ -e "$work/prefix/$f" ]] || { echo "not installed: $f"; exit 1; }
done
# The public headers include neither CGAL nor OpenCASCADE.
if grep -rlE '#include [<"](CGAL/|Standard|TopoDS|BRep)' "$work/prefix/include"; then
  echo "an installed header includes CGAL or OpenCASCADE"
  exit 1
fi
cmake -S "$src/samples/library_example" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/example" -j 2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
out=$("$work/example/fill_cube" 0.25)
echo "$out"
[[ $out =~ ^tets\ [1-9][0-9]*\ volume\ 1\.0000000000 ]] || { echo "unexpected output"; exit 1; }
