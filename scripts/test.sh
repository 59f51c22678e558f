#!/usr/bin/env bash
# Set up, build, and run every test (headless on lavapipe, Khronos validation on for all GPU tests, with its
# synchronization checks; the GPU tests at three subgroup sizes), then the hardening stage: the CPU-only tests
# under ASan + UBSan and the fuzz corpora replayed (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
# Every test with the validation layer's synchronization checks on (docs/GPU.md): lavapipe runs commands in
# order, a real GPU does not. The GPU-assisted subset (GpuAssisted.*) sets its own checks.
(cd build && FLARELAB_VALIDATE_CHECKS=sync ctest --output-on-failure -j"$(nproc)" --timeout 600)
# The GPU tests again at the subgroup sizes 4 and 16.
scripts/gpu-widths.sh 128 512
scripts/sanitize.sh
