#!/usr/bin/env bash
# Installs the Debian 12 packages trackdyn needs. Idempotent: installs only what is missing.
set -euo pipefail
packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libboost-dev libsundials-dev clang-14 libclang-rt-14-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy python3-dev pybind11-dev
  python3-pytest python3-venv python3-pip python3-setuptools python3-wheel
  libopenmpi-dev openmpi-bin
  zip unzip
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install_deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
