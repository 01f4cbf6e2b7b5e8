#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds a consumer with find_package(Strata).
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
# `make install` is this command: the binary lands in PREFIX/bin and runs from there.
"$work/prefix/bin/strata" --version
"$work/prefix/bin/strata" validate "$source_dir/scenarios/kitchen.yaml" > /dev/null
cmake -S "$source_dir/tests/install/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/consumer"
