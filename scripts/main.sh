#!/usr/bin/env bash
# The main job: builds droptort and runs the default demo, writing results to out/main/.
# (Until the search layer lands this is a simulation on the embedded default medium:
#  overlapping grains, r = 0.05, porosity 0.7, seed 1.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/build.sh release
exe=build/release/experiments/droptort
mkdir -p out/main
$exe generate --porosity 0.7 --radius 0.05 --seed 1 --out out/main/medium.json
$exe simulate --medium out/main/medium.json --out out/main/result.json --png out/main/droplet.png --path
echo "droptort: wrote out/main/medium.json, out/main/result.json, out/main/droplet.png"
