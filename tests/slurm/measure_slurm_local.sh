#!/usr/bin/env bash
# Timings of the local single-node Slurm (scripts/slurm_local.sh), with the stand-in job:
# cluster start and stop, submit-to-start latency of one job, a 4-task array of `true` end to
# end, and the stand-in pipeline (4-task array -> merge -> final, chained by afterok). Each over
# R repeats on a fresh cluster; prints every figure and the medians, and the CPU time the
# daemons used. Needs root and the Slurm packages.
# Usage: tests/slurm/measure_slurm_local.sh [R]   (default 5)
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
SLURM_LOCAL=$HERE/../../scripts/slurm_local.sh
STANDIN=$HERE/standin_job.sh
REPEATS=${1:-5}
WORK=$(mktemp -d /tmp/qscope-slurm-measure.XXXXXX)
chmod 0755 "$WORK"  # the munge socket below must be reachable by every user
export QSCOPE_SLURM_DIR=$WORK/cluster QSCOPE_SLURM_PORT=${QSCOPE_SLURM_PORT:-26917}
export SLURM_CONF=$QSCOPE_SLURM_DIR/etc/slurm.conf
trap '"$SLURM_LOCAL" stop >/dev/null 2>&1; rm -rf "$WORK"' EXIT

now() { date +%s.%N; }
sub() { echo "$1 - $2" | bc; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
wait_done() {  # until squeue lists none of the jobs (60 s at most)
  local t0=$SECONDS
  while [ -n "$(squeue --noheader --jobs="$1" 2>/dev/null)" ]; do
    [ $((SECONDS - t0)) -lt 60 ] || {
      echo "timeout waiting for $1" >&2
      exit 1
    }
    sleep 0.05
  done
}
cpu_seconds() {  # utime + stime of the cluster's daemons, in seconds
  local f pid total=0
  for f in "$QSCOPE_SLURM_DIR"/run/slurmctld.pid "$QSCOPE_SLURM_DIR"/run/slurmd.pid \
    "$QSCOPE_SLURM_DIR"/munge/munged.pid; do
    pid=$(cat "$f")
    total=$((total + $(awk '{ print $14 + $15 }' "/proc/$pid/stat")))
  done
  echo "scale=2; $total / $(getconf CLK_TCK)" | bc
}

declare -A series
record() { series[$1]="${series[$1]:-} $2"; }
for ((r = 1; r <= REPEATS; r++)); do
  rm -rf "$QSCOPE_SLURM_DIR"
  t0=$(now)
  "$SLURM_LOCAL" start >/dev/null
  record start_s "$(sub "$(now)" "$t0")"
  d=$WORK/run$r
  mkdir -p "$d"
  for i in 1 2 3; do
    t0=$(now)
    sbatch --quiet --output=/dev/null --wrap "date +%s.%N > $d/lat$i"
    until [ -s "$d/lat$i" ]; do sleep 0.01; done
    record submit_to_start_s "$(sub "$(cat "$d/lat$i")" "$t0")"
    while [ -n "$(squeue --noheader)" ]; do sleep 0.05; done
  done
  t0=$(now)
  a=$(sbatch --parsable --array=0-3 --output=/dev/null --wrap true)
  wait_done "$a"
  t=$(sub "$(now)" "$t0")
  record array4_true_s "$t"
  record per_task_s "$(echo "scale=3; $t / 4" | bc)"
  t0=$(now)
  a=$(sbatch --parsable --array=0-3 --output=/dev/null "$STANDIN" part "$d")
  m=$(sbatch --parsable --dependency=afterok:"$a" --output=/dev/null "$STANDIN" merge "$d" 4)
  f=$(sbatch --parsable --dependency=afterok:"$m" --output=/dev/null "$STANDIN" final "$d")
  wait_done "$a,$m,$f"
  record pipeline_s "$(sub "$(now)" "$t0")"
  [ "$(cat "$d/final")" = 4324 ] || {
    echo "pipeline gave a wrong result" >&2
    exit 1
  }
  record daemon_cpu_s "$(cpu_seconds)"
  t0=$(now)
  "$SLURM_LOCAL" stop >/dev/null
  record stop_s "$(sub "$(now)" "$t0")"
done

echo "local single-node Slurm ($(nproc) CPUs, $(sinfo --version)), $REPEATS repeats"
printf '%-20s %8s   %s\n' figure median values
for k in start_s submit_to_start_s array4_true_s per_task_s pipeline_s stop_s daemon_cpu_s; do
  # shellcheck disable=SC2086
  printf '%-20s %8.2f   %s\n' "$k" "$(printf '%s\n' ${series[$k]} | median)" "${series[$k]}"
done
