#!/usr/bin/env bash
# Splits one capture script across a Slurm array job: array task I of N renders part I/N of the frames
# (`flarelab capture --part I/N`: contiguous ranges, sizes at most one frame apart) into one shared folder.
# Frames are written to a temporary name and renamed, and --resume skips frames already there, so a task that
# is cancelled and submitted again redoes only what it had not finished. How to run it on a cluster with GPU
# and CPU partitions: scripts/README.md.
#
#   sbatch --array=0-3 scripts/slurm_capture.sh scripts/captures/demo.json out/demo        # every frame
#   sbatch --array=0-3 scripts/slurm_capture.sh scripts/captures/demo.json out/demo 0-5    # frames 0-5 only
#   sbatch --array=2 scripts/slurm_capture.sh --tasks 4 scripts/captures/demo.json out/demo  # task 2 of 4 again
#   sbatch --dependency=afterok:JOBID scripts/slurm_capture.sh --assemble scripts/captures/demo.json out/demo
#
# The last form makes the contact sheet and OUT/SCRIPTNAME.mp4 (ffmpeg, H.264) once every frame is there.
# The program is FLARELAB if set, else build/bin/flarelab in the folder the job was submitted from
# (SLURM_SUBMIT_DIR) or the nearest folder above it that has one; relative SCRIPT and OUT paths are taken from
# there too, whatever the job's working folder. The Vulkan device: a GPU when the job was given one
# (--gres=gpu:1), else lavapipe on the CPUs (LP_NUM_THREADS = the task's CPUs); FLARELAB_DEVICE (an index or
# part of a name, see `flarelab devices`) overrides the choice. The log says which it took.
#
#SBATCH --job-name=flarelab-capture
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
set -euo pipefail

say() { echo "slurm_capture: $*"; }
die() {
    echo "slurm_capture: $*" >&2
    exit 1
}

tasks= assemble=0
while (($#)); do
    case $1 in
    --tasks) tasks=${2:?--tasks needs a number}; shift 2 ;;
    --assemble) assemble=1; shift ;;
    *) break ;;
    esac
done
(($# >= 2 && $# <= 3)) || die "usage: sbatch --array=0-N scripts/slurm_capture.sh [--tasks N | --assemble] SCRIPT.json OUT [A-B]"

# Paths as the submitter wrote them: relative to the folder sbatch was run in.
origin=${SLURM_SUBMIT_DIR:-$PWD}
absolute() { if [[ $1 == /* ]]; then echo "$1"; else echo "$origin/$1"; fi; }
script=$(absolute "$1")
out=$(absolute "$2")
frames=${3:-}

find_flarelab() {
    if [[ -n ${FLARELAB:-} ]]; then
        [[ -x $FLARELAB ]] || die "FLARELAB=$FLARELAB is not an executable"
        echo "$FLARELAB"
        return
    fi
    local dir=$origin
    while :; do
        [[ -x $dir/build/bin/flarelab ]] && { echo "$dir/build/bin/flarelab"; return; }
        [[ $dir == / || -z $dir ]] && break
        dir=$(dirname "$dir")
    done
    if [[ -z ${SLURM_JOB_ID:-} ]]; then # run by hand: the repository this script is in
        dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
        [[ -x $dir/build/bin/flarelab ]] && { echo "$dir/build/bin/flarelab"; return; }
    fi
    die "no build/bin/flarelab in $origin or a folder above it: submit from the repository (after" \
        "scripts/build.sh) or set FLARELAB=/path/to/flarelab"
}
flarelab=$(find_flarelab)

# plan KEY: one value of `flarelab capture --plan` (which also checks the script: a mistake fails here with
# its file:line, before any device is touched).
plan_text=
plan() { sed -n "s/^$1=//p" <<<"$plan_text"; }

given_gpu() { [[ -n ${SLURM_JOB_GPUS:-}${SLURM_STEP_GPUS:-} || ${SLURM_GPUS_ON_NODE:-0} != 0 ]]; }

# choose_device gpu|cpu: the first suitable Vulkan device of that kind (cpu: lavapipe), its index on stdout.
choose_device() {
    local want=$1 listing line
    if [[ -n ${FLARELAB_DEVICE:-} ]]; then
        say "device $FLARELAB_DEVICE (FLARELAB_DEVICE)" >&2
        echo "$FLARELAB_DEVICE"
        return
    fi
    listing=$("$flarelab" devices) || die "flarelab devices failed"
    while IFS= read -r line; do
        [[ $line =~ ^([0-9]+):\ .*\[(discrete|integrated|virtual|cpu)\] ]] || continue
        [[ $line == *"(unsuitable"* ]] && continue
        if [[ $want == cpu && ${BASH_REMATCH[2]} == cpu ]] || [[ $want == gpu && ${BASH_REMATCH[2]} != cpu ]]; then
            say "device ${line}" >&2
            echo "${BASH_REMATCH[1]}"
            return
        fi
    done <<<"$listing"
    if [[ $want == gpu ]]; then
        die "Slurm gave this job a GPU (${SLURM_JOB_GPUS:-${SLURM_STEP_GPUS:-$SLURM_GPUS_ON_NODE}}) but Vulkan sees" \
            "no GPU here, only: $listing -- install the GPU's Vulkan driver on $(hostname -s), or set FLARELAB_DEVICE"
    fi
    die "no Vulkan CPU device on $(hostname -s) (Debian: install mesa-vulkan-drivers for lavapipe); devices: $listing"
}

if ((assemble)); then
    plan_text=$("$flarelab" capture "$script" --out "$out" --plan)
    [[ $(plan png) == 1 ]] || die "$script writes no PNG frames: nothing to assemble"
    command -v ffmpeg >/dev/null || die "ffmpeg not found on $(hostname -s) (Debian: apt-get install ffmpeg)"
    name=$(plan name) fps=$(plan fps) count=$(plan frames)
    missing=()
    for ((i = 0; i < count; i++)); do
        # shellcheck disable=SC2059
        frame=$(printf "$name" "$i").png
        [[ -f $out/$frame ]] || missing+=("$frame")
    done
    ((${#missing[@]} == 0)) || die "${#missing[@]} of $count frames missing in $out (${missing[*]:0:4} ...): did a task fail?"
    export LP_NUM_THREADS=${LP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}
    device=$(choose_device cpu) # nothing is rendered: the CPUs will do
    # --resume renders nothing here (every frame is there) and writes the contact sheet.
    "$flarelab" capture "$script" --out "$out" --resume --device "$device"
    movie=$out/$(basename "$script" .json).mp4
    temp=$out/.$(basename "$movie" .mp4).tmp$$.mp4
    # Even sizes for yuv420p; written under a temporary name and renamed, like the frames.
    ffmpeg -nostdin -y -loglevel error -framerate "$fps" -start_number 0 -i "$out/$name.png" \
        -vf "pad=ceil(iw/2)*2:ceil(ih/2)*2" -c:v libx264 -pix_fmt yuv420p "$temp" || {
        rm -f "$temp"
        die "ffmpeg failed on $out/$name.png"
    }
    mv -f "$temp" "$movie"
    say "wrote $movie ($count frames at $fps fps)"
    exit 0
fi

tasks=${tasks:-${SLURM_ARRAY_TASK_COUNT:-1}}
task=${SLURM_ARRAY_TASK_ID:-0}
[[ $tasks =~ ^[1-9][0-9]*$ ]] || die "--tasks $tasks: expected a whole number of tasks"
((task < tasks)) || die "array task $task of $tasks tasks: submit --array=0-$((tasks - 1)), or give --tasks N" \
    "when submitting some tasks again"
plan_text=$("$flarelab" capture "$script" --out "$out" ${frames:+--frames "$frames"} --part "$task/$tasks" --plan)
if given_gpu; then
    device=$(choose_device gpu)
else
    # lavapipe starts a thread per core of the node unless told: keep to the CPUs Slurm gave the task.
    export LP_NUM_THREADS=${LP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-$(nproc)}}
    device=$(choose_device cpu)
fi
say "task $task of $tasks on $(hostname -s): frames $(plan first)-$(plan last) ($(plan count) of $(plan frames))" \
    "of $script into $out with $flarelab"
exec "$flarelab" capture "$script" --out "$out" ${frames:+--frames "$frames"} --part "$task/$tasks" --resume \
    --device "$device"
