#!/usr/bin/env bash
# A throw-away one-node SLURM cluster on localhost for tests: munged, slurmctld and slurmd
# with their own key, config, sockets, ports, state and logs in a temporary folder, nothing
# under /etc, /run or /var. Runs COMMAND with SLURM_CONF exported (so sbatch, squeue,
# scontrol and sacct talk to this cluster), then cancels what is left on the cluster and
# stops the daemons by their own process ids, also when COMMAND fails or the script is
# interrupted.
#   one_node_cluster.sh [--limit SECONDS] [--state DIR] COMMAND [ARGS...]
# --state DIR: the cluster's folder (emptied first, kept); default a new folder under
#   ${TMPDIR:-/tmp} (short, for munge's socket path), removed afterwards unless COMMAND
#   failed. --limit (default 540 s): COMMAND gets SIGTERM after that long, before ctest's
#   TIMEOUT would SIGKILL this script and leave the daemons running.
# Exit status: COMMAND's; 77 (ctest SKIP_RETURN_CODE) where SLURM or munge is not installed
# or the script is not root; 1 where the cluster does not come up (its logs are printed).
set -uo pipefail
limit=540 D=
while [ $# -gt 0 ]; do
  case $1 in
    --limit) limit=$2; shift 2 ;;
    --state) D=$2; shift 2 ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || { echo "usage: $0 [--limit SECONDS] [--state DIR] COMMAND [ARGS...]" >&2; exit 2; }

for p in munged slurmctld slurmd sbatch scontrol sinfo; do
  command -v "$p" >/dev/null || {
    echo "SKIP: $p not installed (apt-get install slurmctld slurmd slurm-client munge)"; exit 77; }
done
# slurmd must be root to start job steps (it switches to the job's user).
[ "$(id -u)" = 0 ] || { echo "SKIP: a SLURM node daemon (slurmd) needs root"; exit 77; }

log() { echo "one_node_cluster: $*"; }
temporary=0
pids=()        # daemons in start order: munged slurmctld slurmd
names=()
conf_ready=0
cmd_pid=

stop_all() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "$cmd_pid" ] && kill -0 "$cmd_pid" 2>/dev/null; then
    kill -TERM "$cmd_pid" 2>/dev/null  # timeout passes it on to COMMAND
    for _ in $(seq 1 50); do kill -0 "$cmd_pid" 2>/dev/null || break; sleep 0.2; done
  fi
  # Jobs first, while slurmctld can still cancel them: a job's processes hang off
  # slurmstepd, which is not a child of this script, so stopping slurmd alone would leave
  # them running.
  if [ "$conf_ready" = 1 ] && [ ${#pids[@]} -ge 3 ]; then
    local jobs
    jobs=$(squeue -h -o %A 2>/dev/null | tr '\n' ' ')
    if [ -n "${jobs// }" ]; then
      log "cancelling jobs left on the cluster: $jobs"
      # shellcheck disable=SC2086
      scancel $jobs 2>/dev/null
      for _ in $(seq 1 30); do
        [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
        sleep 1
      done
    fi
  fi
  local i pid
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do  # reverse start order
    pid=${pids[i]}
    kill -0 "$pid" 2>/dev/null || continue
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    if kill -0 "$pid" 2>/dev/null; then
      log "${names[i]} ($pid) still running after 10 s: SIGKILL"
      kill -KILL "$pid" 2>/dev/null
    fi
    wait "$pid" 2>/dev/null
  done
  [ ${#pids[@]} -gt 0 ] && log "stopped ${names[*]}"
  if [ "$temporary" = 1 ] && [ "$rc" = 0 ]; then
    rm -rf "$D"
  elif [ -n "$D" ]; then
    log "the cluster's config, state and logs are kept in $D"
  fi
  exit "$rc"
}
trap stop_all EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

start_failed() {
  log "FAIL: $*"
  for f in "$D"/log/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -30 "$f"; }; done
  exit 1
}

if [ -z "$D" ]; then
  D=$(mktemp -d "${TMPDIR:-/tmp}/densus-slurm.XXXXXX") || { log "FAIL: mktemp"; exit 1; }
  temporary=1
else
  rm -rf "$D"
fi
mkdir -p "$D"/munge "$D"/run "$D"/state "$D"/spool "$D"/log "$D"/etc
# munged wants its key private and its socket's folder searchable by all (clients of
# other users), writable by its owner only.
chmod 0700 "$D"/munge
chmod 0755 "$D" "$D"/run
D=$(cd "$D" && pwd)

# --- munge: a fresh key, its own socket (slurm.conf's AuthInfo points the plugins at it)
sock=$D/run/munge.socket
if command -v mungekey >/dev/null; then
  mungekey --create --keyfile="$D/munge/munge.key" || start_failed "mungekey"
else
  dd if=/dev/urandom of="$D/munge/munge.key" bs=1024 count=1 2>/dev/null
fi
chmod 0400 "$D/munge/munge.key"
munged --foreground --socket="$sock" --key-file="$D/munge/munge.key" \
  --pid-file="$D/munge/munged.pid" --log-file="$D/log/munged.log" \
  --seed-file="$D/munge/munged.seed" > "$D/log/munged.out" 2>&1 &
pids+=($!); names+=(munged)
for _ in $(seq 1 50); do
  munge -n -S "$sock" 2>/dev/null | unmunge -S "$sock" >/dev/null 2>&1 && break
  kill -0 "${pids[0]}" 2>/dev/null || { cat "$D/log/munged.out"; start_failed "munged exited"; }
  sleep 0.2
done
munge -n -S "$sock" | unmunge -S "$sock" >/dev/null 2>&1 || start_failed "munge credential round trip"

# --- slurm.conf: the node as slurmd sees it (CPUs, sockets, cores, memory), free ports
free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
ctld_port=$(free_port) node_port=$(free_port)
while [ "$node_port" = "$ctld_port" ]; do node_port=$(free_port); done
hw=$(slurmd -C | head -1 | tr ' ' '\n' | grep -E '^(CPUs|Boards|SocketsPerBoard|CoresPerSocket|ThreadsPerCore|RealMemory)=' | tr '\n' ' ')
host=$(hostname -s)
cat > "$D/etc/slurm.conf" <<EOF
# one_node_cluster.sh: a test cluster, everything under $D
ClusterName=densustest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$node_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool/%n
SlurmctldPidFile=$D/slurmctld.pid
SlurmdPidFile=$D/slurmd.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
# No cgroups (containers and CI runners often cannot create them): processes are tracked
# through /proc, tasks are neither bound nor confined. Memory is therefore not enforced.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
# No slurmdbd: accounting storage is off, so sacct has nothing to report. The jobcomp
# file records every finished job (id, name, state) and is what the tests read instead;
# Snakemake's slurm executor falls back to scontrol for job states when sacct fails.
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$D/log/jobcomp.txt
# Finished jobs stay visible to scontrol for 10 minutes (the executor's status fallback).
MinJobAge=600
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SlurmdTimeout=60
NodeName=densus0 NodeAddr=127.0.0.1 NodeHostname=$host $hw State=UNKNOWN
PartitionName=test Nodes=densus0 Default=YES MaxTime=INFINITE State=UP
EOF
# cgroup.conf is read by slurmd at start even when no cgroup plugin is used.
cat > "$D/etc/cgroup.conf" <<EOF
CgroupPlugin=autodetect
IgnoreSystemd=yes
EOF
export SLURM_CONF=$D/etc/slurm.conf
conf_ready=1

slurmctld -D -f "$SLURM_CONF" > "$D/log/slurmctld.out" 2>&1 &
pids+=($!); names+=(slurmctld)
slurmd -D -f "$SLURM_CONF" -N densus0 > "$D/log/slurmd.out" 2>&1 &
pids+=($!); names+=(slurmd)
state=
for _ in $(seq 1 60); do
  for i in 1 2; do
    kill -0 "${pids[i]}" 2>/dev/null || { cat "$D/log/${names[i]}.out"; start_failed "${names[i]} exited"; }
  done
  state=$(sinfo -h -n densus0 -o %T 2>/dev/null)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || start_failed "node densus0 not idle after 30 s (state '$state')"
log "up: $(sinfo -V), node densus0 $hw, SLURM_CONF=$SLURM_CONF"

# In the background and waited for, so that an INT or TERM reaches the traps at once
# (bash runs traps only after a foreground child has exited).
timeout "$limit" "$@" &
cmd_pid=$!
wait "$cmd_pid"
rc=$?
cmd_pid=
[ $rc = 124 ] && log "FAIL: the command ran past --limit $limit s"
exit $rc
