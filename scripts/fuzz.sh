#!/usr/bin/env bash
# Builds the libFuzzer harness with clang (build-fuzz/, ASan + UBSan) and runs
# it on the seed corpus tests/fuzz/corpus for a while (default 60 s).
#   scripts/fuzz.sh [--seconds N | --runs N] [extra libFuzzer flags]
# --runs N with -seed=S is the same run on any machine (fuzz.short in ctest);
# --seconds explores with a fresh seed each time, to look for new findings.
# A finding stops the run and leaves crash-*/ or leak-* files in build-fuzz/:
# add the input to tests/fuzz/corpus as a regression_* file once it is fixed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
limit=-max_total_time=60
if [ "${1:-}" = "--seconds" ]; then limit=-max_total_time=$2; shift 2; fi
if [ "${1:-}" = "--runs" ]; then limit=-runs=$2; shift 2; fi
build="$root/build-fuzz"
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHEMIRAD_BUILD_PARAVIEW=OFF -DHEMIRAD_BUILD_TESTING=OFF -DHEMIRAD_FUZZ=ON >/dev/null
fi
cmake --build "$build" --target hemirad_fuzz_solve -j "$(nproc 2>/dev/null || echo 2)" >/dev/null
work=$(mktemp -d)
cp "$root"/tests/fuzz/corpus/* "$work"/ 2>/dev/null || true
cd "$build"
ASAN_OPTIONS=detect_leaks=1 "$build/bin/hemirad_fuzz_solve" "$work" "$limit" \
  -max_len=512 -timeout=10 -print_final_stats=1 "$@"
rm -rf "$work"
