#!/usr/bin/env bash
# Builds droptort and runs every test: the README's test command, and what CI runs.
#   release: the suite (ctest; it also installs the library and builds examples/cpp against the
#            install tree);
#   docs:    the documentation site built with warnings as errors, links checked (scripts/docs.sh),
#            before the Python tests, which check its reference pages and need its Sphinx;
#   python:  the Python package pip-installed into a venv (build/venv) and its tests (pytest,
#            tests/python) run against that installed package;
#   debug:   the suite under ASan + UBSan (clang), then every libFuzzer target briefly (5 s each).
# All run even if one fails; each prints its own summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
status=0
bash scripts/build.sh release
ctest --preset release || status=1
bash scripts/docs.sh || status=1
# Python: the package as a user installs it (Debian's interpreter, whose numpy, scipy, pytest and
# matplotlib the venv sees), then imported from another folder.
rm -rf build/venv
/usr/bin/python3 -m venv --system-site-packages build/venv
if build/venv/bin/pip install --quiet --no-build-isolation --no-index . &&
   (cd /tmp && "$OLDPWD/build/venv/bin/python" -c "import droptort; print('import droptort from /tmp:', droptort.__file__)"); then
  DROPTORT_TEST_INSTALLED=1 build/venv/bin/python -m pytest -q -p no:cacheprovider tests/python || status=1
else
  echo "test.sh: pip install of the Python package failed" >&2
  status=1
fi
bash scripts/build.sh debug
ctest --preset debug || status=1
bash scripts/fuzz.sh 5 || status=1  # 5 s per target here (scripts/fuzz.sh alone: 8 s)
[ $status -eq 0 ] && echo "test.sh: release, Python, docs and debug suites and fuzzers passed" || echo "test.sh: FAILED (see above)" >&2
exit $status
