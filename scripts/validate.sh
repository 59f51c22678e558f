#!/usr/bin/env bash
# The validation suite (docs/VALIDATION.md): for each validation scene, each light alone and all lights
# together, render with flarelab and with Blender Cycles, compare the direct passes, and fail where the
# mean relative error is above 2% or the 95th percentile above 5% (IES lights included: the profile is
# exported to Cycles' IES Texture node). Also renders the point and spot lights with the clamped falloff,
# which must NOT match (the clamped falloff's error), and reports the beauty of all lights together against
# Cycles' full render (direct + indirect: "what the scene is missing") without judging it.
# The ambient (image-based) term is compared with Cycles under a constant white world (AMBIENT_SCENES,
# AMBIENT_NITS) and reported without judging: flarelab's split-sum ambient has approximations Cycles' node
# graph cannot mirror (docs/VALIDATION.md).
#   scripts/validate.sh [OUT_DIR]    env: WIDTH HEIGHT SAMPLES SCENES AMBIENT_SCENES AMBIENT_NITS FLARELAB
# Writes OUT_DIR/report.md (the table in docs/VALIDATION.md) and side-by-side PNGs.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-build/validation}
WIDTH=${WIDTH:-320}
HEIGHT=${HEIGHT:-180}
SAMPLES=${SAMPLES:-32}
SCENES=${SCENES:-"scenes/validation.gltf scenes/light_room.gltf tests/validation/data/ies_plane.gltf"}
FL=${FLARELAB:-build/bin/flarelab}
AMBIENT_SCENES=${AMBIENT_SCENES:-"validation ies_plane"}
AMBIENT_NITS=${AMBIENT_NITS:-500}
MEAN=0.02
P95=0.05
mkdir -p "$OUT"
REPORT="$OUT/report.md"
failures=0
echo "| scene | pass | mean | p95 | max | bias | result |" > "$REPORT"
echo "|---|---|---|---|---|---|---|" >> "$REPORT"

# compare_row NAME PASS OURS CYCLES EXPECT(match|mismatch|report)
compare_row() {
    local name=$1 pass=$2 ours=$3 ref=$4 expect=$5
    local text status result
    local layer=(--layer "$pass")
    [ "$pass" = beauty ] && layer=()
    text=$("$FL" compare "$ours" "$ref" "${layer[@]}" --threshold $MEAN --threshold-p95 $P95 \
        --side-by-side "$OUT/${name}_${pass}.png" --display-gain 4)
    status=$?
    local stats
    stats=$(echo "$text" | sed -n 's/relative error: mean \([^ ]*\)  p95 \([^ ]*\)  max \([^ ]*\)  bias \([^ ]*\).*/\1 | \2 | \3 | \4/p')
    case "$expect:$status" in
        match:0) result="pass" ;;
        match:*) result="FAIL"; failures=$((failures + 1)) ;;
        mismatch:0) result="FAIL (should differ)"; failures=$((failures + 1)) ;;
        mismatch:*) result="differs, as expected" ;;
        report:*) result="reported (indirect light: what the scene is missing)" ;;
        ambient:*) result="reported (ambient: split-sum and Fresnel approximations)" ;;
    esac
    echo "| $name | $pass | $stats | $result |" | tee -a "$REPORT"
}

# A constant environment map (value 1 everywhere) for flarelab's --environment: Radiance RGBE, flat
# scanlines, (128, 128, 128, 129) = 1.0.
python3 - "$OUT/constant.hdr" <<'PY'
import sys
w, h = 64, 32
with open(sys.argv[1], "wb") as f:
    f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (h, w))
    f.write(bytes([128, 128, 128, 129]) * (w * h))
PY
start_all=$(date +%s)
for scene in $SCENES; do
    start_scene=$(date +%s)
    stem=$(basename "$scene" .gltf)
    python3 scripts/cycles/split_lights.py "$scene" "$OUT" > "$OUT/$stem.variants"
    # All lights together, unless the scene has one light (then that variant is the whole scene).
    [ "$(wc -l < "$OUT/$stem.variants")" -gt 1 ] && echo "$scene all" >> "$OUT/$stem.variants"
    while read -r v kind; do
        name=$(basename "$v" .gltf)
        [ "$kind" = all ] && name="${stem}_all"
        if ! "$FL" reference cycles "$v" --out "$OUT/$name.cycles.exr" --width "$WIDTH" --height "$HEIGHT" \
            --samples "$SAMPLES" --shadows none > "$OUT/$name.cycles.log" 2>&1; then
            echo "cycles failed: $v"; tail -20 "$OUT/$name.cycles.log"; failures=$((failures + 1)); continue
        fi
        if ! "$FL" render "$v" --out "$OUT/$name.flarelab.exr" --layers --width "$WIDTH" --height "$HEIGHT" \
            --ambient off --no-shadows --multiscatter off > "$OUT/$name.render.log" 2>&1; then
            echo "render failed: $v"; tail -20 "$OUT/$name.render.log"; failures=$((failures + 1)); continue
        fi
        for pass in direct_diffuse direct_specular; do
            compare_row "$name" "$pass" "$OUT/$name.flarelab.exr" "$OUT/$name.cycles.exr" match
        done
        if [ "$kind" = all ] || [ "$(wc -l < "$OUT/$stem.variants")" -eq 1 ]; then
            compare_row "$name" beauty "$OUT/$name.flarelab.exr" "$OUT/$name.cycles.exr" report
        fi
        if [ "$kind" = point ] || [ "$kind" = spot ]; then
            "$FL" render "$v" --out "$OUT/$name.clamped.exr" --layers --width "$WIDTH" --height "$HEIGHT" \
                --ambient off --no-shadows --multiscatter off --falloff clamped > /dev/null 2>&1
            compare_row "${name}_clamped" direct_diffuse "$OUT/$name.clamped.exr" "$OUT/$name.cycles.exr" mismatch
        fi
    done < "$OUT/$stem.variants"
    # The ambient term, on the first variant (its light does not enter the ambient layers).
    if [[ " $AMBIENT_SCENES " == *" $stem "* ]]; then
        read -r v kind < "$OUT/$stem.variants"
        name="${stem}_ambient"
        if "$FL" reference cycles "$v" --out "$OUT/$name.cycles.exr" --width "$WIDTH" --height "$HEIGHT" \
                --samples "$SAMPLES" --shadows none --environment-nits "$AMBIENT_NITS" > "$OUT/$name.cycles.log" 2>&1 &&
            "$FL" render "$v" --out "$OUT/$name.flarelab.exr" --layers --width "$WIDTH" --height "$HEIGHT" \
                --ambient on --environment "$OUT/constant.hdr" --environment-nits "$AMBIENT_NITS" --no-shadows \
                --multiscatter off > "$OUT/$name.render.log" 2>&1; then
            compare_row "$name" ambient "$OUT/$name.flarelab.exr" "$OUT/$name.cycles.exr" ambient
        else
            echo "ambient renders failed: $v"; tail -20 "$OUT/$name.cycles.log" "$OUT/$name.render.log"
            failures=$((failures + 1))
        fi
    fi
    echo "$stem: $(( $(date +%s) - start_scene )) s" | tee -a "$OUT/times.txt"
done
echo "total: $(( $(date +%s) - start_all )) s (${WIDTH}x${HEIGHT}, $SAMPLES samples)" | tee -a "$OUT/times.txt"
echo "report: $REPORT"
if [ $failures -gt 0 ]; then
    echo "validate: $failures failure(s)"
    exit 1
fi
echo "validate: all direct passes within mean $MEAN, p95 $P95"
