#!/usr/bin/env bash
# The main job: set up, build, capture the demo frame headless into demo/, and open the viewer when a
# display is present.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/bin/flarelab capture --out demo
echo "demo: frames are in $(pwd)/demo"
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
    build/bin/flarelab view
fi
