#!/usr/bin/env bash
# Sets up (installs missing Debian packages, builds) and runs HemiRad.
#   ./run.sh                      Cornell box -> out/cornell_box.vtu + out/cornell_box.png
#   ./run.sh SCENE -o OUT.vtu [--rays N] [--seed S] [--png PNG] ...   (./run.sh --help)
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/setup.sh"
export PYTHONPATH="$root/build/python${PYTHONPATH:+:$PYTHONPATH}"
# pvpython renders through X: give it a virtual display when there is none.
if [ -z "${DISPLAY:-}" ]; then
  exec xvfb-run -a -s "-screen 0 1280x1024x24" pvpython -m hemirad "$@"
fi
exec pvpython -m hemirad "$@"
