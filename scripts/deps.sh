#!/usr/bin/env bash
# Installs the Debian packages droptort needs, only those that are missing.
# Usage: scripts/deps.sh [--docs] [extra-package ...]
#   --docs: the documentation's packages (scripts/docs.sh) instead of the build's
set -euo pipefail
docs=(python3-sphinx python3-myst-parser python3-breathe doxygen python3-numpydoc python3-sphinx-rtd-theme)
packages=(
  cmake g++ ninja-build pkg-config git
  clang-14 libclang-rt-14-dev
  libeigen3-dev libnlopt-cxx-dev libtbb-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev libcairo2-dev librandom123-dev libpagmo-dev
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-scipy
  python3-venv python3-pip
  "$@"
)
[ "${1:-}" = "--docs" ] && packages=("${docs[@]}" "${@:2}")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "droptort: installing missing packages: ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
# Package lists may be stale or absent on a fresh machine: update once if the install fails.
$sudo apt-get install -y --no-install-recommends "${missing[@]}" ||
  { $sudo apt-get update && $sudo apt-get install -y --no-install-recommends "${missing[@]}"; }
