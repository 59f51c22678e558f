#!/usr/bin/env bash
# Set up, build, and run every test (headless on lavapipe, Khronos validation on for all GPU tests).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 600
