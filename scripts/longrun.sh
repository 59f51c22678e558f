#!/usr/bin/env bash
# Long runs (docs/HARDENING.md, "Long runs"): resident memory over many frames, and Vulkan objects left at exit.
#   capture  the demo script (scripts/captures/demo.json) at 320 x 180 for CAPTURE_FRAMES frames (1,000), the
#            flare on, the sun sweeping over the whole run; VmRSS read each time another 100 frames are on disk
#   view     the viewer under Xvfb for VIEW_FRAMES frames (2,000) of the outdoor scene, one key a frame cycling
#            the debug views, ghosts, overlay, tone mapper, cross-section, exposure, sun, aperture and the lens
#            (every 100 frames L, the next lens, then Shift+L, back: each lens's renderer made and destroyed ten
#            times, and the memory of two lenses compared, where walking all of them would measure the largest
#            lens's buffers as growth); P every 100 frames writes a screenshot, at which VmRSS is read, in a
#            rest (Wait) of two frames before and one after
#   objects  both again, shorter (TRACK_FRAMES), with the Khronos validation layer: its object tracker
#            reports every Vulkan object not destroyed at vkDestroyDevice / vkDestroyInstance; the layer logs
#            to a file too (vk_layer_settings.txt), so that reports after the program's messenger is gone count
# Memory runs are without validation (the layer's own bookkeeping would be measured), and with glibc's malloc
# returning freed memory at once (MALLOC_TRIM_THRESHOLD_=0, two arenas): otherwise the heap top and the
# per-thread arenas of llvmpipe's workers keep what was freed, and VmRSS swung by 10-25 MiB between samples of
# the same keys' state with no trend (2026-12-18: 321 to 348 MiB over 2,000 frames, the highest at frame 1,300). Prints one table per
# run (frame, VmRSS MiB) and the growth after frame 100; exit 1 when a bound is missed (5 MiB, no object left).
# usage: scripts/longrun.sh [OUT]     (after scripts/build.sh; niced; CAPTURE_FRAMES=, VIEW_FRAMES=,
#        TRACK_FRAMES=, PARTS="capture view objects" to choose)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
exe=$repo/build/bin/flarelab
out=${1:-$(mktemp -d /tmp/flarelab-longrun.XXXXXX)}
capture_frames=${CAPTURE_FRAMES:-1000}
view_frames=${VIEW_FRAMES:-2000}
track_frames=${TRACK_FRAMES:-200}
parts=${PARTS:-capture view objects}
bound_kib=$((5 * 1024))
mkdir -p "$out"
failed=0

rss_kib() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }

# report NAME FILE [PERIOD]: FILE holds "frame rss_kib" lines; growth after the first 100 frames against the
# bound. With PERIOD (frames after which the keys' state repeats) the growth is the largest, over the samples of
# one state, of its last sample less its first after frame 100: what a state uses is not counted as growth.
report() {
    local name=$1 file=$2 period=${3:-}
    echo "$name: frame, VmRSS (MiB)"
    awk '{printf "  %6d  %8.1f\n", $1, $2 / 1024}' "$file"
    local first last max
    first=$(awk '$1 >= 100 {print $2; exit}' "$file")
    last=$(tail -1 "$file" | awk '{print $2}')
    max=$(awk '$1 >= 100 && $2 > m {m = $2} END {print m + 0}' "$file")
    if [[ -z $first ]]; then
        echo "$name: fewer than 100 frames sampled"
        failed=1
        return
    fi
    local growth=$((max - first))
    if [[ -n $period ]]; then
        growth=$(awk -v p="$period" '$1 >= 100 { s = $1 % p; if (!(s in f)) f[s] = $2; l[s] = $2 }
                 END { g = -1e18; for (s in f) if (l[s] - f[s] > g) g = l[s] - f[s]; print g }' "$file")
        echo "$name: the keys' state repeats every $period frames; the highest less the first sample overall:" \
             "$(( (max - first) )) KiB"
    fi
    echo "$name: after frame 100: $((first / 1024)) MiB; last $((last / 1024)) MiB; highest $((max / 1024)) MiB;" \
         "growth $growth KiB (bound $bound_kib KiB)"
    (( growth <= bound_kib )) || { echo "$name: GROWTH BEYOND THE BOUND"; failed=1; }
}

demo_script() { # demo_script FRAMES PATH: the demo at 320 x 180, FRAMES frames, the sun's sweep spread over them
    python3 - "$1" "$2" "$repo" <<'EOF'
import json, sys
frames, path, repo = int(sys.argv[1]), sys.argv[2], sys.argv[3]
s = json.load(open(repo + "/scripts/captures/demo.json"))
s["scene"] = repo + "/scenes/outdoor.gltf"
s["lens"] = repo + "/lenses/nikon-28-75mm.lens"
# One frame more than is rendered (--frames 0-(FRAMES-1)): the capture then ends without its contact sheet,
# which reads every frame back at the end and would be read as growth by the last sample (2026-12-18: 273.0
# MiB at frame 900, 277.3 at 1,000 with the sheet).
s["width"], s["height"], s["frames"] = 320, 180, frames + 1
s["fps"] = frames / 2.0  # the keys span 2 s: the sun moves every frame, so every frame is traced anew
s["shots"] = [{"from": 0, "to": frames - 1, "view": "beauty", "overlay": True}]
json.dump(s, open(path, "w"), indent=1)
EOF
}

view_keys() { # view_keys FRAMES: one key a frame
    python3 - "$1" <<'EOF'
import sys
# B clears the ghost browser's selection once a cycle, so the keys' state repeats (every 120 frames, the lens
# every 200) and samples 100 frames apart compare like with like: without it the selection walked one ghost a
# cycle, and a ghost first isolated after frame 1,400 raised the high-water mark by 25 MiB (flat after).
cycle = ["V", "N", "O", "T", "Right", "C", "Plus", "V", "N", "Shift+N", "B", "Minus", "Left", "C", "K", "H", "H",
         "V", "Period", "Comma"]
keys = []
for i in range(int(sys.argv[1])):
    # Rest around each screenshot (Wait: no key, half a second): two frames before it, in place of the H, H
    # pair, so the progressive flare has settled on the chosen quality whatever the frame rate, and one after
    # it, in place of Comma (its Period is the screenshot's slot), so the sample, read within 0.2 s of the
    # screenshot, falls in a frame that allocates nothing. Between keys VmRSS swings by up to 250 MiB (an
    # aperture change, K, or a lens change builds the flare anew: its two renderers, the starburst's spectrum
    # and FFT plan; the old ones are freed), so a sample read while the next keys ran measured which of those
    # was alive (2026-12-18: samples of one state 274 to 303 MiB).
    if i % 100 in (95, 96, 99): keys.append("Wait")
    elif i % 100 == 98: keys.append("P")     # screenshot: the sample point (frame i + 1 = 100, 200, ...)
    elif i % 100 == 49: keys.append("L" if i % 200 == 49 else "Shift+L")  # the next lens of lenses/, then back
    else: keys.append(cycle[i % len(cycle)])
print(",".join(keys))
EOF
}

run_capture() { # run_capture FRAMES DIR [ENV...]: prints the samples file
    local frames=$1 dir=$2
    shift 2
    mkdir -p "$dir/frames"
    demo_script "$frames" "$dir/demo320.json"
    env "$@" nice -n 19 "$exe" capture "$dir/demo320.json" --out "$dir/frames" --frames "0-$((frames - 1))" \
        > "$dir/capture.log" 2>&1 &
    local pid=$! next=100 rss=0
    : > "$dir/rss.txt"
    while kill -0 "$pid" 2>/dev/null; do
        rss=$(rss_kib "$pid")
        local n
        n=$(find "$dir/frames" -maxdepth 1 -name 'demo_*.png' | wc -l)
        if (( n >= next )); then
            echo "$n $rss" >> "$dir/rss.txt"
            next=$((next + 100))
        fi
        sleep 0.2
    done
    wait "$pid" || { echo "capture failed: see $dir/capture.log"; tail -5 "$dir/capture.log"; failed=1; }
}

run_view() { # run_view FRAMES DIR [ENV...]
    local frames=$1 dir=$2
    shift 2
    mkdir -p "$dir"
    local keys
    keys=$(view_keys "$frames")
    (cd "$dir" && env "$@" nice -n 19 xvfb-run -a -s "-screen 0 640x480x24" sh -c 'echo $$ > view.pid; exec "$0" "$@"' \
        "$exe" view "$repo/scenes/outdoor.gltf" --lens "$repo/lenses/nikon-28-75mm.lens" --sun-deg 6,3 \
        --frames "$frames" --width 320 --height 180 --no-vsync --keys "$keys" > view.log 2>&1) &
    local job=$! pid="" seen=0
    for _ in $(seq 100); do [[ -s $dir/view.pid ]] && break; sleep 0.1; done
    pid=$(cat "$dir/view.pid")
    : > "$dir/rss.txt"
    while kill -0 "$job" 2>/dev/null; do
        local rss n
        rss=$(rss_kib "$pid")
        n=$(grep -c "wrote flarelab-screenshot" "$dir/view.log" || true)
        (( rss > 0 )) || break # the viewer has quit (its last screenshot comes right before)
        if (( n > seen )); then
            echo "$((n * 100)) $rss" >> "$dir/rss.txt"
            seen=$n
        fi
        sleep 0.2
    done
    wait "$job" || { echo "viewer failed: see $dir/view.log"; tail -5 "$dir/view.log"; failed=1; }
}

# The validation layer's own log (its object tracker's reports at vkDestroyDevice and vkDestroyInstance).
layer_settings() {
    cat > "$1/vk_layer_settings.txt" <<EOF
khronos_validation.debug_action = VK_DBG_LAYER_ACTION_LOG_MSG
khronos_validation.log_filename = $1/layer.log
khronos_validation.report_flags = error,warn
EOF
}

start=$(date +%s)
malloc_env=(MALLOC_TRIM_THRESHOLD_=0 MALLOC_ARENA_MAX=2)
if [[ $parts == *capture* ]]; then
    run_capture "$capture_frames" "$out/capture" "${malloc_env[@]}"
    report "capture ($capture_frames frames, 320x180, flare on)" "$out/capture/rss.txt"
    grep -h "captured" "$out/capture/capture.log" || true
fi
if [[ $parts == *view* ]]; then
    run_view "$view_frames" "$out/view" "${malloc_env[@]}"
    # The keys repeat every 120 frames (six cycles of 20: tone mapper, views, K) and the lens every 200.
    report "viewer ($view_frames frames under Xvfb, keys cycling)" "$out/view/rss.txt" 600
fi
if [[ $parts == *objects* ]]; then
    for kind in capture view; do
        dir=$out/objects-$kind
        mkdir -p "$dir"
        layer_settings "$dir"
        env=(FLARELAB_VALIDATE=1 VK_LAYER_SETTINGS_PATH="$dir/vk_layer_settings.txt")
        if [[ $kind == capture ]]; then run_capture "$track_frames" "$dir" "${env[@]}"; log=$dir/capture.log
        else run_view "$track_frames" "$dir" "${env[@]}"; log=$dir/view.log; fi
        left=$(cat "$log" "$dir/layer.log" 2>/dev/null | grep -ci "has not been destroyed\|not destroyed" || true)
        messages=$(cat "$log" "$dir/layer.log" 2>/dev/null | grep -ci "validation\|VUID" || true)
        echo "objects ($kind, $track_frames frames, validation on): $left object(s) left at exit, $messages" \
             "validation line(s) (program log and layer log)"
        (( left == 0 && messages == 0 )) || failed=1
    done
fi
echo "longrun: done in $(( $(date +%s) - start )) s, results in $out"
exit $failed
