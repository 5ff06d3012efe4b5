#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds) and runs every test
# through ctest. Exits non-zero on any failure.
#   ./test.sh [ctest arguments, e.g. -L core or -R furnace]
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/setup.sh"
cd "$root/build"
exec ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@"
