#!/usr/bin/env bash
# Installs every Debian package riskplan needs to build, test and benchmark.
# Safe to run again: apt-get skips what is already installed. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev            # core: Vec2/Vec3, linear algebra
  libgeographiclib-dev     # core: WGS84 <-> mission frame (azimuthal equidistant), geodesics
  proj-data                # exchange: EGM96 geoid /usr/share/proj/egm96_15.gtx (AMSL heights)
  proj-bin gdal-bin        # tests: reference values from cct / gdallocationinfo; examples: gdal_translate
  libgdal-dev              # core: GeoTIFF rasters, GeoJSON/KML/Shapefile vectors
  libyaml-cpp-dev          # missions: YAML mission files
  libboost-dev libboost-graph-dev   # optimizer: lattice A*, geometry
  libnlopt-cxx-dev         # optimizer: SLSQP / COBYLA
  coinor-libipopt-dev      # optimizer: interior-point NLP
  libfftw3-dev             # risk: FFT convolutions for risk maps
  libopenmpi-dev openmpi-bin  # MPI (RISKPLAN_MPI, on when found): mpirun mission-planner map
  libcairo2-dev            # tools/plot: figures (PNG, SVG, PDF), antialiased
  fonts-dejavu-core        # tools/plot: DejaVu Sans, the figures' font
  libjs-leaflet            # report: Leaflet, inlined into the offline HTML report
  chromium chromium-driver # tests: the report opened in headless Chromium (ReportBrowser)
  libcli11-dev             # tools: mission-planner command line
  nlohmann-json3-dev       # tools: JSON output
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev         # tools/bench
  clang libfuzzer-14-dev   # tests/fuzz: libFuzzer targets (tools/run-fuzz.sh)
  pybind11-dev python3-dev # python: the module riskplan (for Debian's /usr/bin/python3)
  python3-numpy python3-pytest  # python: arrays in and out; tests/python
  python3-matplotlib       # examples/python: figures
  python3-yaml             # tools/run-mutations.py: mutated mission files
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
