#!/usr/bin/env bash
# Builds the documentation site (docs/, Sphinx with myst-parser, breathe and numpydoc) into
# build/docs/html with every warning an error, and checks its internal links. Installs what is
# missing through scripts/deps.sh --docs; builds without droptort (the Python extension is
# mocked, Doxygen reads the headers), but the reference pages are then the small sample's.
#   scripts/docs.sh            (DROPTORT_EXE=path: the droptort whose reference listing to use)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh --docs
start=$SECONDS
rm -rf build/docs && mkdir -p build/docs/doxygen
doxygen docs/Doxyfile
[ ! -s build/docs/doxygen/warnings.log ] || { cat build/docs/doxygen/warnings.log >&2; echo "docs: Doxygen warned" >&2; exit 1; }
# The reference pages (docs/reference/, generated, not committed) come from the executable's
# `droptort reference --json` when it prints one, else from the committed sample listing.
exe="${DROPTORT_EXE:-build/release/experiments/droptort}"
if [ -x "$exe" ] && "$exe" reference --json >/dev/null 2>&1; then source=(); export DROPTORT_EXE="$exe"; else source=(--json tests/python/fixtures/reference_sample.json); fi
/usr/bin/python3 docs/generate_reference.py "${source[@]}" --out docs/reference
# sphinx-build -n: every cross-reference must resolve; -W --keep-going: every warning is reported, then fails.
/usr/bin/python3 -m sphinx -q -W --keep-going -n -b html -d build/docs/doctrees docs build/docs/html
/usr/bin/python3 docs/check_links.py build/docs/html
echo "docs: build/docs/html/index.html in $((SECONDS - start)) s, no warnings"
