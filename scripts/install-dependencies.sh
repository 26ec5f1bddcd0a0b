#!/usr/bin/env bash
# Installs the Debian 12 packages clutchopt needs (as root), only those missing.
set -euo pipefail
packages=(
  g++ cmake make pkgconf
  libeigen3-dev libceres-dev libnlopt-cxx-dev coinor-libipopt-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev libsundials-dev
  catch2 librapidcheck-dev libbenchmark-dev gnuplot-nox
  libsqlite3-dev sqlite3 libtbb-dev libopenmpi-dev openmpi-bin libpagmo-dev
  libboost-dev libboost-math-dev librandom123-dev
  clang libclang-rt-14-dev
  python3-numpy python3-scipy python3-pandas python3-matplotlib python3-pytest
  pybind11-dev python3-pybind11 python3-dev python3-nbclient python3-nbformat python3-ipykernel
  chromium chromium-driver python3-selenium
)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-dependencies: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
