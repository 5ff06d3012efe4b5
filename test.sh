#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds) and runs every test
# through ctest. Exits non-zero on any failure.
#   ./test.sh [ctest arguments, e.g. -L core or -R furnace]
#   ./test.sh --sanitize [ctest arguments]   the engine and its tests under
#       AddressSanitizer + UndefinedBehaviorSanitizer (build-sanitize/, no VTK)
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  "$root/scripts/setup.sh" --build-dir "$root/build-sanitize" -- \
    -DHEMIRAD_SANITIZE=ON -DHEMIRAD_BUILD_PARAVIEW=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
  cd "$root/build-sanitize"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1
  exec ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@"
fi
"$root/scripts/setup.sh"
cd "$root/build"
exec ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@"
