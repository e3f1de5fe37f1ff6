#!/usr/bin/env bash
# Installs lakecast's build and run-time dependencies from Debian 12 packages.
# Idempotent: does nothing when every package is already installed. Run as root.
#   --slurm  also the packages of scripts/slurm/selftest.sh and the single-machine
#            alternative (slurm-wlm, munge, GNU parallel); ctest does not need them.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libembree-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev libglm-dev
  libopenimageio-dev openimageio-tools libopencv-core-dev libpng-dev
  libtbb-dev libhwy-dev libnetcdf-dev netcdf-bin libgdal-dev gdal-bin
  libcli11-dev libtoml11-dev libcairo2-dev libfreetype-dev fonts-dejavu-core libfontconfig-dev fonts-noto-cjk
  catch2 libbenchmark-dev ffmpeg
  # tests only: the demo report opened in a real (headless) browser, tests/browser/
  chromium
)
if [ "${1:-}" = "--slurm" ]; then
  PACKAGES+=(slurm-wlm munge parallel)
fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq "${missing[@]}"
