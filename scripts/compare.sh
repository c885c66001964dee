#!/usr/bin/env bash
# Compares optimizers and plots the result: scripts/compare.sh [CONFIG] [OUT]
#   default: experiments/configs/compare-default.json into out/compare
# Installs what is missing (the build's packages and python3-matplotlib for the plots),
# builds, runs the comparison (resumable: rerun the same command after an interruption) and
# draws DIR/plots/*.png. `droptort compare` itself needs no Python.
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-experiments/configs/compare-default.json}"
out="${2:-out/compare}"
bash scripts/deps.sh python3-matplotlib
bash scripts/build.sh release
start=$SECONDS
build/release/experiments/droptort compare --config "$config" --out "$out"
echo "droptort: compare wall time $((SECONDS - start)) s"
/usr/bin/python3 experiments/plots/plot_compare.py "$out"
