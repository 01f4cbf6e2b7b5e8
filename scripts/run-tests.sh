#!/usr/bin/env bash
# Runs CTest for a preset and prints CTest's summary line as the very last line.
set -uo pipefail
preset=${1:-release}
log=$(mktemp)
# The soak test (label soak, minutes long) runs only with `make soak`.
ctest --preset "$preset" -LE soak 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
summary=$(grep -E "tests passed|No tests were found" "$log" | tail -n 1)
rm -f "$log"
echo
echo "${summary:-ctest printed no summary}"
exit "$status"
