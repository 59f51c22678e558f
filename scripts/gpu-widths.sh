#!/usr/bin/env bash
# The GPU tests (ctest -L gpu) at llvmpipe's other two SIMD widths, so at the subgroup sizes 4 and 16 (the default
# build runs them at 8), with synchronization validation on (docs/GPU.md). At 128 bits llvmpipe is limited to
# AVX2's instructions: Mesa 22.3's vertex stage corrupts the heap at 128 bits with AVX-512 (tests/lavapipe/).
#   scripts/gpu-widths.sh [WIDTH ...]      (after scripts/build.sh; default: 128 512)
set -euo pipefail
cd "$(dirname "$0")/../build"
widths=("$@")
[ ${#widths[@]} -eq 0 ] && widths=(128 512)
for w in "${widths[@]}"; do
    case "$w" in 128|256|512) ;; *) echo "gpu-widths: width '$w' must be 128, 256 or 512" >&2; exit 2 ;; esac
    start=$(date +%s)
    caps=()
    [ "$w" = 128 ] && caps=(GALLIUM_OVERRIDE_CPU_CAPS=avx)
    echo "gpu-widths: ctest -L gpu at LP_NATIVE_VECTOR_WIDTH=$w ${caps[*]}"
    # Not again: the subgroup-size comparisons (they set each width themselves) and the GPU-assisted subset
    # (one width is its contract; it is the slowest part of the suite).
    env LP_NATIVE_VECTOR_WIDTH="$w" "${caps[@]}" FLARELAB_VALIDATE_CHECKS=sync \
        ctest -L gpu -E '^(SubgroupSize|GpuAssisted|FlareExactBuffers)\.' --output-on-failure -j"$(nproc)" --timeout 900
    echo "gpu-widths: $w bits done in $(( $(date +%s) - start )) s"
done
