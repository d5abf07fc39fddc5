#!/usr/bin/env bash
# A stand-in for a sharded study under Slurm (no qscope): what a cluster plan relies on, in
# miniature. Used by test_slurm_local.sh and measure_slurm_local.sh.
#
#   standin_job.sh record DIR          write this process's Slurm variables to DIR/env_*
#   standin_job.sh part DIR            shard K of N from the array variables: DIR/part_K
#   standin_job.sh resumable DIR S     S seconds of work in 0.1 s steps, checkpointed in
#                                      DIR/ckpt_K, resumed after requeue; then DIR/part_K
#   standin_job.sh fail-odd DIR        part, but odd array tasks exit 3 first
#   standin_job.sh merge DIR N         check DIR/part_0..N-1 form the whole, write DIR/merged
#   standin_job.sh final DIR           sum of DIR/merged into DIR/final
#
# The "study" is the items 0..kItems-1; shard K of N owns the items i with i % N == K and
# writes i*i for each. merge checks every item is there exactly once.
set -euo pipefail
readonly kItems=24
mode=$1
dir=$2

# shard index and count from a job array: K = (ID - MIN) / STEP, N = COUNT
shard_index() { echo $(((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP)); }

write_part() {
  local k n i
  k=$(shard_index)
  n=$SLURM_ARRAY_TASK_COUNT
  for ((i = k; i < kItems; i += n)); do echo "$i $((i * i))"; done >"$dir/part_$k.tmp"
  mv "$dir/part_$k.tmp" "$dir/part_$k"  # atomic: a part exists whole or not at all
}

case "$mode" in
  record)
    # one file per array task and, inside srun, per step task
    name="env_${SLURM_ARRAY_JOB_ID:-none}_${SLURM_ARRAY_TASK_ID:-none}"
    [ -n "${SLURM_STEP_ID:-}" ] && name="${name}_step${SLURM_PROCID}"
    env | grep -E '^SLURM_' | sort >"$dir/$name"
    echo "recorded $name"
    ;;
  part)
    write_part
    ;;
  fail-odd)
    if [ $((SLURM_ARRAY_TASK_ID % 2)) -eq 1 ]; then
      echo "task $SLURM_ARRAY_TASK_ID fails on purpose" >&2
      exit 3
    fi
    write_part
    ;;
  resumable)
    seconds=$3
    k=$(shard_index)
    log=$dir/log_$k
    ckpt=$dir/ckpt_$k
    step=0
    [ -f "$ckpt" ] && step=$(cat "$ckpt")
    echo "start task=$SLURM_ARRAY_TASK_ID job=$SLURM_JOB_ID" \
      "restart=${SLURM_RESTART_COUNT:-0} from_step=$step" >>"$log"
    trap 'echo "sigterm task=$SLURM_ARRAY_TASK_ID at_step=$step" >>"$log"; exit 143' TERM
    while [ "$step" -lt $((seconds * 10)) ]; do
      sleep 0.1 &
      wait $!  # wait is interruptible, so SIGTERM is handled at once
      step=$((step + 1))
      echo "$step" >"$ckpt.tmp"
      mv "$ckpt.tmp" "$ckpt"
    done
    write_part
    echo "done task=$SLURM_ARRAY_TASK_ID" >>"$log"
    ;;
  merge)
    n=$3
    for ((k = 0; k < n; k++)); do
      [ -f "$dir/part_$k" ] || {
        echo "merge: part_$k missing" >&2
        exit 1
      }
    done
    cat "$dir"/part_* | sort -n >"$dir/merged.tmp"
    seq 0 $((kItems - 1)) | awk '{ print $1, $1 * $1 }' | cmp -s - "$dir/merged.tmp" || {
      echo "merge: parts do not form items 0..$((kItems - 1)) exactly once" >&2
      exit 1
    }
    mv "$dir/merged.tmp" "$dir/merged"
    ;;
  final)
    awk '{ s += $2 } END { print s }' "$dir/merged" >"$dir/final"
    ;;
  *)
    echo "standin_job.sh: unknown mode '$mode'" >&2
    exit 2
    ;;
esac
