#!/usr/bin/env bash
# Sets everything up and runs the main job: `qscope reproduce` (default profile quick, about
# 10 minutes on 2 cores) into out/<profile>/: the paper's figures under figures/, the numbers
# in results.md. Usage: scripts/reproduce.sh [quick|paper]. Interrupted? Run it again: it resumes.
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:-quick}
scripts/setup.sh
build/qscope reproduce --profile "$profile" --out "out/$profile"
echo "reproduce: figures in out/$profile/figures, numbers in out/$profile/results.md"
