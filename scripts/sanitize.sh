#!/usr/bin/env bash
# The hardening stage of CI (docs/HARDENING.md): the CPU-only unit tests (core, optics, scene, capture) built
# with AddressSanitizer + UndefinedBehaviorSanitizer, and every fuzz corpus (tests/fuzz/corpus) replayed by
# its libFuzzer target, in build-sanitize/ with clang. Any sanitizer report fails the run.
# usage: scripts/sanitize.sh        (after scripts/build.sh: the CLI cases of the unit tests run build/bin/flarelab)
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
CC=clang-14 CXX=clang++-14 cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLARELAB_FUZZ=ON \
    -DFLARELAB_CLI_EXE="$PWD/build/bin/flarelab"
targets=(flarelab_optics_tests flarelab_scene_tests flarelab_capture_tests)
for t in tests/fuzz/corpus/*/; do targets+=("fuzz_$(basename "$t")"); done
cmake --build build-sanitize -j"$(nproc)" --target "${targets[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd build-sanitize
ctest --output-on-failure -j"$(nproc)" --timeout 600
echo "sanitize: done in $(( $(date +%s) - start )) s"
