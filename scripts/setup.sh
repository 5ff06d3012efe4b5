#!/usr/bin/env bash
# Installs the Debian packages HemiRad needs (only those missing), then
# configures and builds into build/ (Release, every core). Idempotent: a
# second run checks and rebuilds incrementally in seconds.
#   scripts/setup.sh [--build-dir DIR] [-- extra cmake arguments]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build"
if [ "${1:-}" = "--build-dir" ]; then build=$2; shift 2; fi
[ "${1:-}" = "--" ] && shift
extra=("$@")

log() { printf '[hemirad setup] %s\n' "$*" >&2; }

mapfile -t wanted < <(grep -v '^\s*#' "$root/deps/debian-packages.txt" | sed '/^\s*$/d')
installed=$(dpkg-query -W -f='${Package} ${db:Status-Status}\n' 2>/dev/null | awk '$2 == "installed" {print $1}')
missing=()
for pkg in "${wanted[@]}"; do
  grep -qxF "$pkg" <<<"$installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    log "missing Debian packages: ${missing[*]}"
    log "run as root (or: sudo apt-get install ${missing[*]})"
    exit 1
  fi
  log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
if [ ! -f "$build/build.ninja" ]; then
  log "configuring $build"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DPython3_EXECUTABLE=/usr/bin/python3 "${extra[@]}" >/dev/null
elif [ ${#extra[@]} -gt 0 ]; then
  cmake "$build" "${extra[@]}" >/dev/null
fi
log "building ($jobs jobs)"
cmake --build "$build" -j "$jobs" -- -k 0 | { grep -E 'error|warning: |FAILED' || true; }
test "${PIPESTATUS[0]}" -eq 0
