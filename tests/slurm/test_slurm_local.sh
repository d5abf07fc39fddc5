#!/usr/bin/env bash
# Brings up a throw-away single-node Slurm (scripts/slurm_local.sh) and checks, with a stand-in
# job (standin_job.sh, no qscope), what a cluster plan relies on:
#   1. job arrays: SLURM_ARRAY_TASK_ID/_MIN/_MAX/_COUNT/_STEP, one output file per task (%A_%a)
#   2. srun steps: SLURM_PROCID/SLURM_NTASKS/SLURM_STEP_ID inside steps, and what the batch
#      script itself sees
#   3. a pipeline array -> merge -> final chained with --dependency=afterok
#   4. a failed task: afterok is never satisfied; --kill-on-invalid-dep=yes ends the merge
#   5. scontrol requeue of a running task and preemption by a higher partition: the task is
#      signalled, reruns with the same SLURM_ARRAY_TASK_ID and SLURM_JOB_ID, resumes from its
#      checkpoint, and the array's afterok still holds
#   6. scancel of a task then scontrol requeue: it reruns, but afterok on the array stays failed
#      until the merge's dependency is reset to the tasks
#   7. --no-requeue: scontrol requeue is refused, preemption ends the job as PREEMPTED
# Exit 0 all passed, 1 a check failed, 77 Slurm cannot be started here (ctest: skipped).
# Usage: tests/slurm/test_slurm_local.sh [--keep]   (--keep: leave the cluster and files)
set -uo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
SLURM_LOCAL=$ROOT/scripts/slurm_local.sh
STANDIN=$HERE/standin_job.sh
readonly EXIT_SKIP=77
KEEP=0
[ "${1:-}" = --keep ] && KEEP=1

passed=0
failed=0
check() {  # check "what" command...
  local what=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "FAIL: $what" >&2
  fi
}
note() { echo "[$(date +%T)] $*"; }

# a short temp path: the munge socket path must stay under 108 bytes
WORK=$(mktemp -d /tmp/qscope-slurm-test.XXXXXX)
chmod 0755 "$WORK"  # the munge socket below must be reachable by every user
export QSCOPE_SLURM_DIR=$WORK/cluster
# a pair of free ports (a cluster of slurm_local.sh may already run on the default ones)
port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
for p in 26817 26827 26837 26847; do
  if port_free "$p" && port_free $((p + 1)); then
    export QSCOPE_SLURM_PORT=$p
    break
  fi
done
[ -n "${QSCOPE_SLURM_PORT:-}" ] || {
  echo "no free port pair among 26817..26848" >&2
  exit 1
}

cleanup() {
  if [ "$KEEP" -eq 1 ]; then
    echo "kept: cluster and files in $WORK; stop with:"
    echo "  QSCOPE_SLURM_DIR=$QSCOPE_SLURM_DIR $SLURM_LOCAL stop"
    return
  fi
  "$SLURM_LOCAL" stop >/dev/null 2>&1
  if [ "$failed" -eq 0 ]; then
    rm -rf "$WORK"
  else
    echo "files of the failed run kept in $WORK" >&2
  fi
}

t_start=$(date +%s.%N)
"$SLURM_LOCAL" start >"$WORK/start.log" 2>&1
rc=$?
if [ $rc -eq 3 ]; then
  echo "SKIP: $(grep 'cannot run here' "$WORK/start.log")"
  rm -rf "$WORK"
  exit $EXIT_SKIP
fi
trap cleanup EXIT
if [ $rc -ne 0 ]; then
  cat "$WORK/start.log" >&2
  failed=1
  echo "FAIL: the cluster did not start" >&2
  exit 1
fi
t_up=$(date +%s.%N)
export SLURM_CONF=$QSCOPE_SLURM_DIR/etc/slurm.conf
note "cluster up in $(echo "$t_up - $t_start" | bc) s"

# --- helpers -------------------------------------------------------------------------------
submit() { sbatch --parsable "$@" | cut -d';' -f1; }
# field F of job (or array task) J from scontrol, e.g. field 12_1 JobState
field() { scontrol -o show job "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1; }
# waits until nothing of jobs J... is pending or running (T seconds at most)
wait_done() {
  local t=$1 t0=$SECONDS
  shift
  while [ -n "$(squeue --noheader --jobs="$(
    IFS=,
    echo "$*"
  )" 2>/dev/null)" ]; do
    if [ $((SECONDS - t0)) -ge "$t" ]; then
      echo "timeout after $t s waiting for $*:" >&2
      squeue -o '%i %P %T %r %E' >&2
      return 1
    fi
    sleep 0.2
  done
}
# waits until job J is in state S (T seconds at most)
wait_state() {
  local j=$1 s=$2 t=$3 t0=$SECONDS
  until [ "$(field "$j" JobState)" = "$s" ]; do
    if [ $((SECONDS - t0)) -ge "$t" ]; then
      echo "timeout after $t s waiting for $j to be $s (is $(field "$j" JobState))" >&2
      return 1
    fi
    sleep 0.2
  done
}
# waits until pending job J shows reason R, or leaves PENDING (T seconds at most): a dependency is
# judged at the scheduler's next pass, not at once
wait_reason() {
  local j=$1 r=$2 t=$3 t0=$SECONDS
  while [ "$(field "$j" JobState)" = PENDING ] && [ "$(field "$j" Reason)" != "$r" ]; do
    [ $((SECONDS - t0)) -ge "$t" ] && return 0
    sleep 0.2
  done
}
# waits until file F exists and is non-empty
wait_file() {
  local f=$1 t=$2 t0=$SECONDS
  until [ -s "$f" ]; do
    [ $((SECONDS - t0)) -ge "$t" ] && {
      echo "timeout after $t s waiting for $f" >&2
      return 1
    }
    sleep 0.1
  done
}
var() { sed -n "s/^$2=//p" "$1"; }  # var FILE NAME: a recorded variable
equals() { [ "$1" = "$2" ] || {
  echo "  expected '$2', got '$1'" >&2
  return 1
}; }
contains() { grep -q -- "$2" "$1" || {
  echo "  '$1' lacks '$2':" >&2
  sed 's/^/    /' "$1" >&2 2>/dev/null
  return 1
}; }

# --- 1. job arrays ----------------------------------------------------------------------------
d=$WORK/arrays
mkdir -p "$d/logs"
a=$(submit --array=0-3 --output="$d/logs/%A_%a.out" "$STANDIN" record "$d")
s=$(submit --array=1-5:2 --output=/dev/null "$STANDIN" record "$d")
l=$(submit --array=1,4,7 --output=/dev/null "$STANDIN" record "$d")
wait_done 60 "$a" "$s" "$l"
for k in 0 1 2 3; do
  f=$d/env_${a}_$k
  check "array task $k ran" test -f "$f"
  [ -f "$f" ] || continue
  check "task $k: SLURM_ARRAY_TASK_ID" equals "$(var "$f" SLURM_ARRAY_TASK_ID)" "$k"
  check "task $k: _MIN _MAX _COUNT _STEP" equals "$(var "$f" SLURM_ARRAY_TASK_MIN) \
$(var "$f" SLURM_ARRAY_TASK_MAX) $(var "$f" SLURM_ARRAY_TASK_COUNT) \
$(var "$f" SLURM_ARRAY_TASK_STEP)" "0 3 4 1"
  check "task $k: SLURM_ARRAY_JOB_ID is the array's id" equals "$(var "$f" SLURM_ARRAY_JOB_ID)" "$a"
  check "task $k: output file %A_%a" contains "$d/logs/${a}_$k.out" "recorded env_${a}_$k"
done
check "each array task is a job of its own (distinct SLURM_JOB_ID)" equals \
  "$(cat "$d"/env_"${a}"_? 2>/dev/null | grep '^SLURM_JOB_ID=' | sort -u | wc -l)" 4
for k in 1 3 5; do
  f=$d/env_${s}_$k
  check "stepped array 1-5:2 task $k: MIN MAX COUNT STEP" equals "$(var "$f" SLURM_ARRAY_TASK_MIN) \
$(var "$f" SLURM_ARRAY_TASK_MAX) $(var "$f" SLURM_ARRAY_TASK_COUNT) \
$(var "$f" SLURM_ARRAY_TASK_STEP)" "1 5 3 2"
done
# a list array (1,4,7) reports STEP=1 although its ids are not consecutive: (ID-MIN)/STEP is no
# shard index there, which MIN + STEP*(COUNT-1) != MAX reveals
f=$d/env_${l}_4
check "list array 1,4,7: MIN MAX COUNT STEP" equals "$(var "$f" SLURM_ARRAY_TASK_MIN) \
$(var "$f" SLURM_ARRAY_TASK_MAX) $(var "$f" SLURM_ARRAY_TASK_COUNT) \
$(var "$f" SLURM_ARRAY_TASK_STEP)" "1 7 3 1"
note "1. arrays checked"

# --- 2. srun steps ---------------------------------------------------------------------------
d=$WORK/steps
mkdir -p "$d"
j=$(submit --array=0-1 --ntasks=2 --output="$d/%A_%a.out" --wrap \
  "'$STANDIN' record '$d' && srun '$STANDIN' record '$d'")
wait_done 60 "$j"
for k in 0 1; do
  f=$d/env_${j}_$k
  check "steps: batch script of task $k ran" test -f "$f"
  [ -f "$f" ] || continue
  # the batch script itself is task 0 of its job's ntasks, but is no step (no SLURM_STEP_ID)
  check "steps: batch script sees SLURM_PROCID=0 SLURM_NTASKS=2, no SLURM_STEP_ID" equals \
    "$(var "$f" SLURM_PROCID) $(var "$f" SLURM_NTASKS) $(var "$f" SLURM_STEP_ID)" "0 2 "
  for p in 0 1; do
    g=${f}_step$p
    check "steps: task $k step process $p ran" test -f "$g"
    [ -f "$g" ] || continue
    check "steps: task $k step $p: PROCID NTASKS STEP_ID STEP_NUM_TASKS ARRAY_TASK_ID" equals \
      "$(var "$g" SLURM_PROCID) $(var "$g" SLURM_NTASKS) $(var "$g" SLURM_STEP_ID) \
$(var "$g" SLURM_STEP_NUM_TASKS) $(var "$g" SLURM_ARRAY_TASK_ID)" "$p 2 0 2 $k"
  done
done
note "2. srun steps checked"

# --- 3. pipeline array -> merge -> final (afterok) -------------------------------------------
d=$WORK/pipeline
mkdir -p "$d"
t0=$(date +%s.%N)
a=$(submit --array=0-3 --output="$d/%A_%a.out" "$STANDIN" part "$d")
m=$(submit --dependency=afterok:"$a" --output="$d/merge.out" "$STANDIN" merge "$d" 4)
f=$(submit --dependency=afterok:"$m" --output="$d/final.out" "$STANDIN" final "$d")
wait_done 60 "$a" "$m" "$f"
t1=$(date +%s.%N)
check "pipeline: merge completed" equals "$(field "$m" JobState)" COMPLETED
check "pipeline: final completed" equals "$(field "$f" JobState)" COMPLETED
check "pipeline: final sum of i*i, i < 24" equals "$(cat "$d/final" 2>/dev/null)" 4324
note "3. pipeline (4-task array -> merge -> final) took $(echo "$t1 - $t0" | bc) s"

# --- 4. a failed task: afterok never satisfied -------------------------------------------------
d=$WORK/failed
mkdir -p "$d"
a=$(submit --array=0-1 --output="$d/%A_%a.out" "$STANDIN" fail-odd "$d")
m1=$(submit --dependency=afterok:"$a" --kill-on-invalid-dep=yes --output="$d/m1.out" \
  "$STANDIN" merge "$d" 2)
m2=$(submit --dependency=afterok:"$a" --output="$d/m2.out" "$STANDIN" merge "$d" 2)
wait_done 60 "$a" "$m1"
wait_reason "$m2" DependencyNeverSatisfied 10
check "failed: task 1 FAILED with exit code 3" equals \
  "$(field "${a}_1" JobState) $(field "${a}_1" ExitCode)" "FAILED 3:0"
check "failed: --kill-on-invalid-dep=yes cancels the merge" equals "$(field "$m1" JobState)" \
  CANCELLED
check "failed: without it the merge waits forever (DependencyNeverSatisfied)" equals \
  "$(field "$m2" JobState) $(field "$m2" Reason)" "PENDING DependencyNeverSatisfied"
check "failed: no merge ran" test ! -e "$d/merged"
scancel "$m2"
note "4. failed task checked"

# --- 5. requeue of a running task, and preemption -------------------------------------------
d=$WORK/requeue
mkdir -p "$d"
# 6 s of work: task 1 must still run when the urgent job comes
a=$(submit --array=0-1 --requeue --output="$d/%A_%a.out" "$STANDIN" resumable "$d" 6)
m=$(submit --dependency=afterok:"$a" --output="$d/merge.out" "$STANDIN" merge "$d" 2)
wait_file "$d/ckpt_0" 30 && wait_file "$d/ckpt_1" 30
job0=$(field "${a}_0" JobId)
job1=$(field "${a}_1" JobId)
sleep 0.5
scontrol requeue "${a}_0"
wait_state "${a}_0" PENDING 10
check "requeue: a running task goes back to PENDING" equals "$(field "${a}_0" JobState)" PENDING
# a job of the higher partition (PriorityTier 10) that needs the whole node preempts task 1
u=$(submit --partition=urgent --ntasks=2 --output="$d/urgent.out" --wrap true)
wait_done 90 "$a" "$m" "$u"
for k in 0 1; do
  log=$d/log_$k
  check "requeue: task $k was sent SIGTERM" contains "$log" "sigterm task=$k"
  check "requeue: task $k reran with the same SLURM_ARRAY_TASK_ID, SLURM_RESTART_COUNT=1" \
    contains "$log" "start task=$k .* restart=1 "
  check "requeue: task $k resumed from its checkpoint" \
    test "$(sed -n 's/.*restart=1 from_step=\([0-9]*\).*/\1/p' "$log" 2>/dev/null)" -gt 0
  check "requeue: task $k finished" contains "$log" "done task=$k"
  check "requeue: task $k Restarts=1" equals "$(field "${a}_$k" Restarts)" 1
done
check "requeue: the rerun keeps SLURM_JOB_ID" equals \
  "$(grep -c "job=$job0 " "$d/log_0") $(grep -c "job=$job1 " "$d/log_1")" "2 2"
check "preempt: slurmctld logged the preemption of task 1" \
  contains "$QSCOPE_SLURM_DIR/log/slurmctld.log" "preempted JobId=${a}_1"
check "requeue: the afterok merge on the array ran" equals "$(field "$m" JobState)" COMPLETED
check "requeue: merged output whole" test -s "$d/merged"
note "5. requeue and preemption checked"

# --- 6. scancel of a task, then requeue --------------------------------------------------------
d=$WORK/cancel
mkdir -p "$d"
a=$(submit --array=0-1 --requeue --output="$d/%A_%a.out" "$STANDIN" resumable "$d" 3)
m=$(submit --dependency=afterok:"$a" --output="$d/merge.out" "$STANDIN" merge "$d" 2)
wait_file "$d/ckpt_1" 30
sleep 0.5
scancel "${a}_1"
wait_state "${a}_1" CANCELLED 20
check "cancel: the cancelled task is CANCELLED" equals "$(field "${a}_1" JobState)" CANCELLED
scontrol requeue "${a}_1"
check "cancel: scontrol requeue of a cancelled task is accepted" equals "$?" 0
wait_done 60 "$a"
check "cancel: the requeued task reran and finished" contains "$d/log_1" "done task=1"
check "cancel: it reran with the same task id, SLURM_RESTART_COUNT=1" contains "$d/log_1" \
  "start task=1 .* restart=1 "
wait_reason "$m" DependencyNeverSatisfied 10
check "cancel: afterok on the array stays failed after the rerun" equals \
  "$(field "$m" JobState) $(field "$m" Reason)" "PENDING DependencyNeverSatisfied"
# the remedy: point the dependency at the tasks, whose own states are now COMPLETED
scontrol update JobId="$m" Dependency=afterok:"${a}_0":"${a}_1"
wait_done 30 "$m"
check "cancel: after resetting the dependency to the tasks the merge ran" equals \
  "$(field "$m" JobState)" COMPLETED
note "6. cancel and requeue checked"

# --- 7. --no-requeue --------------------------------------------------------------------------
d=$WORK/norequeue
mkdir -p "$d"
a=$(submit --array=0-1 --no-requeue --output="$d/%A_%a.out" "$STANDIN" resumable "$d" 5)
wait_file "$d/ckpt_0" 30 && wait_file "$d/ckpt_1" 30
msg=$(scontrol requeue "${a}_0" 2>&1)
rc=$?
check "no-requeue: scontrol requeue is refused" test "$rc" -ne 0
check "no-requeue: with 'presently disabled'" equals "${msg#*: }" \
  "Requested operation is presently disabled"
u=$(submit --partition=urgent --ntasks=2 --output=/dev/null --wrap true)
wait_done 30 "$a" "$u"
check "no-requeue: a preempted task ends PREEMPTED, not rerun" equals \
  "$(field "${a}_0" JobState) $(grep -c '^start' "$d/log_0")" "PREEMPTED 1"
note "7. --no-requeue checked"

t_end=$(date +%s.%N)
note "all scenarios in $(echo "$t_end - $t_up" | bc) s after the cluster was up"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
