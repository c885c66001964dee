#!/usr/bin/env bash
# Builds the libFuzzer targets (part of the `debug` preset: clang, ASan + UBSan) and runs each for a
# short fixed time from its seed corpus (fuzz/corpus/<name>/, left unchanged).
# Fails, naming the target and keeping the reproducer, on any crash, leak, hang or sanitizer report.
# Usage: scripts/fuzz.sh [seconds per target, default 8] [target ...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-8}"
shift || true
work="$(mktemp -d /tmp/droptort_fuzz.XXXXXX)"
# The build's output only on failure (clang's vectorizer remarks on the -O1 kernel are noise).
{ [ -f build/debug/build.ninja ] || cmake --preset debug; } >"$work/build.log" 2>&1 &&
  cmake --build --preset debug -j "${DROPTORT_JOBS:-2}" >>"$work/build.log" 2>&1 ||
  { tail -40 "$work/build.log" >&2; echo "fuzz: FAILED to build (log $work/build.log)" >&2; exit 1; }
targets=("$@")
[ ${#targets[@]} -eq 0 ] && read -r -a targets <<<"$(tr ';' ' ' <build/debug/fuzz/targets.txt)"
# Each target is one process on one core: as many run at once as there are build jobs, and their
# lines are printed in the list's order.
run_one() {
  local t="$1" log="$work/$1.log"
  mkdir -p "$work/$t"
  # New inputs go to the scratch corpus (first folder); the checked-in seeds are only read.
  if build/debug/fuzz/fuzz_"$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
       -print_final_stats=1 -artifact_prefix="$work/$t-" "$work/$t" "fuzz/corpus/$t" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    echo "fuzz: $t ok ($runs inputs in ${seconds} s)" >"$work/$t.status"
  else
    echo "FAILED" >"$work/$t.status"
  fi
}
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "${DROPTORT_JOBS:-2}" ]; do wait -n || true; done
  run_one "$t" &
done
wait
failed=()
for t in "${targets[@]}"; do
  if [ "$(cat "$work/$t.status" 2>/dev/null)" = FAILED ] || [ ! -s "$work/$t.status" ]; then
    failed+=("$t")
    echo "fuzz: $t FAILED - log $work/$t.log, reproducer:" "$work/$t"-* >&2
    grep -E 'ERROR|SUMMARY|runtime error|terminate|deadly' "$work/$t.log" | head -20 >&2 || tail -30 "$work/$t.log" >&2
  else
    cat "$work/$t.status"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}" >&2
  exit 1
fi
rm -rf "$work"
echo "fuzz: all ${#targets[@]} targets passed"
