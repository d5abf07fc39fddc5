#!/usr/bin/env bash
# Whole-process comparison: qscope vs the numpy peer on a 200,000-point anti-angle theta slice
# (both first actions, K = 1000). Prints each run's wall time and the medians and their ratio.
# Usage: bench/compare_numpy.sh [runs=5] [points=200000]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-5}
points=${2:-200000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
time_cmd() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N); awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.3f\n", b - a}'; }
for i in $(seq "$runs"); do
  time_cmd build/qscope slice --policy anti-angle --points "$points" --out "$tmp/q.csv" >> "$tmp/qscope.txt"
  time_cmd /usr/bin/python3 bench/numpy_slice_peer.py --points "$points" --out "$tmp/n.csv" >> "$tmp/numpy.txt"
done
q=$(median < "$tmp/qscope.txt")
n=$(median < "$tmp/numpy.txt")
# the two outputs agree (same equations; numpy's ** and products may differ in the last bits)
/usr/bin/python3 - "$tmp/q.csv" "$tmp/n.csv" <<'PY'
import sys, numpy as np
a = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
b = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1)
print(f"max |qscope - numpy| = {np.abs(a - b).max():.3g}")
PY
printf "qscope runs (s): %s\n" "$(tr '\n' ' ' < "$tmp/qscope.txt")"
printf "numpy  runs (s): %s\n" "$(tr '\n' ' ' < "$tmp/numpy.txt")"
awk -v q="$q" -v n="$n" 'BEGIN {printf "median qscope %.3f s, numpy %.3f s, ratio %.1fx\n", q, n, n / q}'
