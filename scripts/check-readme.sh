#!/usr/bin/env bash
# Runs every command of the README's ```sh blocks against a built strata
# binary, as a user would type them in the clone's folder, and fails on the
# first one that exits non-zero.
#
#   scripts/check-readme.sh [BINARY [README]]
#   (default: build/release/src/strata/cli/strata and README.md)
#
# How the commands run, so that they work as written and leave nothing behind:
# - in a folder of symlinks to the clone's top-level entries, so relative
#   paths (scenarios/..., tests/data/...) resolve and outputs (runs/, ...)
#   land in a temporary folder; build/release/src/strata/cli/strata there
#   is BINARY, and `strata` is on the PATH, as after `make install`;
#   build/release/python is the build's Python package (when it has one), and
#   python3 on the PATH is $STRATA_PYTHON3 when set;
# - HOME and the XDG folders point into the temporary folder, so nothing is
#   written to the user's own data folders;
# - an absolute /tmp/... path is moved into the temporary folder (two checks
#   at once must not share /tmp/r);
# - the lines of one block run in one shell, in order (an `export` holds for
#   the lines after it).
# Lines that are not run, and why:
# - `make ...`: they install packages, build the project, run the whole test
#   suite (this script is part of it) or install into PREFIX; CI runs them;
# - lines that use ../shared (the development machine's maps and
#   recordings) when the clone has no ../shared: a user's clone has none;
# - lines that run python3 or set PYTHONPATH when the build has no Python
#   package (STRATA_PYTHON off, as in the sanitized builds).
# A line may end in a marker that this script obeys, e.g. a campaign of
# 100 missions run with fewer seeds to keep the check short:
#   strata campaign --seeds 100 --json   # ... [check-readme: --seeds 2]
# (the marker's option replaces the line's option of the same name).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
binary=${1:-$repo/build/release/src/strata/cli/strata}
readme=${2:-$repo/README.md}
if [ ! -x "$binary" ]; then
  echo "check-readme: $binary: no such executable (build first: make build)" >&2
  exit 2
fi
binary=$(realpath "$binary")

work=$(mktemp -d "${TMPDIR:-/tmp}/strata-readme.XXXXXX")
trap 'rm -rf "$work"' EXIT
clone=$work/clone
mkdir -p "$clone/build/release/src/strata/cli" "$work/bin" "$work/tmp" "$work/home"
for entry in "$repo"/*; do
  name=$(basename "$entry")
  case $name in build | runs) continue ;; esac
  ln -s "$entry" "$clone/$name"
done
ln -s "$binary" "$clone/build/release/src/strata/cli/strata"
ln -s "$binary" "$work/bin/strata"
# The Python package of the same build (issue 17), where the README's PYTHONPATH
# points, and the interpreter it is built for (STRATA_PYTHON3, set by CTest).
build_dir=$(cd "$(dirname "$binary")/../../.." && pwd)
has_python=0
if [ -d "$build_dir/python/strata" ]; then
  ln -s "$build_dir/python" "$clone/build/release/python"
  has_python=1
fi
if [ -n "${STRATA_PYTHON3:-}" ]; then ln -s "$STRATA_PYTHON3" "$work/bin/python3"; fi
has_shared=0
if [ -d "$repo/../shared" ]; then
  ln -s "$(realpath "$repo/../shared")" "$work/shared"
  has_shared=1
fi

# The ```sh blocks, one file each, continuation lines joined.
awk -v dir="$work" '
  /^```sh[[:space:]]*$/ { n++; file = sprintf("%s/block%03d.txt", dir, n); inside = 1; next }
  /^```/ { inside = 0; next }
  inside {
    line = $0
    if (pending != "") { line = pending " " line; pending = "" }
    if (line ~ /\\$/) { sub(/\\$/, "", line); pending = line; next }
    print line > file
  }
' "$readme"

run=0
skipped=0
shopt -s nullglob
for block in "$work"/block*.txt; do
  script=$work/run.sh
  {
    echo 'set -o pipefail'
    echo "cd $(printf %q "$clone")"
    echo "export PATH=$(printf %q "$work/bin"):\$PATH HOME=$(printf %q "$work/home")"
    echo "export XDG_DATA_HOME=\$HOME/.local/share XDG_CONFIG_HOME=\$HOME/.config XDG_CACHE_HOME=\$HOME/.cache"
  } > "$script"
  while IFS= read -r line || [ -n "$line" ]; do
    cmd=$(sed -e 's/^[[:space:]]*//' -e 's/[[:space:]]*$//' <<< "$line")
    case $cmd in '' | '#'*) continue ;; esac
    if [[ $cmd == make\ * || $cmd == make ]]; then
      echo "check-readme: skip (a make target; CI runs it): $cmd"
      skipped=$((skipped + 1))
      continue
    fi
    if [[ $cmd == *../shared* && $has_shared == 0 ]]; then
      echo "check-readme: skip (no ../shared next to this clone): $cmd"
      skipped=$((skipped + 1))
      continue
    fi
    if [[ ($cmd == *python3\ * || $cmd == *PYTHONPATH*) && $has_python == 0 ]]; then
      echo "check-readme: skip (this build has no Python package, e.g. a sanitized one): $cmd"
      skipped=$((skipped + 1))
      continue
    fi
    if [[ $cmd =~ \[check-readme:\ (--[a-z-]+)\ ([^]]+)\] ]]; then
      option=${BASH_REMATCH[1]}
      value=${BASH_REMATCH[2]}
      replaced=$(sed -E "s/(^|[[:space:]])$option[[:space:]]+[^[:space:]]+/\\1$option $value/" <<< "$cmd")
      echo "check-readme: run with $option $value (the README's marker): $cmd"
      cmd=$replaced
    fi
    cmd=$(sed -E "s#(^|[[:space:]=])/tmp/#\\1$work/tmp/#g" <<< "$cmd")
    # The command on a line of its own: its trailing comment ends there.
    {
      echo "printf '+ %s\\n' $(printf %q "$line")"
      echo "{"
      echo "$cmd"
      echo "} >> $(printf %q "$work/log") 2>&1 || { status=\$?; echo \"check-readme: README command failed (exit \$status): \"$(printf %q "$line") >&2; tail -n 20 $(printf %q "$work/log") >&2; exit 1; }"
    } >> "$script"
    run=$((run + 1))
  done < "$block"
  bash "$script"
done

if [ "$run" -eq 0 ]; then
  echo "check-readme: no commands found in $readme" >&2
  exit 1
fi
echo "check-readme: $run README commands ran and exited 0 ($skipped skipped)"
