#!/usr/bin/env bash
# Configures (once) and builds one CMake preset: scripts/build.sh [release|native|debug]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
[ -f "build/$preset/build.ninja" ] || cmake --preset "$preset"
cmake --build --preset "$preset" -j "${DROPTORT_JOBS:-2}"  # the machine has 2 cores
