#!/usr/bin/env bash
# The MPI overhead on one machine: 1 process x 2 threads against mpirun -n 2 x 1 thread, for a
# sweep, a comparison and a search, alternating the two sides (A B A B ...), and the MPI
# traffic rank 0 reports. Prints one CSV row per run and the median ratios per workload: of
# units per second of the distributed phase, and of units per CPU-second of the whole command
# (user + system of every process, mpirun's included), which a machine shared with other jobs
# does not skew.
#   scripts/mpi_overhead.sh [PAIRS] [short|long]   (default 3 pairs, short; builds droptort if needed)
# short: jobs of 1 to 8 seconds on 2 cores (start-up weighs); long: about a minute each.
set -euo pipefail
cd "$(dirname "$0")/.."
pairs="${1:-3}"
size="${2:-short}"
case $size in
    short) media=40 budget=40 evals=320 ;;
    long) media=3200 budget=320 evals=9600 ;;
    *) echo "mpi_overhead.sh: the size must be short or long (got '$size')" >&2; exit 2 ;;
esac
bash scripts/build.sh release droptort >/dev/null
exe="$PWD/build/release/experiments/droptort"
mpi="mpirun --oversubscribe -n 2"
[ "$(id -u)" -eq 0 ] && mpi="mpirun --allow-run-as-root --oversubscribe -n 2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/sweep.json" <<'JSON'
{"porosities": [0.6, 0.7, 0.8, 0.9], "media": MEDIA, "droplets": 8, "seed": 3,
 "fig3": {"droplets": 0}, "fig5": {"porosity": 0}, "sensitivity": {"media": 0}}
JSON
cat >"$work/compare.json" <<'JSON'
{"schema": "droptort.compare/1",
 "optimizers": [{"name": "local-search"}, {"name": "random-search", "settings": {"batch": 4}},
                {"name": "nlopt:LN_COBYLA"}, {"name": "pagmo:cmaes"}],
 "objectives": [{"label": "robust", "kind": "robust", "starts": 8, "jitter": 1e-3}],
 "instances": {"count": 2}, "seeds": 2, "budget": {"evaluations": BUDGET}, "held_out": {"starts": 8}}
JSON
sed -i "s/MEDIA/$media/" "$work/sweep.json"
sed -i "s/BUDGET/$budget/" "$work/compare.json"
cat >"$work/search.json" <<'JSON'
{"optimizer": "path-guided", "optimizer_settings": {"batch": 8},
 "objective": {"kind": "robust", "starts": 8, "jitter": 1e-3}, "robustness": {"starts": 8}, "seed": 1}
JSON
# Seconds of the distributed phase: the sweep's own timer, the last traced evaluation of a
# search, the whole command for a comparison.
run_one() {  # workload side
    local w=$1 side=$2 out="$work/$1-$2-$RANDOM" pre="" t0 t1 secs units err
    [ "$side" = mpi ] && pre="$mpi" && flags="--threads 1" || flags="--threads 2"
    t0=$(date +%s.%N)
    local timed="/usr/bin/time -o $out.cpu -f %U+%S"
    case $w in
    sweep) $timed $pre "$exe" $flags sweep --config "$work/sweep.json" --out "$out" >/dev/null 2>"$out.err"
           secs=$(python3 -c "import json;print(json.load(open('$out/summary.json'))['sweep_seconds_this_run'])")
           units=$((4 * media * 8)) ;;  # droplets
    compare) $timed $pre "$exe" $flags compare --config "$work/compare.json" --out "$out" >/dev/null 2>"$out.err"
           t1=$(date +%s.%N); secs=$(python3 -c "print($t1 - $t0)")
           units=$((4 * 2 * 2 * budget)) ;;  # evaluations
    search) $timed $pre "$exe" $flags search --config "$work/search.json" --evaluations "$evals" --out "$out" >/dev/null 2>"$out.err"
           secs=$(tail -1 "$out/trace.csv" | cut -d, -f3)
           units=$evals ;;
    esac
    traffic=$(grep -o "MPI: .*" "$out.err" | tr ',' ';' || true)
    cpu=$(python3 -c "print($(tail -1 "$out.cpu"))")
    echo "$w,$side,$secs,$(python3 -c "print(round($units / $secs, 3))"),$cpu,$(python3 -c "print(round($units / $cpu, 3))"),$traffic"
}
echo "workload,side,seconds,units_per_s,cpu_seconds,units_per_cpu_s,traffic"
for w in sweep compare search; do
    for ((p = 0; p < pairs; ++p)); do
        run_one $w threads
        run_one $w mpi
    done
done | tee "$work/rows.csv"
python3 - "$work/rows.csv" <<'PY'
import csv, statistics, sys
rows = list(csv.reader(open(sys.argv[1])))
for w in ("sweep", "compare", "search"):
    a = [float(r[3]) for r in rows if r[0] == w and r[1] == "threads"]
    b = [float(r[3]) for r in rows if r[0] == w and r[1] == "mpi"]
    ca = [float(r[5]) for r in rows if r[0] == w and r[1] == "threads"]
    cb = [float(r[5]) for r in rows if r[0] == w and r[1] == "mpi"]
    ratios = [y / x for x, y in zip(a, b)]
    cratios = [y / x for x, y in zip(ca, cb)]
    print(f"{w}: per s: 1x2 threads {statistics.median(a):.3f}, 2 ranks x 1 thread {statistics.median(b):.3f}, "
          f"ratio {statistics.median(ratios):.3f} {['%.3f' % r for r in ratios]}; per CPU-s: {statistics.median(ca):.3f}, "
          f"{statistics.median(cb):.3f}, ratio {statistics.median(cratios):.3f} {['%.3f' % r for r in cratios]}")
PY
