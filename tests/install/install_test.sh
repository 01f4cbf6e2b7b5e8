#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds a consumer with find_package(Strata);
# with PYTHON3 (the build has the Python package), imports the installed package from the prefix.
#   install_test.sh BUILD_DIR SOURCE_DIR [PYTHON3]
set -euo pipefail
build_dir=$1
source_dir=$2
python3=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
# `make install` is this command: the binary lands in PREFIX/bin and runs from there.
"$work/prefix/bin/strata" --version
"$work/prefix/bin/strata" validate "$source_dir/scenarios/kitchen.yaml" > /dev/null
# The installed binary reads the installed recordings, from any folder.
mkdir "$work/anywhere"
(cd "$work/anywhere" && "$work/prefix/bin/strata" bench mpc --persons 2 --problems 2 --missions 0 \
  --solvers native --json > "$work/bench.json")
grep -q "\"$work/prefix/share/strata/data/pedestrians/eth_hotel.csv\"" "$work/bench.json" ||
  { echo "install: bench mpc did not read share/strata/data/pedestrians"; exit 1; }
cmake -S "$source_dir/tests/install/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/build/consumer"

if [ -n "$python3" ]; then
  # Debian's layout under any prefix; run from an empty folder, so that nothing but
  # PYTHONPATH can find the package.
  package=$work/prefix/lib/python3/dist-packages/strata
  for f in __init__.py __init__.pyi _strata.pyi py.typed; do
    [ -f "$package/$f" ] || { echo "install: $package/$f missing"; exit 1; }
  done
  mkdir "$work/empty"
  (cd "$work/empty" && PYTHONPATH="$work/prefix/lib/python3/dist-packages" "$python3" -c '
import sys, strata
assert strata.__file__.startswith(sys.argv[1]), strata.__file__
assert strata._strata.__doc__ and strata.run.__doc__
print("strata", strata.__version__, "from", strata.__file__)
print(strata.Scenario.load(sys.argv[2]).validate())
' "$package" "$source_dir/scenarios/kitchen.yaml")
fi
