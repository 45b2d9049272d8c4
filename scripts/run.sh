#!/usr/bin/env bash
# Sets everything up (Debian packages, build) and starts the studio on its built-in demo
# sequence (generated once into ~/.cache/sloper4d-studio, then reused).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh sloper4d-studio
if [ -n "${DISPLAY:-}" ]; then
  exec build/bin/sloper4d-studio --demo "$@"
fi
echo "run: no DISPLAY is set; starting the studio on a virtual X display (xvfb-run)." >&2
echo "run: set DISPLAY to see the window, or take screenshots with 'xwd -root' on that display." >&2
exec xvfb-run -a -s "-screen 0 1600x1000x24" build/bin/sloper4d-studio --demo "$@"
