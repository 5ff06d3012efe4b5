#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds) and runs HemiRad.
#   ./run.sh                      Cornell box to 1% estimated error -> out/cornell_box.vtu + .png
#                                 (the same as ./run.sh --target-error 0.01 --rays 2e7)
#   ./run.sh SCENE -o OUT.vtu [--rays N] [--seed S] [--png PNG] ...   (./run.sh --help)
set -euo pipefail
# pvpython itself crashes (SIGSEGV, before HemiRad runs) on an empty argument
# (ParaView 5.11's command-line parser): refuse one here, in one line.
n=0
for arg in "$@"; do
  n=$((n + 1))
  if [ -z "$arg" ]; then
    echo "error: argument $n is empty: pvpython crashes on an empty argument (leave it out, or give it a value)" >&2
    exit 2
  fi
done
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/setup.sh"
export PYTHONPATH="$root/build/python${PYTHONPATH:+:$PYTHONPATH}"
# The demo asks for an accuracy, not a ray count: 1% (patches: median under 2%, 90th
# percentile under 4%), at most 2e7 rays.
if [ $# -eq 0 ]; then set -- --target-error 0.01 --rays 2e7; fi
# pvpython renders through X: give it a virtual display when there is none.
if [ -z "${DISPLAY:-}" ]; then
  exec xvfb-run -a -s "-screen 0 1280x1024x24" pvpython -m hemirad "$@"
fi
exec pvpython -m hemirad "$@"
