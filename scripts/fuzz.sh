#!/usr/bin/env bash
# Runs one libFuzzer target of crackmesh for SECONDS (issue 29).
#   scripts/fuzz.sh TARGET SECONDS [LIBFUZZER OPTIONS...]
# TARGET: stl obj off mesh (surface readers), msh vtu inp vmesh (volume readers), scenario
# (the scenario parser, with a dictionary of the contract's keys) or step (the CAD entry).
# Builds build-fuzz/ with clang (-DCRACKMESH_FUZZ=ON) when missing; the corpus lives in
# build-fuzz/corpus/TARGET, seeded from samples/ and the tests' files of that format, and
# crashes go to build-fuzz/crashes/TARGET. Prints libFuzzer's final statistics.
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS}
seconds=${2:?usage: scripts/fuzz.sh TARGET SECONDS}
shift 2
# (The rest goes to libFuzzer: -fork=1 -ignore_crashes=1, say, to go on past a crash that
# kills the process outright, a stack overflow inside OpenCASCADE, and keep every input.)
case "$target" in
  stl|obj|off|mesh|msh|vtu|inp|vmesh) binary=fuzz_reader ext=$target ;;
  scenario) binary=fuzz_scenario ext=yaml ;;
  step) binary=fuzz_step ext=step ;;
  *) echo "fuzz.sh: unknown target $target (stl obj off mesh msh vtu inp vmesh scenario step)" >&2; exit 2 ;;
esac
[ "$target" = vmesh ] && ext=mesh
build=build-fuzz
if [ ! -f $build/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S . -B $build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCRACKMESH_FUZZ=ON \
    -DCRACKMESH_BUILD_TESTS=OFF
fi
cmake --build $build --target $binary -j "$(nproc)"
corpus=$build/corpus/$target
crashes=$build/crashes/$target
mkdir -p "$corpus" "$crashes"
# Seeds: the project's own files of the format (small ones).
find samples tests -name "*.$ext" -size -200k 2>/dev/null | while read -r f; do cp -n "$f" "$corpus/" || true; done
[ -n "$(ls -A "$corpus")" ] || printf 'seed\n' > "$corpus/seed"
options=()
if [ "$target" = scenario ]; then
  # The contract's keys and YAML's own marks, as libFuzzer dictionary entries.
  dict=$build/scenario.dict
  { grep -oE '^ *[a-z_]+:' ../shared/SCENARIO.md samples/scenarios/*.yaml 2>/dev/null | sed -E 's/^[^:]*: *//; s/^ *//' \
      | sort -u | sed -E 's/(.*)/"\1"/'
    printf '"%s"\n' '&a' '*a' '<<' '!!str' '!!float' '.nan' '.inf' '-.inf' '[' ']' '{' '}' '- ' '1e308' '0x10'; } > "$dict"
  options+=("-dict=$dict")
fi
# (OpenCASCADE keeps allocations to the end: leaks are not checked through it.)
leaks=1
[ "$target" = step ] && leaks=0
CRACKMESH_FUZZ_FORMAT=$target ASAN_OPTIONS=detect_leaks=$leaks:allocator_may_return_null=0 \
  $build/tests/fuzz/$binary "$corpus" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$crashes/" -print_final_stats=1 "${options[@]}" "$@"
