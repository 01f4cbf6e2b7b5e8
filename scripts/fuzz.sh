#!/usr/bin/env bash
# Builds the libFuzzer targets (CMake preset `fuzz`: clang, ASan + UBSan) and
# runs each for FUZZ_S seconds (default 60) from its seed corpus
# tests/fuzz/corpus/<target>/ with its dictionary tests/fuzz/<target>.dict.
# A crash, a leak, an input slower than 1 s or one that needs more than 512 MB
# fails the run; the input is kept in build/fuzz/artifacts/. New inputs the
# fuzzer finds go to a scratch corpus, never into the repository.
#   FUZZ_S=600 make fuzz          # ten minutes per target
#   FUZZ_TARGETS="mdp" make fuzz  # one target
set -euo pipefail
cd "$(dirname "$0")/.."
fuzz_s=${FUZZ_S:-60}
targets=${FUZZ_TARGETS:-"scenario ros_map mdp predicate store_record"}

cmake --preset fuzz > /dev/null
cmake --build --preset fuzz

artifacts=build/fuzz/artifacts
mkdir -p "$artifacts"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
for t in $targets; do
  mkdir -p "$work/$t"
  log="$work/$t.log"
  if LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp" \
      "build/fuzz/tests/fuzz/${t}_fuzz" "$work/$t" "tests/fuzz/corpus/$t" \
      -dict="tests/fuzz/$t.dict" -max_total_time="$fuzz_s" -timeout=1 -rss_limit_mb=512 \
      -malloc_limit_mb=512 -print_final_stats=1 -artifact_prefix="$artifacts/$t-" \
      > "$log" 2>&1; then
    execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
    echo "fuzz: $t: ${execs:-?} inputs in $fuzz_s s, no crash, leak, hang or out-of-memory"
    passed=$((passed + 1))
  else
    echo "fuzz: $t FAILED (input kept under $artifacts/):"
    grep -E "ERROR|SUMMARY|Test unit written|==[0-9]+==|deadly|timeout" "$log" | head -20 || true
    failed=$((failed + 1))
  fi
done
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
