#!/usr/bin/env bash
# Benchmarks: engine overhead against raw Embree and a VTK-only ray caster,
# run time against error for every strategy on every scene, scaling with the
# mesh, threads and MPI ranks, the matrix method, micro-kernels, the geometry
# checks' cost; then bench/RESULTS.md from the files they wrote.
#   bench/run.sh                full run (about an hour on 2 cores with the committed
#                               reference solutions; 40 minutes more without):
#                               bench/results/ and bench/RESULTS.md
#   bench/run.sh --quick [DIR]  a few minutes: build/bench-quick/ (what ctest runs, label bench)
#   bench/run.sh --report       RESULTS.md again from bench/results/, measuring nothing
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
quick=""
measure=1
out="$root/bench/results"
results="$root/bench/RESULTS.md"
if [ "${1:-}" = "--quick" ]; then
  quick="--quick"
  out="${2:-$root/build/bench-quick}"
  results="$out/RESULTS.md"
elif [ "${1:-}" = "--report" ]; then
  measure=0
fi
mkdir -p "$out"
export PYTHONPATH="$root/build/python${PYTHONPATH:+:$PYTHONPATH}" HEMIRAD_BUILD="$root/build"
bin="$HEMIRAD_BUILD/bin"
if [ "$measure" = 1 ]; then
  if [ -n "$quick" ]; then
    "$bin/hemirad_bench_engine_overhead" 400000 1 > "$out/engine_overhead.csv"
    "$bin/hemirad_bench_geometry_checks" 20000 1 > "$out/geometry_checks.csv"
  else
    "$bin/hemirad_bench_engine_overhead" 4000000 3 > "$out/engine_overhead.csv"
    # The geometry checks' share of a solve (under a minute; its section: sections_extra.py).
    "$bin/hemirad_bench_geometry_checks" 1e5,1e6 3 > "$out/geometry_checks.csv"
  fi
  pvpython "$root/bench/strategies.py" $quick --out "$out"
  pvpython "$root/bench/paired.py" $quick --out "$out"
  pvpython "$root/bench/calibration.py" $quick --out "$out"
  pvpython "$root/bench/scaling.py" $quick --out "$out"
  pvpython "$root/bench/ranks.py" $quick --out "$out"
  pvpython "$root/bench/viewfactor_strategies.py" $quick --out "$out"
  if [ -z "$quick" ]; then
    for scene in open_scene room_opening; do
      pvpython "$root/bench/error_profile.py" "$scene" --cache "$out/cache" --out "$out/error_profile_$scene.md"
    done
  fi
  # The VTK-only baseline and the micro-kernels (sections by bench/sections_extra.py,
  # as the geometry checks' above).
  if [ -x "$bin/hemirad_bench_vtk_baseline" ]; then
    if [ -n "$quick" ]; then
      "$bin/hemirad_bench_vtk_baseline" 50000 1 "$root/data/cornell_box_r4.vtp" > "$out/vtk_baseline.csv"
    else
      "$bin/hemirad_bench_vtk_baseline" 400000 1 "$root/data/cornell_box_r4.vtp" > "$out/vtk_baseline.csv"
    fi
  fi
  if [ -x "$bin/hemirad_bench_micro_kernels" ]; then
    if [ -n "$quick" ]; then mintime=0.02; else mintime=0.5; fi
    "$bin/hemirad_bench_micro_kernels" --benchmark_min_time=$mintime \
      --benchmark_out="$out/micro_kernels.json" --benchmark_out_format=json > /dev/null
  fi
else
  # Tables and plots again from the CSV files of the last run.
  pvpython "$root/bench/strategies.py" --report-only --out "$out"
fi
stamp=$(date -u +%Y-%m-%d)
if [ "$measure" = 0 ] && [ -f "$out/.measured" ]; then stamp=$(cat "$out/.measured"); fi
if [ "$measure" = 1 ]; then date -u +%Y-%m-%d > "$out/.measured"; fi

{
  echo "# HemiRad benchmark results"
  echo
  echo "Measured by \`bench/run.sh $quick\` on $stamp ($(nproc) cores,"
  echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(uname -sr))."
  echo "Every comparison is a ratio measured within this one run; the machine is shared."
  echo
  echo "## Engine overhead against raw Embree"
  echo
  echo "Transport rays per second of the whole solver (Uniform, default settings) against a"
  echo "bare rtcIntersect1 loop over the same triangles (\`hemirad_bench_engine_overhead\`),"
  echo "with Embree's own choice of kernels and held to AVX2 as the engine is (cap: the first"
  echo "over the second; the same bits on every CPU with AVX2, see core/src/scene.cpp)."
  echo
  echo "| scene | triangles | threads | rays | raw Mrays/s | raw AVX2 Mrays/s | engine Mrays/s | raw / engine | cap: raw / raw AVX2 |"
  echo "|---|---|---|---|---|---|---|---|---|"
  tail -n +2 "$out/engine_overhead.csv" | sed 's/,/ | /g; s/^/| /; s/$/ |/'
  echo
  echo "## Run time against error, every strategy"
  echo
  echo "Area-weighted relative RMSE of the radiosity (mean of RGB) against the reference"
  echo "solver (\`hemirad_reference\`: form factors from stratified rays with reciprocity, then"
  echo "Gauss-Seidel to 1e-12; its own error comes from two independent halves). MaxLevel 3,"
  echo "UniformFraction 0.2, ConvergenceThreshold 1e-5. Plots: \`rmse_vs_time_<scene>.png\`."
  echo
  cat "$out/strategies.md"
  echo
  echo "## Strategy against Uniform, paired at equal rays"
  echo
  echo "The time-to-error ratios read off the curves above are too noisy to judge 10%."
  echo "\`pvpython bench/paired.py\` measures them directly: Uniform and the strategy back to"
  echo "back at the same rays and seed, many seeds; both are unbiased, so their MSE falls as"
  echo "1/rays and the time to any equal error is (time ratio) x (MSE ratio)."
  echo
  cat "$out/paired.md"
  echo
  # Issue 13's measurements (bench/paired.py --plan variance, bench/renderpark.py:
  # the commands are in the file), too long for every run.
  if [ -z "$quick" ]; then cat "$root/bench/variance_reduction.md"; echo; fi
  echo "## Error bars and TargetError (issue 17)"
  echo
  echo "Rerun: \`pvpython bench/calibration.py\` (with \`PYTHONPATH=build/python\`)."
  echo
  if [ -f "$out/calibration.md" ]; then cat "$out/calibration.md"; else echo "(not measured in this run)"; fi
  echo
  echo "## Scaling with the mesh and the threads; the matrix method as a peer"
  echo
  echo "Plot: \`scaling.png\`. Rerun: \`pvpython bench/scaling.py\` (with \`PYTHONPATH=build/python\`)."
  echo
  cat "$out/scaling.md"
  echo
  echo "## MPI ranks"
  echo
  cat "$out/ranks.md"
  echo
  echo "## View factors (issue 16)"
  echo
  echo "### Strategies and estimators"
  echo
  if [ -f "$out/viewfactor_strategies.md" ]; then tail -n +3 "$out/viewfactor_strategies.md"; else echo "(not measured in this run)"; fi
  # The peer needs Debian's openfoam (not in the set-up's packages): its
  # command is in the file, run on its own.
  if [ -z "$quick" ] && [ -f "$root/bench/results/viewfactors_peer.md" ]; then
    echo
    echo "### Against OpenFOAM's viewFactorsGen"
    echo
    tail -n +3 "$root/bench/results/viewfactors_peer.md" | sed 's/^## /#### /'
  fi
  echo
  echo "## Memory: the estimate against the measured peak (issue 15)"
  echo
  # Measured on its own (one process per row, a few minutes): its command is in the file.
  if [ -f "$root/bench/results/memory.md" ]; then cat "$root/bench/results/memory.md"; else echo "(not measured)"; fi
  if [ -z "$quick" ]; then
    echo
    echo "## Where the error is"
    echo
    echo "\`pvpython bench/error_profile.py SCENE\`: which patches carry the squared error."
    for scene in open_scene room_opening; do echo; cat "$out/error_profile_$scene.md"; done
  fi
} > "$results"

python3 "$root/bench/sections_extra.py" "$out" >> "$results"
python3 "$root/bench/targets.py" "$out" >> "$results"
# What the figures mean (written from a full run; bench/analysis.md).
if [ -z "$quick" ]; then cat "$root/bench/analysis.md" >> "$results"; fi
echo "wrote $results"
