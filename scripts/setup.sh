#!/usr/bin/env bash
# Installs every Debian 12 package gransph needs (as root), then configures and builds it.
# Usage: scripts/setup.sh [BUILD_DIR]   (default: build)
#   GRANSPH_TARGETS="gransph ...": build only these targets (default: everything, the tests
#   included); scripts/run-default.sh builds gransph alone.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"$here/build"}

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libvtk9-dev libosmesa6-dev
  catch2 libtomlplusplus-dev libcli11-dev libfmt-dev libspdlog-dev nlohmann-json3-dev
  ffmpeg
  xvfb  # an X server for the ParaView script's test (Debian's ParaView renders through X only)
  libopenmpi-dev openmpi-bin
  libgdal-dev  # DEMs (bed.surface_file) and the hazard maps (GeoTIFF)
  python3-numpy python3-gdal python-matplotlib-data  # scripts/jacksboro_dem.py: the real-DEM case's GeoTIFF
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: missing Debian packages: ${missing[*]} (run as root, or install them)" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The real-DEM case's GeoTIFF, cropped from Debian's copy of the USGS grid (not kept in the repository).
if [ ! -f "$here/cases/terrain/jacksboro_dem.tif" ]; then
  /usr/bin/python3 "$here/scripts/jacksboro_dem.py" "$here/cases/terrain/jacksboro_dem.tif"
fi

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
targets=()
for t in ${GRANSPH_TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build" -j "$(nproc)" "${targets[@]}"
