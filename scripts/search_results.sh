#!/usr/bin/env bash
# The structure-search results (results/search/): each method of experiments/configs/search-<method>.json
# on five media (the embedded default medium, seeds 2 and 3 of the same generator, side walls, fine
# grains r = 0.02), every run with the same wall-time budget on 2 threads, then a summary of the
# held-out reports (experiments/plots/summarize_search.py: summary.md, summary.csv, best.png grid).
# Usage: [METHODS="..."] [MEDIA="..."] scripts/search_results.sh [SECONDS per run, default 600] [SEEDS, default "1 2 3 4 5"] [OUT, default results/search]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
seeds="${2:-1 2 3 4 5}"
out="${3:-results/search}"
methods="${METHODS:-ramp-search path-guided beam map-elites chains-cmaes}"
media="${MEDIA:-default seed2 seed3 walls fine}"  # e.g. MEDIA="default seed2"
bash scripts/deps.sh python3-matplotlib
bash scripts/build.sh release droptort
D="${DROPTORT:-build/release/experiments/droptort}"  # DROPTORT=another binary (e.g. a copy kept while you rebuild)
mkdir -p "$out/media"
$D generate --quiet --porosity 0.7 --seed 1 --out "$out/media/default.json"
$D generate --quiet --porosity 0.7 --seed 2 --out "$out/media/seed2.json"
$D generate --quiet --porosity 0.7 --seed 3 --out "$out/media/seed3.json"
$D generate --quiet --porosity 0.7 --seed 1 --walls --out "$out/media/walls.json"
$D generate --quiet --porosity 0.7 --radius 0.02 --seed 1 --out "$out/media/fine.json"
for medium in $media; do
  for method in $methods; do
    for seed in $seeds; do
      dir="$out/$medium/$method/seed-$seed"
      [ -f "$dir/best.json" ] || [ -f "$dir/FAILED" ] && continue  # done in an earlier run of this script
      rm -rf "$dir"
      mkdir -p "$(dirname "$dir")"
      echo "search_results: $medium $method seed $seed (${seconds} s)" >&2
      $D search --quiet --threads 2 --config "experiments/configs/search-$method.json" --medium "$out/media/$medium.json" \
        --time "$seconds" --seed "$seed" --out "$dir" 2> "$dir.stderr" ||
        { cat "$dir.stderr" >&2; mkdir -p "$dir"; mv "$dir.stderr" "$dir/FAILED"; rm -f "$dir/checkpoint.jsonl"; continue; }
      rm -f "$dir.stderr"
      # The checkpoint (megabytes, only needed to resume) goes; the trace keeps its first and last
      # rows and every row that raised the best so far.
      rm -f "$dir/checkpoint.jsonl"
      awk -F, 'NR <= 2 || $5 != last { print; last = $5; tail = ""; next } { tail = $0 } END { if (tail != "") print tail }' \
        "$dir/trace.csv" > "$dir/improvements.csv" && rm "$dir/trace.csv"
    done
  done
done
/usr/bin/python3 experiments/plots/summarize_search.py "$out"  # Debian's, with python3-matplotlib
