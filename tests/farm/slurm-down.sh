#!/usr/bin/env bash
# Stops the one-node Slurm cluster that tests/farm/slurm-up.sh started under STATE_DIR: cancels its jobs, then
# ends exactly the processes it recorded (STATE_DIR/pids/*.pid) and any job process still carrying its tag
# (FLARELAB_FARM_DIR=STATE_DIR), SIGTERM first and SIGKILL after a few seconds. A pid is only signalled after
# checking that it is still that process, so a recycled pid is left alone. Safe to run twice, or on a folder
# where nothing runs; exits 0 once nothing of that cluster is left.
#
#   tests/farm/slurm-down.sh STATE_DIR
set -uo pipefail

state=${1:?usage: slurm-down.sh STATE_DIR}
[[ -d $state ]] || exit 0
state=$(cd "$state" && pwd -P)
tag="FLARELAB_FARM_DIR=$state"

# Ancestors of this script (the watcher that may have called it) are never signalled.
ancestors=" $$ "
p=$$
while [[ $p -gt 1 ]]; do
    p=$(awk '{print $4}' "/proc/$p/stat" 2>/dev/null) || break
    ancestors+="$p "
done

# has_tag PID: the process still carries this cluster's tag in its environment.
has_tag() { { tr '\0' '\n' <"/proc/$1/environ"; } 2>/dev/null | grep -qxF "$tag"; }

# recorded NAME: the recorded pid when it still is that process (a daemon with the tag, or the watcher).
recorded() {
    local file=$state/pids/$1.pid pid
    [[ -f $file ]] || return 1
    pid=$(<"$file")
    [[ $pid =~ ^[0-9]+$ && -d /proc/$pid ]] || return 1
    if [[ $1 == watch ]]; then
        { tr '\0' ' ' <"/proc/$pid/cmdline"; } 2>/dev/null | grep -q "slurm-up.sh" || return 1
    else
        has_tag "$pid" || return 1
    fi
    echo "$pid"
}

tagged() { # every live process carrying the tag, ancestors excepted (one grep over all environments)
    local file pid
    while read -r file; do
        pid=${file#/proc/}
        pid=${pid%/environ}
        [[ $ancestors == *" $pid "* ]] || echo "$pid"
    done < <(grep -lzxF "$tag" /proc/[0-9]*/environ 2>/dev/null)
}

# Jobs first, while slurmctld still runs, so that their steps end through Slurm.
if [[ -f $state/slurm.conf ]] && recorded slurmctld >/dev/null; then
    export SLURM_CONF=$state/slurm.conf
    jobs=$(timeout 5 squeue -h -o %A 2>/dev/null | sort -u)
    if [[ -n $jobs ]]; then
        # shellcheck disable=SC2086
        timeout 5 scancel $jobs 2>/dev/null
        for ((i = 0; i < 50; i++)); do
            [[ -z $(timeout 5 squeue -h -t running,completing,pending -o %A 2>/dev/null) ]] && break
            sleep 0.1
        done
    fi
fi

pids=()
for name in watch slurmd slurmctld munged; do
    pid=$(recorded "$name") && [[ $ancestors != *" $pid "* ]] && pids+=("$pid")
done
mapfile -t -O "${#pids[@]}" pids < <(tagged)
mapfile -t pids < <(printf '%s\n' "${pids[@]}" | sort -un | grep .)
if ((${#pids[@]})); then
    echo "slurm-down: stopping ${pids[*]} under $state"
    kill -TERM "${pids[@]}" 2>/dev/null
    for ((i = 0; i < 50; i++)); do
        left=()
        for pid in "${pids[@]}"; do
            [[ -d /proc/$pid ]] && ! grep -q '^State:.*Z' "/proc/$pid/status" 2>/dev/null && left+=("$pid")
        done
        ((${#left[@]})) || break
        sleep 0.1
    done
    if ((${#left[@]})); then
        echo "slurm-down: ${left[*]} did not stop on SIGTERM: SIGKILL"
        kill -KILL "${left[@]}" 2>/dev/null
    fi
fi
# Anything started meanwhile by a stopping slurmd (a step) ends too.
mapfile -t late < <(tagged)
((${#late[@]})) && kill -KILL "${late[@]}" 2>/dev/null
rm -f "$state"/pids/*.pid "$state/munge/munge.socket" "$state/munge/munge.socket.lock"
exit 0
