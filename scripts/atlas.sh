#!/usr/bin/env bash
# The max-tortuosity atlas (results/atlas/): one search per cell and seed of
# experiments/configs/atlas.json, each judged by its held-out report, then the walls cell
# phi 0.7, r 0.05 searched for twice the cell budget, the figures (plot_atlas.py) and the channel
# law's fit (atlas_law.py). Resumable: rerun the same command after an interruption.
# Usage: scripts/atlas.sh [CONFIG, default experiments/configs/atlas.json] [OUT, default results/atlas]
#   DROPTORT=another binary (e.g. a copy kept while you rebuild)
set -euo pipefail
cd "$(dirname "$0")/.."
config="${1:-experiments/configs/atlas.json}"
out="${2:-results/atlas}"
bash scripts/deps.sh python3-matplotlib
D="${DROPTORT:-build/release/experiments/droptort}"
[ -n "${DROPTORT:-}" ] || bash scripts/build.sh release droptort
start=$SECONDS
$D atlas --config "$config" --out "$out"
echo "droptort: atlas wall time $((SECONDS - start)) s"
# The walls goal: the default search on the walls cell's start medium for 10 minutes on 2 cores.
walls="$out/cells/phi0.70-r0.050-walls"
if [ -f "$walls/medium.json" ] && [ ! -f "$out/walls-10min/best.json" ]; then
  start=$SECONDS
  resume=()
  [ -f "$out/walls-10min/config.json" ] && resume=(--resume)  # an interrupted run continues
  $D search --medium "$walls/medium.json" --cpu-time 1200 --seed 1 --out "$out/walls-10min" "${resume[@]}"
  rm -f "$out/walls-10min/checkpoint.jsonl"  # megabytes, only needed to resume
  echo "droptort: walls 10-minute search wall time $((SECONDS - start)) s"
fi
/usr/bin/python3 experiments/plots/plot_atlas.py "$out"
/usr/bin/python3 experiments/plots/atlas_law.py "$out"
