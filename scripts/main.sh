#!/usr/bin/env bash
# The main job: builds the droptort executable only (not the tests) and runs the default search
# (the config of `droptort search --print-config`, committed as
# experiments/configs/search-default.json) on the embedded default medium (overlapping grains,
# r = 0.05, porosity 0.7, seed 1), writing out/main/{config.json,best.json,best.png,accepted.png,
# trace.csv,checkpoint.jsonl} and printing the held-out robustness of the layout it found.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/build.sh release droptort
rm -rf out/main
build/release/experiments/droptort search --out out/main
