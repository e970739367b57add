#!/usr/bin/env bash
# Installs the Debian 12 packages auvplan needs to build, test and plot.
# Installs only what is missing; safe to run again.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libpugixml-dev libcli11-dev nlohmann-json3-dev
  libtbb-dev libopenmpi-dev openmpi-bin
  libnetcdf-dev netcdf-bin libgeographiclib-dev
  python3 python3-matplotlib python3-numpy
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-xarray python3-pandas python3-netcdf4
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
