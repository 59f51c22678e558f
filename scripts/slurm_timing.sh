#!/usr/bin/env bash
# Wall time of one capture script as a plain `flarelab capture` and as Slurm array jobs of 1, 2 and 4 tasks
# (scripts/slurm_capture.sh) on the test suite's one-node cluster (tests/farm/slurm-up.sh, all the node's CPUs),
# from submission until the last task has ended (polled every 0.1 s). Each run writes into a fresh folder.
# Prints one line per run; docs/PERFORMANCE.md has the figures.
#
#   scripts/slurm_timing.sh [SCRIPT.json]      (default tests/farm/farm_demo.json; as root, Slurm installed)
set -euo pipefail
cd "$(dirname "$0")/.."
script=${1:-tests/farm/farm_demo.json}
flarelab=build/bin/flarelab
work=$(mktemp -d /tmp/flarelab-slurm-timing.XXXXXX)
tests/farm/slurm-up.sh "$work/cluster" --watch $$ >/dev/null
trap 'tests/farm/slurm-down.sh "$work/cluster" >/dev/null' EXIT
export SLURM_CONF=$work/cluster/slurm.conf
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

plain() { # the same capture as one plain process (run first and last: the load on a shared machine drifts)
    local t0
    t0=$(now)
    "$flarelab" capture "$script" --out "$work/plain$1" >/dev/null 2>&1
    echo "plain capture              $(since "$t0") s"
}
plain 0

cpus_node=$(sinfo -h -N -o %c | head -1)
for tasks in 1 2 4; do
    per=$((cpus_node / tasks))
    ((per >= 1)) || per=1
    t0=$(now)
    job=$(sbatch --parsable --cpus-per-task=$per --array=0-$((tasks - 1)) --output="$work/%A_%a.out" \
        scripts/slurm_capture.sh "$script" "$work/array$tasks")
    while [[ -n $(squeue -h -j "$job" -o %i) ]]; do sleep 0.1; done
    t=$(since "$t0")
    states=$(scontrol -o show job "$job" | grep -o 'JobState=[A-Z]*' | sort | uniq -c | tr -s ' ' | tr '\n' ' ')
    echo "slurm array of $tasks task(s)   $t s   ($per CPU(s) each; $states)"
done
plain 1
echo "machine: $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end"
