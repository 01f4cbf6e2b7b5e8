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
#
# Two end-to-end tests are left to the release run as well, for the same
# reason: the plaza campaign (the campaign code of the other CampaignCli
# tests, the recorded crowds of CrowdMission and the scenario suite, all run
# sanitized) and the SIGKILL crash test (SQLite's durability; the store's
# code runs sanitized in its unit tests). In the release run they took 89 s
# and 76 s of its 588 s of test time (CTest cost data); sanitized, several times that.
by_name='^$'
if [ "$preset" = asan ]; then
  exclude='soak|docs|browser|slurm'
  by_name='^(CampaignCli\.ThePlazasRunWithTheirRecordedCrowds|ExperienceStoreCrash\.EveryAcknowledgedRecordSurvivesSigkill)$'
fi
ctest --preset "$preset" -LE "$exclude" -E "$by_name" 2>&1 | tee "$log"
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
