#!/usr/bin/env bash
# A C++ program of its own against an install tree (ctest: Consumer.*): `cmake --install` the
# build, configure examples/cpp with find_package(droptort), build it, run it.
#   tests/consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1" source="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/droptort"
"$work/prefix/bin/droptort" --version
cmake -S "$source/examples/cpp" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
out=$("$work/consumer/search_example")
echo "$out"
grep -q "^ramp-search: 120 evaluations (evaluations)" <<< "$out"
grep -q "^one-grain: 120 evaluations (evaluations)" <<< "$out"
