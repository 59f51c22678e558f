#!/usr/bin/env bash
# Starts a one-node Slurm cluster on this machine for the farm tests: munged, slurmctld and slurmd as plain
# background processes (no systemd), with their configuration, state, spool, logs and sockets under STATE_DIR
# and their own ports. Installs nothing: scripts/setup.sh installs slurm-wlm and munge.
#
#   tests/farm/slurm-up.sh STATE_DIR [--watch PID | --watch-parent]
#   SLURM_CONF=STATE_DIR/slurm.conf sbatch ...
#   tests/farm/slurm-down.sh STATE_DIR
#
# Every process it starts is recorded in STATE_DIR/pids/NAME.pid and carries FLARELAB_FARM_DIR=STATE_DIR in its
# environment, so slurm-down.sh stops exactly those (and the jobs they run), also when a run was killed before
# it could clean up: this script calls slurm-down.sh first. With --watch PID a small watcher stops the cluster as
# soon as PID is gone; --watch-parent watches the program that started this script (ctest), so a test suite
# killed before its cleanup step leaves no daemon and no port behind.
# Ports: FLARELAB_FARM_PORT (default 26817, below Linux's ephemeral range) for slurmctld, and the next one for
# slurmd. Exit codes: 0 up, 1 failed (the reason and the daemon's log on stderr), 77 Slurm is not installed.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
state=${1:?usage: slurm-up.sh STATE_DIR [--watch PID | --watch-parent]}
watch_pid=
case ${2:-} in
--watch) watch_pid=${3:?--watch needs a process id} ;;
--watch-parent) watch_pid=$PPID ;;
'') ;;
*) echo "slurm-up: unknown option $2" >&2; exit 1 ;;
esac

tools=(munged munge unmunge slurmctld slurmd sbatch sinfo squeue scancel scontrol)
missing=()
for tool in "${tools[@]}"; do
    command -v "$tool" >/dev/null 2>&1 || missing+=("$tool")
done
if ((${#missing[@]} == ${#tools[@]})); then
    echo "slurm-up: SKIPPED: Slurm and munge are not installed; scripts/setup.sh installs them (slurm-wlm, munge)"
    exit 77
elif ((${#missing[@]})); then
    echo "slurm-up: ${missing[*]} not found: a partial Slurm install; run scripts/setup.sh (slurm-wlm, munge)" >&2
    exit 1
fi

mkdir -p "$state"
state=$(cd "$state" && pwd -P)
# Whatever an earlier run left (it was killed before its cleanup): stopped by its pid files first.
"$here/slurm-down.sh" "$state"

# Only a folder this script made is emptied.
if [[ -e $state/.flarelab-farm ]]; then
    rm -rf "${state:?}/ctld" "${state:?}/spool" "${state:?}/log" "${state:?}/munge" "${state:?}/run" \
        "${state:?}/pids"
elif [[ -n $(ls -A "$state") ]]; then
    echo "slurm-up: $state is not empty and was not made by slurm-up.sh; give an empty or new folder" >&2
    exit 1
fi
touch "$state/.flarelab-farm"
mkdir -p "$state"/{ctld,spool,log,munge,run,pids}
chmod 700 "$state/munge"

socket=$state/munge/munge.socket
if ((${#socket} > 100)); then
    echo "slurm-up: the munge socket path $socket is longer than a Unix socket allows; use a shorter STATE_DIR" >&2
    exit 1
fi

ctld_port=${FLARELAB_FARM_PORT:-26817}
slurmd_port=$((ctld_port + 1))
port_taken() {
    if command -v ss >/dev/null 2>&1; then
        [[ -n $(ss -Hltn "sport = :$1") ]]
    else
        (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
    fi
}
for port in "$ctld_port" "$slurmd_port"; do
    if port_taken "$port"; then
        echo "slurm-up: port $port on 127.0.0.1 is taken by another program; set FLARELAB_FARM_PORT to a free" \
            "pair of ports (e.g. FLARELAB_FARM_PORT=27817)" >&2
        exit 1
    fi
done

host=$(hostname -s)
user=$(id -un)
cat >"$state/slurm.conf" <<EOF
# A one-node cluster for the Flarelab farm tests, written by tests/farm/slurm-up.sh.
ClusterName=flarelabfarm
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/run/slurmctld.pid
SlurmdPidFile=$state/run/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
PlugStackConfig=$state/plugstack.conf
# No cgroups and no accounting: plain processes, as on a machine without systemd.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
# One CPU per array task by default, so two tasks run at once on the two CPUs.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SlurmdParameters=config_overrides
ReturnToService=2
KillWait=2
MinJobAge=600
MailProg=/bin/true
# One "GPU" that is only a name for /dev/null (gres.conf): a job that asks for --gres=gpu:1 gets what Slurm
# sets for a real one (SLURM_JOB_GPUS, CUDA_VISIBLE_DEVICES), while Vulkan on this node still sees lavapipe only.
GresTypes=gpu
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 Gres=gpu:1 State=UNKNOWN
PartitionName=farm Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
: >"$state/plugstack.conf"
echo "Name=gpu Count=1 File=/dev/null" >"$state/gres.conf"
export SLURM_CONF=$state/slurm.conf

fail() {
    echo "slurm-up: $1" >&2
    sinfo -N -o '%N %T %E' >&2 2>/dev/null || true
    for log in "$state"/log/*.log; do
        [[ -s $log ]] && { echo "--- $log (last lines)" >&2; tail -n 20 "$log" >&2; }
    done
    "$here/slurm-down.sh" "$state" >&2 || true
    exit 1
}

# start NAME COMMAND...: a daemon in the foreground of a background process, its pid recorded; stdin and
# stdout are detached so that ctest does not wait on them.
start() {
    local name=$1
    shift
    FLARELAB_FARM_DIR=$state "$@" </dev/null >>"$state/log/$name.out" 2>&1 &
    echo $! >"$state/pids/$name.pid"
}

head -c 1024 /dev/urandom >"$state/munge/munge.key"
chmod 400 "$state/munge/munge.key"
start munged munged --foreground --force --socket="$socket" --key-file="$state/munge/munge.key" \
    --log-file="$state/log/munged.log" --pid-file="$state/run/munged.pid" --seed-file="$state/munge/seed"

alive() { kill -0 "$(cat "$state/pids/$1.pid")" 2>/dev/null; }
wait_for() { # wait_for SECONDS WHAT COMMAND...: fails at once when a daemon started so far has exited
    local seconds=$1 what=$2 name
    shift 2
    for ((i = 0; i < seconds * 10; i++)); do
        "$@" >/dev/null 2>&1 && return 0
        for name in munged slurmctld slurmd; do
            [[ -f $state/pids/$name.pid ]] && ! alive "$name" && fail "$name exited (its log below)"
        done
        sleep 0.1
    done
    fail "$what after $seconds s"
}

wait_for 10 "munged did not answer on $socket" bash -c "munge -n -S '$socket' | unmunge -S '$socket'"
start slurmctld slurmctld -D -f "$SLURM_CONF"
wait_for 20 "slurmctld did not answer on port $ctld_port" scontrol -o ping
start slurmd slurmd -D -N "$host" -f "$SLURM_CONF"
node_idle() { [[ $(sinfo -h -N -n "$host" -o %T) == idle ]]; }
wait_for 30 "node $host not idle in sinfo" node_idle

if [[ -n $watch_pid ]]; then
    # Detached from this script's output and signals; ends by itself once the cluster is stopped.
    (
        trap '' INT HUP
        while kill -0 "$watch_pid" 2>/dev/null && [[ -e $state/pids/slurmctld.pid ]]; do
            sleep 1
        done
        [[ -e $state/pids/slurmctld.pid ]] && "$here/slurm-down.sh" "$state"
    ) </dev/null >>"$state/log/watch.out" 2>&1 &
    echo $! >"$state/pids/watch.pid"
fi
echo "slurm-up: node $host idle; SLURM_CONF=$SLURM_CONF (slurmctld port $ctld_port, slurmd port $slurmd_port)"
