#!/usr/bin/env bash
# The main job: builds the droptort executable only (not the tests) and runs the default search (experiments/configs/search-default.json:
# the ramp search, 8 candidates per iteration in parallel, 3 000 evaluations of the robust objective
# with 16 starts at the middle and 8 across the inlet on the embedded default medium: overlapping grains, r = 0.05, porosity 0.7, seed 1), writing out/main/{best.json,best.png,accepted.png,trace.csv} and printing the
# held-out robustness of the layout found.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/build.sh release droptort
rm -rf out/main
build/release/experiments/droptort search --config experiments/configs/search-default.json --out out/main
