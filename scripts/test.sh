#!/usr/bin/env bash
# Builds droptort and runs every test: the README's test command, and what CI runs.
# The suite runs twice, optimised (release) and under ASan + UBSan (debug), then every
# libFuzzer target briefly (scripts/fuzz.sh). All three run even if one fails.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
status=0
bash scripts/build.sh release
ctest --preset release || status=1
bash scripts/build.sh debug
ctest --preset debug || status=1
bash scripts/fuzz.sh || status=1
[ $status -eq 0 ] && echo "test.sh: release and debug suites and fuzzers passed" || echo "test.sh: FAILED (see above)" >&2
exit $status
