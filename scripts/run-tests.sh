#!/usr/bin/env bash
# Runs CTest for a preset and prints CTest's summary line as the very last line.
set -uo pipefail
preset=${1:-release}
log=$(mktemp)
# The soak test (label soak, minutes long) runs only with `make soak`.
exclude=soak
# Under the sanitizers the tests that drive the built binary through the
# README (docs), a browser (browser) or a Slurm cluster (slurm) are left to
# the release run: they add no code path the unit and CLI tests do not run
# sanitized, and take most of the sanitized run's time.
if [ "$preset" = asan ]; then exclude='soak|docs|browser|slurm'; fi
ctest --preset "$preset" -LE "$exclude" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
summary=$(grep -E "tests passed|No tests were found" "$log" | tail -n 1)
rm -f "$log"
# Where the time went: the slowest tests of this run (CTest keeps each test's
# last time in its cost data, which the next run uses to start them first).
costs=build/$preset/Testing/Temporary/CTestCostData.txt
if [ -f "$costs" ]; then
  echo
  echo "slowest tests ($preset, seconds):"
  awk '/^---/ {exit} NF == 3 {printf "%8.1f  %s\n", $3, $1}' "$costs" | sort -rn | head -n 12
fi
echo
echo "${summary:-ctest printed no summary}"
exit "$status"
