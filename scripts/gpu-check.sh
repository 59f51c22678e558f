#!/usr/bin/env bash
# The check to run on a real GPU (docs/GPU.md, "On a real GPU"), in under 10 minutes: build (unless
# build/bin/flarelab is there and NO_BUILD=1), list the devices, run the GPU tests with synchronization validation,
# then `bench flare` (the three presets against a Monte Carlo reference) and `bench frame` (the whole frame, the
# sun moving) at 1280x720 and 3840x2160. Everything lands in OUT_DIR: one log a step, the bench CSVs, and
# summary.txt with the device, driver and each step's time and result. Any step's failure is recorded and the
# others still run; the exit code is the number of failed steps.
#   scripts/gpu-check.sh OUT_DIR        env: DEVICE (flarelab --device; default: the first discrete GPU)
#                                            NO_BUILD=1, SKIP_TESTS=1, TEST_TIMEOUT (s, default 420)
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${1:?usage: scripts/gpu-check.sh OUT_DIR}
mkdir -p "$OUT"
FL=build/bin/flarelab
DEV=()
[ -n "${DEVICE:-}" ] && DEV=(--device "$DEVICE")
failures=0
summary="$OUT/summary.txt"
: > "$summary"

step() { # step NAME COMMAND...: runs it, its output in OUT/NAME.log, its time and status in summary.txt
    local name=$1; shift
    local start=$(date +%s)
    "$@" > "$OUT/$name.log" 2>&1
    local rc=$?
    local line="$name: rc $rc, $(( $(date +%s) - start )) s"
    if [ $rc -ne 0 ]; then
        failures=$((failures + 1))
        line="$line (FAILED: tail of $OUT/$name.log below)"
    fi
    echo "$line" | tee -a "$summary"
    [ $rc -ne 0 ] && tail -15 "$OUT/$name.log" | tee -a "$summary"
    return 0
}

echo "gpu-check $(date -u +%Y-%m-%dT%H:%MZ) on $(hostname), commit $(git rev-parse --short HEAD)" | tee -a "$summary"
if [ "${NO_BUILD:-0}" != 1 ] || [ ! -x "$FL" ]; then
    step build scripts/build.sh
fi
step devices "$FL" devices
grep -E "^ *[0-9]+:|driver" "$OUT/devices.log" | tee -a "$summary"
if [ "${SKIP_TESTS:-0}" != 1 ]; then
    # The GPU tests on the device the automatic choice takes (a discrete GPU before lavapipe).
    step gpu-tests bash -c "cd build && FLARELAB_VALIDATE_CHECKS=sync ctest -L gpu -j\$(nproc) \
        --timeout ${TEST_TIMEOUT:-420} --output-on-failure"
fi
step bench-flare "$FL" bench flare "${DEV[@]}" --lens lenses/nikon-28-75mm.lens --sun-deg 10 --size 1280x720 \
    --out "$OUT/bench-flare" --methods preset-draft,preset-default,preset-quality --ref-rays 10000000 \
    --frames 12 --warmup 2 --compare-width 64 --no-plot
for size in 1280x720 3840x2160; do
    step "bench-frame-$size" "$FL" bench frame "${DEV[@]}" scenes/outdoor.gltf --lens lenses/nikon-28-75mm.lens \
        --sun-deg 10,0 --sun-step-deg 0.25 --sizes "$size" --frames 24 --warmup 2 --profile \
        --csv "$OUT/bench-frame-$size.csv"
done
echo "gpu-check: $failures failed step(s); logs and CSVs in $OUT" | tee -a "$summary"
exit $failures
