#!/usr/bin/env bash
# Installs every Debian package Strata needs to build, test and run.
# Idempotent: packages already present are skipped, apt-get update runs at most once.
#   --slurm   also Slurm and munge (scripts/slurm-campaign.sh and the `slurm`
#             CTest label, which starts a one-node cluster on this machine)
set -euo pipefail

with_slurm=0
for arg in "$@"; do
  case "$arg" in
    --slurm) with_slurm=1 ;;
    *) echo "install-deps: unknown option '$arg' (known: --slurm)" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libspdlog-dev libfmt-dev libnanoflann-dev libsqlite3-dev libmuparser-dev
  libcairo2-dev libpng-dev libgtest-dev libgmock-dev libbenchmark-dev
  coinor-libipopt-dev libtbb-dev
  python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  clang libclang-rt-14-dev
  chromium
)
# The browser tests (tests/browser) drive Debian's Chromium with node; a
# machine whose node came from elsewhere (with its own npm) keeps it.
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi
if [ "$with_slurm" -eq 1 ]; then
  packages+=(slurm-wlm munge)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
else
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The browser tests' npm packages (puppeteer-core, which downloads no
# browser), exactly as pinned in tests/browser/package-lock.json.
browser_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/browser"
if [ ! -d "$browser_dir/node_modules/puppeteer-core" ] ||
   [ "$browser_dir/package-lock.json" -nt "$browser_dir/node_modules/.package-lock.json" ]; then
  echo "install-deps: npm ci in tests/browser"
  npm ci --prefix "$browser_dir" --no-audit --no-fund --loglevel=error
else
  echo "install-deps: tests/browser npm packages present"
fi
