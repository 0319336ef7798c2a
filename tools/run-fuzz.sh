#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz (only core, primitives, risk, missions,
# exchange and tests/fuzz) and runs each for a bounded time from its seed corpus.
# Usage: bash tools/run-fuzz.sh [SECONDS_PER_TARGET]   (default 15; 10 targets: 150 s of fuzzing)
# An input that crashes a target is saved in build-fuzz/crashes/<target>/ and the script fails;
# copy it to tests/fuzz/regressions/<target>/ with the fix, so CTest replays it in every build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
seconds="${1:-15}"
build_dir=build-fuzz

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
start=$(date +%s)
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRISKPLAN_FUZZ=ON \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang "${launcher[@]}" > /dev/null
cmake --build "$build_dir" -j "$(nproc)" --target fuzz_all
built=$(date +%s)
echo "fuzz: built in $((built - start)) s"

# The targets' scratch files (one per process, tests/fuzz/fuzz_support.hpp) go to a folder of
# this run's, removed at the end, not to /tmp.
export TMPDIR="$PWD/$build_dir/tmp"
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"
trap 'rm -rf "$TMPDIR"' EXIT
export ASAN_OPTIONS="detect_leaks=0:allocator_may_return_null=0:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
targets=(mission_yaml asc_raster csv_raster geotiff_raster geojson_vector kml_vector
         shapefile_vector plan_route wpl_route geojson_route)
failed=()
for target in "${targets[@]}"; do
  work="$build_dir/corpus/$target"
  crashes="$build_dir/crashes/$target"
  mkdir -p "$work" "$crashes"
  # -rss_limit_mb / -malloc_limit_mb: an input whose allocation is not bounded before it is made
  # is a crash here, so the memory checks of the readers are fuzzed too. One job per target,
  # seeded, so a run is repeatable.
  if ! "$build_dir/tests/fuzz/fuzz_$target" "$work" "tests/fuzz/$target" \
      -max_total_time="$seconds" -seed=1 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
      -max_len=65536 -timeout=20 -artifact_prefix="$crashes/" -print_final_stats=1 \
      > "$build_dir/fuzz-$target.log" 2>&1; then
    failed+=("$target")
  fi
  echo "fuzz $target: $(grep -E '^stat::number_of_executed_units' "$build_dir/fuzz-$target.log" |
    awk '{print $2}') runs, $(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$build_dir/fuzz-$target.log" |
    tail -1)"
done
echo "fuzz: ran in $(($(date +%s) - built)) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: crashes in ${failed[*]} (inputs in $build_dir/crashes/, logs $build_dir/fuzz-*.log)"
  exit 1
fi
