#!/usr/bin/env bash
# Set up, build, and run every test (headless on lavapipe, Khronos validation on for all GPU tests), then
# the hardening stage: the CPU-only tests under ASan + UBSan and the fuzz corpora replayed (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 600)
scripts/sanitize.sh
