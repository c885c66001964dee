#!/usr/bin/env bash
# Builds droptort and runs every test: the README's test command, and what CI runs.
# The suite runs twice, optimised (release) and under ASan + UBSan (debug), the Python tests
# (pytest, tests/python) against the release build's module, then every libFuzzer target briefly (5 s each)
# (scripts/fuzz.sh). All run even if one fails; each prints its own summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
status=0
bash scripts/build.sh release
ctest --preset release || status=1
# Python: Debian's interpreter (the module is built for it, see CMakeLists.txt).
PYTHONPATH="$PWD/build/release/python" /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python || status=1
bash scripts/build.sh debug
ctest --preset debug || status=1
bash scripts/fuzz.sh 5 || status=1  # 5 s per target here (scripts/fuzz.sh alone: 8 s)
[ $status -eq 0 ] && echo "test.sh: release, Python and debug suites and fuzzers passed" || echo "test.sh: FAILED (see above)" >&2
exit $status
