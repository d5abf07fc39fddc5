#!/usr/bin/env bash
# Sets everything up and runs the main job into out/: the true-Q slices of the paper's two
# simple policies (Fig. 4 data) and their policy evaluations.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p out
build/qscope slice --policy left --sweep theta --points 10000 --out out/qslice_left.csv
build/qscope slice --policy anti-angle --sweep theta --points 10000 --out out/qslice_antiangle.csv
build/qscope slice --policy anti-angle --epsilon 0.05 --samples 100 --points 2000 --out out/qslice_antiangle_eps0.05.csv
build/qscope eval --policy left | tee out/eval_left.txt
build/qscope eval --policy anti-angle | tee out/eval_antiangle.txt
build/qscope dataset --seed 0 --size 20000 --out out/dataset
echo "demo: outputs in out/"
