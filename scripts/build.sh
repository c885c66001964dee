#!/usr/bin/env bash
# Configures (once) and builds one CMake preset, or one target of it:
#   scripts/build.sh [release|native|debug] [TARGET]   (e.g. scripts/build.sh release droptort)
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
target="${2:-}"
[ -f "build/$preset/build.ninja" ] || cmake --preset "$preset"
cmake --build --preset "$preset" -j "${DROPTORT_JOBS:-2}" ${target:+--target "$target"}  # the machine has 2 cores
