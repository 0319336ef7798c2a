#!/usr/bin/env bash
# Installs what is missing, builds riskplan with its tests and runs the whole suite with CTest.
# Usage: bash tools/run-tests.sh [--sanitize]
#   --sanitize  build in build-asan with AddressSanitizer + UndefinedBehaviorSanitizer
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh

build_dir=build
extra=(-DCMAKE_BUILD_TYPE=Release -DRISKPLAN_BUILD_TESTS=ON -DRISKPLAN_BUILD_BENCHMARKS=ON)
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-asan
  extra=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DRISKPLAN_SANITIZE=ON -DRISKPLAN_BUILD_TESTS=ON
         -DRISKPLAN_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  # Fontconfig's and Cairo's process-lifetime caches (tools/lsan.supp says which and why).
  export LSAN_OPTIONS="suppressions=$PWD/tools/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
fi

cmake -S . -B "$build_dir" -G Ninja "${extra[@]}" > /dev/null
cmake --build "$build_dir" -j "$(nproc)"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" --timeout 900
