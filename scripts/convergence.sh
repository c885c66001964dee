#!/usr/bin/env bash
# The convergence study of results/convergence/ (issue 15): scripts/convergence.sh [OUT]
#   default OUT: results/convergence. Seven sweeps with paired variants, each resumable (rerun
#   the same command after an interruption: finished media are kept in OUT/*/checkpoint.jsonl),
#   then the plots and the combined table. Files too large to commit are removed afterwards
#   (checkpoint.jsonl, fig4/droplets.csv); the command regenerates them bit for bit.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-results/convergence}"
bash scripts/build.sh release droptort
exe=build/release/experiments/droptort
for run in dt:convergence-dt variants:convergence-variants fine:convergence-fine-dt fig4-dt2.5e-6:fig4-dt2.5e-6 \
           fig4:fig4-converged replicate:convergence-replicate finest:convergence-finest; do
    name="${run%%:*}"
    start=$SECONDS
    "$exe" sweep --config "experiments/configs/${run#*:}.json" --out "$out/$name"
    echo "droptort: $name sweep wall time $((SECONDS - start)) s"
done
/usr/bin/python3 experiments/plots/plot_convergence.py "$out"
# The dt ladder over the media of every 32-droplet run (disjoint seeds): pooled.csv, pooled_richardson.csv
/usr/bin/python3 experiments/plots/pool_convergence.py "$out" "$out/dt" "$out/fine" "$out/replicate" "$out/finest"
rm -f "$out"/*/checkpoint.jsonl "$out"/*/fig4/droplets.csv
