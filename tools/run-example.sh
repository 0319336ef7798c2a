#!/usr/bin/env bash
# Installs what is missing, builds riskplan and runs mission-planner's main job on the embedded
# example mission. Usage: bash tools/run-example.sh [extra mission-planner options]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DRISKPLAN_BUILD_TESTS=OFF \
  -DRISKPLAN_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build --target mission-planner -j "$(nproc)"
./build/tools/mission-planner/mission-planner plan missions/examples/coastal_town.yaml "$@"
