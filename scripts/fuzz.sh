#!/usr/bin/env bash
# Runs one libFuzzer target of crackmesh for SECONDS (issue 29).
#   scripts/fuzz.sh TARGET SECONDS
# TARGET: stl obj off mesh (surface readers), msh vtu inp vmesh (volume readers).
# Builds build-fuzz/ with clang (-DCRACKMESH_FUZZ=ON) when missing; the corpus lives in
# build-fuzz/corpus/TARGET, seeded from samples/ and the tests' files of that format, and
# crashes go to build-fuzz/crashes/TARGET. Prints libFuzzer's final statistics.
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS}
seconds=${2:?usage: scripts/fuzz.sh TARGET SECONDS}
case "$target" in
  stl|obj|off|mesh|msh|vtu|inp|vmesh) ;;
  *) echo "fuzz.sh: unknown target $target (stl obj off mesh msh vtu inp vmesh)" >&2; exit 2 ;;
esac
build=build-fuzz
if [ ! -f $build/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B $build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCRACKMESH_FUZZ=ON \
    -DCRACKMESH_BUILD_TESTS=OFF
fi
cmake --build $build --target fuzz_reader -j "$(nproc)"
corpus=$build/corpus/$target
crashes=$build/crashes/$target
mkdir -p "$corpus" "$crashes"
ext=$target
[ "$target" = vmesh ] && ext=mesh
# Seeds: the project's own files of the format (small ones).
find samples tests -name "*.$ext" -size -200k 2>/dev/null | while read -r f; do cp -n "$f" "$corpus/" || true; done
[ -n "$(ls -A "$corpus")" ] || printf 'seed\n' > "$corpus/seed"
CRACKMESH_FUZZ_FORMAT=$target ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
  $build/tests/fuzz/fuzz_reader "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$crashes/" -print_final_stats=1
