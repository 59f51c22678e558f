#!/usr/bin/env bash
# Fuzzes one target for 1,000,000 executions or 10 minutes, whichever comes first (docs/HARDENING.md),
# niced; new inputs go to a scratch folder (not the corpus), findings to OUT/artifacts-TARGET/.
# usage: tests/fuzz/run_fuzz.sh TARGET OUT [extra libFuzzer flags]   (after building build-sanitize/)
set -euo pipefail
cd "$(dirname "$0")/../.."
target=$1 out=$2
shift 2
declare -A dicts=([lens_zemax]=zemax [lens_native]=lens [lens_csv]=lens [lens_pbrt]=lens [ies]=ies [json]=json
                  [capture_script]=json [gltf]=gltf [glb]=gltf)
flags=(-runs=1000000 -max_total_time=600 -rss_limit_mb=4096 -timeout=10 -print_final_stats=1
       -artifact_prefix="$out/artifacts-$target/")
[[ -n ${dicts[$target]:-} ]] && flags+=(-dict="tests/fuzz/${dicts[$target]}.dict")
mkdir -p "$out/scratch-$target" "$out/artifacts-$target"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
nice -n 19 "build-sanitize/bin/fuzz_$target" "${flags[@]}" "$@" "$out/scratch-$target" "tests/fuzz/corpus/$target" \
    > "$out/$target.log" 2>&1 || echo "fuzz $target: exit $? (see $out/$target.log)"
grep -E "^#[0-9]+ +(DONE|INITED)|Done [0-9]+ runs|stat::number_of_executed_units|ERROR|SUMMARY" "$out/$target.log" | tail -6
