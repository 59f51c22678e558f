#!/usr/bin/env bash
# Split one capture across a Slurm array job: each task renders its own range of frames into the same folder.
# Frames are written to a temporary name and renamed, and --resume skips frames already there, so a task that
# is requeued redoes only what it had not finished.
#
#   sbatch --array=0-7 scripts/slurm_capture.sh scripts/captures/demo.json out/demo 24
#
#SBATCH --job-name=flarelab-capture
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
set -euo pipefail
script=$1 out=$2 frames=$3
tasks=${SLURM_ARRAY_TASK_COUNT:-1}
task=${SLURM_ARRAY_TASK_ID:-0}
per=$(( (frames + tasks - 1) / tasks ))
first=$(( task * per ))
last=$(( first + per - 1 ))
(( last >= frames )) && last=$(( frames - 1 ))
(( first > last )) && exit 0
exec build/bin/flarelab capture "$script" --out "$out" --frames "$first-$last" --resume
