#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on this machine, from Debian's packages, for trying
# cluster plans locally and for tests/slurm. Needs root (slurmd starts jobs as their user).
#
#   scripts/slurm_local.sh install   apt-get the packages (slurmctld slurmd slurm-client munge)
#   scripts/slurm_local.sh start     write a config, start munged, slurmctld, slurmd; wait idle
#   scripts/slurm_local.sh status    print whether it runs, and sinfo
#   scripts/slurm_local.sh stop      cancel jobs, stop the daemons, leave nothing running
#   scripts/slurm_local.sh env       print the export line the client commands need
#
# Everything (config, munge key and socket, state, spool, logs) lives in one directory,
# $QSCOPE_SLURM_DIR (default /tmp/qscope-slurm); nothing is written to /etc or the source tree,
# and a system Slurm or munge, if any, is left alone (own ports, own munge socket). After start:
#   export SLURM_CONF=$QSCOPE_SLURM_DIR/etc/slurm.conf   (or: eval "$(scripts/slurm_local.sh env)")
# then sbatch, srun, squeue, scontrol, scancel work as on a cluster. Safe to run again: start on
# a running cluster reports it and exits 0; stop on a stopped one does nothing.
#
# Environment: QSCOPE_SLURM_DIR (state directory; keep it short, the munge socket path must fit
# in 108 bytes), QSCOPE_SLURM_PORT (slurmctld port, slurmd uses the next; default 16817),
# QSCOPE_SLURM_START_TIMEOUT (seconds to wait for the node to be idle; default 60).
#
# Exit codes: 0 ok, 1 failure (message on stderr), 3 cannot run here (not root, packages
# missing): tests/slurm maps 3 to "skipped".
set -euo pipefail

DIR=${QSCOPE_SLURM_DIR:-/tmp/qscope-slurm}
PORT=${QSCOPE_SLURM_PORT:-16817}
START_TIMEOUT=${QSCOPE_SLURM_START_TIMEOUT:-60}
PACKAGES=(slurmctld slurmd slurm-client munge)
CONF=$DIR/etc/slurm.conf
MUNGE_SOCKET=$DIR/munge/munge.socket
readonly EXIT_CANNOT_RUN=3

say() { echo "slurm_local: $*"; }
die() {
  echo "slurm_local: error: $*" >&2
  exit 1
}
cannot_run() {
  echo "slurm_local: cannot run here: $*" >&2
  exit $EXIT_CANNOT_RUN
}

# whether process $1 exists and is no zombie (where PID 1 is no init, a dead daemon can stay a
# zombie for a while, and kill -0 still succeeds on it)
alive() {
  local state
  state=$(sed -n 's/^State:[[:space:]]*\([A-Z]\).*/\1/p' "/proc/$1/status" 2>/dev/null) || return 1
  [ -n "$state" ] && [ "$state" != Z ] && [ "$state" != X ]
}

# pid from a pid file if that process is alive, else nothing
live_pid() {
  local pid
  [ -f "$1" ] || return 1
  pid=$(cat "$1" 2>/dev/null) || return 1
  [ -n "$pid" ] && alive "$pid" && echo "$pid"
}

# waits up to $2 seconds for process $1 to end
wait_gone() {
  local pid=$1 i
  for ((i = 0; i < $2 * 10; i++)); do
    alive "$pid" || return 0
    sleep 0.1
  done
  return 1
}

# stops the daemon of pid file $1 (name $2): TERM, then KILL after 10 s
stop_daemon() {
  local pid
  pid=$(live_pid "$1") || return 0
  kill -TERM "$pid" 2>/dev/null || true
  if ! wait_gone "$pid" 10; then
    say "$2 ($pid) ignored SIGTERM for 10 s, killing it"
    kill -KILL "$pid" 2>/dev/null || true
    wait_gone "$pid" 5 || die "$2 ($pid) does not stop"
  fi
  rm -f "$1"
}

# SIGKILL to process $1 and all its descendants (children first found, then the parent)
kill_tree() {
  local child
  kill -STOP "$1" 2>/dev/null || true  # no new children while we look
  for child in $(ps -o pid= --ppid "$1" 2>/dev/null); do
    kill_tree "$child"
  done
  kill -KILL "$1" 2>/dev/null || true
}

check_can_run() {
  [ "$(id -u)" -eq 0 ] || cannot_run "needs root (slurmd starts jobs as their user); try sudo"
  local missing=() c
  for c in munged mungekey slurmctld slurmd sbatch sinfo scontrol; do
    command -v "$c" >/dev/null || missing+=("$c")
  done
  [ ${#missing[@]} -eq 0 ] ||
    cannot_run "missing ${missing[*]}; run: scripts/slurm_local.sh install (apt-get ${PACKAGES[*]})"
  [ ${#MUNGE_SOCKET} -lt 100 ] || die "QSCOPE_SLURM_DIR is too long for a unix socket path: $DIR"
}

cmd_install() {
  local missing=() p
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    say "packages present: ${PACKAGES[*]}"
    return 0
  fi
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  say "installing ${missing[*]}"
  $sudo apt-get update -qq
  # the packages' own service start is refused where there is no init system; that is fine,
  # start runs the daemons itself
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
}

write_config() {
  local node_line node mem
  # slurmd -C prints this machine's node line (CPUs, sockets, cores, threads, RealMemory)
  node_line=$(slurmd -C 2>/dev/null | head -n 1)
  node=$(sed -n 's/^NodeName=\([^ ]*\).*/\1/p' <<<"$node_line")
  [ -n "$node" ] || die "slurmd -C printed no node line: $node_line"
  mem=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$node_line")
  [ -n "$mem" ] || die "slurmd -C printed no RealMemory: $node_line"
  mkdir -p "$DIR/etc"
  : >"$DIR/etc/plugstack.conf"  # no SPANK plugins (the system's plugstack is not ours)
  # ${node_line} minus its NodeName gives the exact topology; RealMemory is lowered by 5 % so
  # that slurmd's own measurement never comes out below it (node would drain as "Low RealMemory")
  local topology
  topology=$(sed -e 's/^NodeName=[^ ]* //' -e 's/ RealMemory=[0-9]*//' <<<"$node_line")
  cat >"$CONF" <<EOF
# written by scripts/slurm_local.sh: one node, two partitions, no cgroups, no accounting
ClusterName=qscope-local
SlurmctldHost=${node}(127.0.0.1)
SlurmctldPort=${PORT}
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# cred_expire is also how long a requeued job waits before it may start again (default 120 s)
AuthInfo=socket=${MUNGE_SOCKET},cred_expire=10
StateSaveLocation=${DIR}/state
SlurmdSpoolDir=${DIR}/spool
SlurmctldPidFile=${DIR}/run/slurmctld.pid
SlurmdPidFile=${DIR}/run/slurmd.pid
SlurmctldLogFile=${DIR}/log/slurmctld.log
SlurmdLogFile=${DIR}/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=${DIR}/etc/plugstack.conf
# without cgroup control: track job processes through /proc, bind no CPUs
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# no slurmdbd (so no sacct): each finished job's state and exit code go to this file
JobCompType=jobcomp/filetxt
JobCompLoc=${DIR}/log/jobcomp.log
MpiDefault=none
MailProg=/bin/true
SwitchType=switch/none
# cons_tres with CPUs as the unit: two 1-CPU tasks share the node
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
# a fast test cluster: schedule on every event and every second, no delays
SchedulerParameters=sched_interval=1,sched_min_interval=0,batch_sched_delay=0,bf_interval=1
CompleteWait=0
KillWait=5
MessageTimeout=10
InactiveLimit=0
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=600
ReturnToService=2
JobRequeue=1
# preemption by partition priority: a job in "urgent" requeues jobs of "debug" it needs room from
PreemptType=preempt/partition_prio
PreemptMode=REQUEUE
NodeName=${node} NodeAddr=127.0.0.1 ${topology} RealMemory=$((mem * 95 / 100)) State=UNKNOWN
PartitionName=debug Nodes=${node} Default=YES MaxTime=INFINITE State=UP PriorityTier=1
PartitionName=urgent Nodes=${node} MaxTime=INFINITE State=UP PriorityTier=10 PreemptMode=OFF
EOF
}

start_munge() {
  if live_pid "$DIR/munge/munged.pid" >/dev/null && [ -S "$MUNGE_SOCKET" ]; then
    return 0
  fi
  mkdir -p "$DIR/munge"
  # the socket must be reachable by every user who submits; the key stays root's alone
  chmod 0755 "$DIR/munge"
  if [ ! -s "$DIR/munge/munge.key" ]; then
    mungekey --create --keyfile="$DIR/munge/munge.key" >/dev/null
  fi
  chmod 0600 "$DIR/munge/munge.key"
  rm -f "$MUNGE_SOCKET" "$MUNGE_SOCKET.lock"
  # --force: munged refuses to start when a directory above its socket is closed to other users
  # (e.g. a 0700 mktemp dir); forced, it warns, and only root can submit then
  munged --force --socket="$MUNGE_SOCKET" --key-file="$DIR/munge/munge.key" \
    --pid-file="$DIR/munge/munged.pid" --log-file="$DIR/log/munged.log" \
    --seed-file="$DIR/munge/munged.seed" --num-threads=2 ||
    die "munged did not start; see $DIR/log/munged.log"
  munge --socket="$MUNGE_SOCKET" -n | unmunge --socket="$MUNGE_SOCKET" >/dev/null ||
    die "munge round trip failed; see $DIR/log/munged.log"
}

node_state() {
  SLURM_CONF=$CONF sinfo --noheader --Node --format=%T 2>/dev/null | head -n 1
}

# all three daemons alive and the node answering in a usable state
is_up() {
  live_pid "$DIR/munge/munged.pid" >/dev/null || return 1
  live_pid "$DIR/run/slurmctld.pid" >/dev/null || return 1
  live_pid "$DIR/run/slurmd.pid" >/dev/null || return 1
  case "$(node_state)" in
    idle | mixed | allocated | completing) return 0 ;;
    *) return 1 ;;
  esac
}

cmd_status() {
  local d pid up=0
  for d in munge/munged slurmctld slurmd; do
    local f=$DIR/run/${d}.pid
    [ "$d" = munge/munged ] && f=$DIR/munge/munged.pid
    if pid=$(live_pid "$f"); then
      say "${d#munge/} running (pid $pid)"
      up=$((up + 1))
    else
      say "${d#munge/} not running"
    fi
  done
  if [ "$up" -eq 3 ] && is_up; then
    SLURM_CONF=$CONF sinfo
    echo "export SLURM_CONF=$CONF"
    return 0
  fi
  say "not up"
  return 1
}

cmd_start() {
  check_can_run
  if is_up; then
    say "already running ($DIR)"
    echo "export SLURM_CONF=$CONF"
    return 0
  fi
  # a half-started cluster (one daemon died) is stopped before a fresh start
  cmd_stop >/dev/null
  local t0=$SECONDS
  mkdir -p "$DIR"/{etc,run,log,state,spool}
  chmod 0755 "$DIR"
  write_config
  for p in "$PORT" $((PORT + 1)); do
    if (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
      die "port $p is in use (another slurm?); set QSCOPE_SLURM_PORT"
    fi
  done
  start_munge
  export SLURM_CONF=$CONF
  # -c: begin with no jobs from an earlier run of this cluster (state is throw-away)
  slurmctld -c || die "slurmctld did not start; see $DIR/log/slurmctld.log"
  slurmd -c || die "slurmd did not start; see $DIR/log/slurmd.log"
  local state=""
  while [ $((SECONDS - t0)) -lt "$START_TIMEOUT" ]; do
    state=$(node_state)
    [ "$state" = idle ] && break
    # a node drained at registration stays so: bring it back once
    case "$state" in
      drain* | down* | inval*) scontrol update nodename=ALL state=resume 2>/dev/null || true ;;
    esac
    sleep 0.2
  done
  if [ "$state" != idle ]; then
    echo "--- slurmctld.log" >&2
    tail -n 20 "$DIR/log/slurmctld.log" >&2 || true
    echo "--- slurmd.log" >&2
    tail -n 20 "$DIR/log/slurmd.log" >&2 || true
    SLURM_CONF=$CONF sinfo -R >&2 || true
    die "node not idle after ${START_TIMEOUT} s (state '${state:-no answer}')"
  fi
  say "up in $((SECONDS - t0)) s: node $(sinfo --noheader --Node --format='%N %T, %c CPUs' |
    head -n 1), partitions $(sinfo --noheader --format=%P | paste -sd' ')"
  echo "export SLURM_CONF=$CONF"
}

cmd_stop() {
  [ -d "$DIR" ] || return 0
  export SLURM_CONF=$CONF
  if live_pid "$DIR/run/slurmctld.pid" >/dev/null; then
    # slurmd leaves running jobs alone when it stops (so that it can restart under them):
    # cancel every job first and give them KillWait (5 s) and a little to end
    local jobs i
    jobs=$(squeue --noheader --format=%A 2>/dev/null || true)
    if [ -n "$jobs" ]; then
      # shellcheck disable=SC2086
      scancel --quiet $jobs 2>/dev/null || true
      for ((i = 0; i < 100; i++)); do
        [ -z "$(squeue --noheader --format=%A 2>/dev/null)" ] && break
        sleep 0.1
      done
    fi
    # "scontrol shutdown" stops slurmctld and every slurmd (saving state first)
    scontrol shutdown >/dev/null 2>&1 || true
  fi
  stop_daemon "$DIR/run/slurmd.pid" slurmd
  stop_daemon "$DIR/run/slurmctld.pid" slurmctld
  # job steps left over (a slurmd killed hard, a job that outlived scancel): slurmstepd
  # inherits slurmd's environment, so ours are those whose SLURM_CONF is this cluster's
  local pid
  for pid in $(pgrep -x slurmstepd 2>/dev/null); do
    if tr '\0' '\n' 2>/dev/null <"/proc/$pid/environ" | grep -qx "SLURM_CONF=$CONF"; then
      say "killing left-over job step $pid: $(tr '\0' ' ' <"/proc/$pid/cmdline" 2>/dev/null)"
      kill_tree "$pid"
    fi
  done
  stop_daemon "$DIR/munge/munged.pid" munged
  rm -f "$MUNGE_SOCKET" "$MUNGE_SOCKET.lock"
  say "stopped ($DIR)"
}

case "${1:-}" in
  install) cmd_install ;;
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *)
    sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
    [ -n "${1:-}" ] && [ "$1" != help ] && [ "$1" != --help ] && exit 2
    exit 0
    ;;
esac
