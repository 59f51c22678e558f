#!/usr/bin/env bash
# The main job: set up, build, capture the demo frame headless into demo/, and open the viewer when a
# display is present.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
# The demo script: the outdoor scene, the sun crossing the frame, the Nikon 28-75mm (scripts/captures/demo.json).
build/bin/flarelab capture scripts/captures/demo.json --out demo
echo "demo: frames, EXR layers and contact_sheet.png are in $(pwd)/demo"
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
    build/bin/flarelab view scenes/outdoor.gltf --lens lenses/nikon-28-75mm.lens
fi
