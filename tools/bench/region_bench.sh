#!/usr/bin/env bash
# The region example and benchmark of issue 17: makes a synthetic SIDE_KM x SIDE_KM population
# GeoTIFF at 10 m (make_region_population; not committed as data) and maps it in tiles with all
# four events (region_bench), printing cells, wall time, cells per second and peak memory.
#
# Usage: tools/bench/region_bench.sh [side_km = 100] [tile_cells = 2048] [build dir = build]
# The files go to a temporary folder that is removed afterwards (100 km: ~0.3 GB of GeoTIFFs).
set -euo pipefail
side_km="${1:-100}"
tile_cells="${2:-2048}"
build="${3:-build}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
/usr/bin/time -f "make_region_population: wall %e s, peak memory %M kB" \
  "$build/tools/bench/make_region_population" "$work/population.tif" "$side_km" 10
/usr/bin/time -f "region_bench process: wall %e s, peak memory %M kB" \
  "$build/tools/bench/region_bench" "$work/population.tif" "$tile_cells" "$work/final.tif" \
  "$here/missions/examples/city_center.yaml"
ls -l "$work"
