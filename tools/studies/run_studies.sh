#!/bin/sh
# The paper studies of issue 7, run with the built tools:
#   1. risk against altitude for every vehicle of 001 Table 2 over the coastal-town routes of 000,
#      with the 1e-6 per flight hour line of 001 section 5.2 (mission-planner study);
#   2. the SIF's length and width against Pi for several navigation errors (000 Figs 7-8,
#      sif_size_study).
# Usage: tools/studies/run_studies.sh BUILD_DIR [OUT_DIR] [METHODS]
#   BUILD_DIR  a configured and built riskplan build folder (mission-planner, sif_size_study)
#   OUT_DIR    where the CSV files and charts go (default: study-output)
#   METHODS    evaluators for study 1 (default: dla,pof,map)
set -eu
build=${1:?usage: run_studies.sh BUILD_DIR [OUT_DIR] [METHODS]}
out=${2:-study-output}
methods=${3:-dla,pof,map}
top=$(cd "$(dirname "$0")/../.." && pwd)
planner="$build/tools/mission-planner/mission-planner"
mkdir -p "$out"

# 1. 001 Table 2: Talon, Phantom 4, Inspire 2, Disco, Mavic, Bebop. All fly the routes at
#    12 m/s, a speed every one of them can hold (the Phantom's and Mavic's limit is 15 m/s, the
#    Disco's cruise about 15 m/s), from 30 m to 120 m (the coastal mission's altitude limits).
"$planner" study "$top/missions/examples/coastal_town.yaml" \
  --vary altitude_m=30:120:10 --vary airspeed_mps=12 \
  --vehicle Talon --vehicle "Phantom 4" --vehicle "Inspire 2" --vehicle Disco \
  --vehicle Mavic --vehicle Bebop \
  --method "$methods" --trajectory C --out "$out/altitude_001_vehicles"

# 2. 000 Figs 7-8.
sif_study="$build/tools/studies/sif_size_study"
if [ -x "$sif_study" ]; then
  "$sif_study" "$out/sif_size_000"
else
  echo "run_studies.sh: $sif_study is not built (tools/studies is added by tools/CMakeLists.txt)" >&2
  exit 2
fi
