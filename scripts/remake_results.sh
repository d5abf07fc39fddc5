#!/usr/bin/env bash
# Re-make the results committed in the repo from the current code, with the documented commands:
# the bundled run (assets/default_run), the paper profile's figures and results
# (screenshots/fig*, screenshots/results_paper.md), the learning acceptance copies
# (results/learning), the claims profile's figures and results (screenshots/claims_*,
# screenshots/results_claims.md), the scene screenshots and the remote-display screenshots.
# Usage: scripts/remake_results.sh QSCOPE PAPER_OUT [ACCEPT_DIR] [--only PARTS]
#   QSCOPE     the qscope binary (e.g. build/qscope)
#   PAPER_OUT  the --out of a finished `qscope reproduce --profile paper` (made if missing: hours)
#   ACCEPT_DIR directory with the acceptance runs nfq/, bsf/, bsf-real/ (each `train --seeds 0-4`);
#              made if missing (seeds 0-2 copied from the paper profile's runs, 3-4 trained)
#   PARTS      comma list of: default_run, paper, learning, claims, scenes, remote (default: all)
# CLAIMS_OUT (environment; default PAPER_OUT-claims): the --out of `reproduce --profile claims`.
#   Made if missing: its nfq/bsf/bsf-real seeds 0-2, retraining and slices are the paper
#   profile's (the same settings give the same bits), the rest is computed (hours of CPU).
set -euo pipefail
cd "$(dirname "$0")/.."
[[ $# -ge 2 ]] || { sed -n 2,16p "$0" >&2; exit 2; }
QSCOPE=$(realpath "$1")
PAPER=$2
shift 2
ACCEPT=""
if [[ $# -ge 1 && $1 != --only ]]; then ACCEPT=$1; shift; fi
PARTS=default_run,paper,learning,claims,scenes,remote
if [[ $# -ge 2 && $1 == --only ]]; then PARTS=$2; fi
want() { [[ ",$PARTS," == *",$1,"* ]]; }
step() { printf '\n== %s\n' "$*"; }

if want default_run; then
  step "assets/default_run"
  rm -rf assets/default_run.new
  "$QSCOPE" train --algo bsf-real --iterations 12 --run assets/default_run.new
  "$QSCOPE" retrain --run assets/default_run.new --iterations 0-10 --seeds 6
  rm -rf assets/default_run && mv assets/default_run.new assets/default_run
fi

if want paper; then
  step "paper profile -> screenshots/fig*, screenshots/results_paper.md"
  "$QSCOPE" reproduce --profile paper --out "$PAPER"   # resumes; finds finished stages complete
  rm -f screenshots/fig[1-4]*
  cp "$PAPER"/figures/fig[1-4]* screenshots/
  cp "$PAPER"/results.md screenshots/results_paper.md
  # the same Fig. 3 CSVs drawn by matplotlib at the same size, to compare
  /usr/bin/python3 bench/figures/matplotlib_fig3.py "$PAPER"/figures screenshots/fig3_matplotlib.png
fi

if want learning; then
  step "results/learning (acceptance runs: 5 seeds per algorithm)"
  [[ -n $ACCEPT ]] || { echo "remake_results: learning needs ACCEPT_DIR" >&2; exit 2; }
  for algo in nfq bsf bsf-real; do
    if [[ ! -f $ACCEPT/$algo/study.csv ]]; then
      # seeds 0-2 are the paper profile's runs (same seeds, same settings); 3-4 are trained here
      "$QSCOPE" train --algo "$algo" --iterations 100 --seeds 3-4 --run "$ACCEPT/part_$algo" --resume
      "$QSCOPE" merge --out "$ACCEPT/$algo" "$PAPER/runs/$algo" "$ACCEPT/part_$algo"
    fi
    rm -rf "results/learning/$algo" && mkdir -p "results/learning/$algo"
    cp "$ACCEPT/$algo/study.csv" "results/learning/$algo/"
    for run in "$ACCEPT/$algo"/seed_*; do
      cp "$run/metrics.csv" "results/learning/$algo/$(basename "$run")_metrics.csv"
    done
  done
  cp "$PAPER/runs/bsf-real/seed_0000/retrain.csv" results/learning/bsf-real/seed_0000_retrain.csv
fi

if want claims; then
  CLAIMS=${CLAIMS_OUT:-$PAPER-claims}
  step "claims profile ($CLAIMS) -> screenshots/claims_*, screenshots/results_claims.md"
  if [[ ! -d $CLAIMS/runs ]]; then
    for algo in nfq bsf bsf-real; do
      mkdir -p "$CLAIMS/runs/$algo"
      cp -a "$PAPER"/runs/$algo/seed_000[0-2] "$CLAIMS/runs/$algo/"
    done
    cp -a "$PAPER/data" "$CLAIMS/data"
  fi
  "$QSCOPE" reproduce --profile claims --out "$CLAIMS"   # resumes; finds finished stages complete
  rm -f screenshots/claims_*
  cp "$CLAIMS"/figures/claims_* screenshots/
  cp "$CLAIMS"/results.md screenshots/results_claims.md
fi

if want scenes; then
  step "scene screenshots"
  "$QSCOPE" shot --scene assets/scenes/gallery.json --out screenshots
  "$QSCOPE" shot --scene assets/scenes/qslice.json --out screenshots
  QSCOPE_DEFAULT_RUN=$PWD/assets/default_run \
    "$QSCOPE" shot --scene screenshots/explorer_scenes.json --out screenshots
fi

if want remote; then
  step "remote-display screenshots (Chromium through our page)"
  node tests/serve/browser_test.mjs --qscope "$QSCOPE" --screenshots screenshots
fi
echo "remake_results: done ($PARTS)"
