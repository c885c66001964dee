#!/usr/bin/env bash
# Reproduces the paper's experiments: scripts/reproduce.sh [CONFIG] [OUT]
#   default: experiments/configs/fig4-preset.json into results/
# Installs what is missing (the build's packages and python3-matplotlib for the plots),
# builds, runs the sweep (resumable: rerun the same command after an interruption) and plots.
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-experiments/configs/fig4-preset.json}"
out="${2:-results}"
bash scripts/deps.sh python3-matplotlib
bash scripts/build.sh release
start=$SECONDS
build/release/experiments/droptort sweep --config "$config" --out "$out"
echo "droptort: sweep wall time $((SECONDS - start)) s"
/usr/bin/python3 experiments/plots/plot_sweep.py "$out"
