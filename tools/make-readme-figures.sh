#!/usr/bin/env bash
# Regenerates the pictures the README shows (docs/images/) from the example missions with the
# built mission-planner, so they are real outputs. Usage: tools/make-readme-figures.sh [BUILD_DIR]
# (default build/). Takes about 20 s; needs chromium for the report screenshot (skipped without).
set -euo pipefail

top="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$top/build}"
mp="$build/tools/mission-planner/mission-planner"
out="$top/docs/images"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -x "$mp" ] || { echo "make-readme-figures: build mission-planner first ($mp missing)" >&2; exit 2; }
mkdir -p "$out"
cd "$top"

"$mp" map missions/examples/city_center.yaml --out "$work/map" --png-size 900 --quiet
cp "$work/map/final.png" "$out/city_map_final.png"
cp "$work/map/flyaway.png" "$out/city_map_flyaway.png"

"$mp" evaluate missions/examples/city_center.yaml --method pof --png "$work/pof.png" \
  --png-size 900 --quiet
cp "$work/pof.png" "$out/city_evaluate_pof.png"
cp "$work/pof_route_south_bypass.png" "$out/city_route_south_bypass_pof.png"

"$mp" study missions/examples/city_center.yaml --vary altitude_m=30:120:15 \
  --vary wind_speed_mps=0,3,6 --vehicle Talon --vehicle "Phantom 4" --out "$work/study" --quiet
cp "$work/study/risk_dla_total.png" "$out/city_study_small_multiples.png"

"$mp" report missions/examples/city_center.yaml --out "$work/report.html" --quiet
if command -v chromium > /dev/null; then
  chromium --headless=new --no-sandbox --disable-gpu --no-first-run --disable-extensions \
    --disable-background-networking --disable-component-update --disable-sync \
    --proxy-server=socks5://127.0.0.1:9 --host-resolver-rules='MAP * ~NOTFOUND' \
    --user-data-dir="$work/profile" --hide-scrollbars --window-size=1300,900 \
    --virtual-time-budget=5000 --screenshot="$out/city_report.png" "file://$work/report.html" \
    > /dev/null 2>&1
else
  echo "make-readme-figures: chromium not installed, report screenshot kept as it was" >&2
fi
echo "make-readme-figures: wrote $(ls "$out" | tr '\n' ' ')"
