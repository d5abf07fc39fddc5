#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz) with clang into build-fuzz/ and runs each from the
# shipped seeds: QSCOPE_FUZZ_SECONDS each through ctest (label fuzz), or with --runs N each for N
# executions (the long run for README; nice -n 10 on a shared machine). New inputs go to
# build-fuzz/tests/fuzz/corpus/, never into the source tree.
# Usage: scripts/fuzz.sh [--runs N]
set -euo pipefail
# the run-directory harness writes two files per input: on tmpfs it runs ~4x faster
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
cd "$(dirname "$0")/.."
runs=""
if [ "${1:-}" = "--runs" ]; then runs=$2; fi
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DQSCOPE_FUZZ=ON -DQSCOPE_GUI=OFF -DQSCOPE_BUILD_TESTS=OFF \
  -DQSCOPE_BUILD_BENCH=OFF -DQSCOPE_FUZZ_SECONDS="${QSCOPE_FUZZ_SECONDS:-30}" \
  ${CCACHE:+-DCMAKE_CXX_COMPILER_LAUNCHER=ccache} >/dev/null
cmake --build build-fuzz -j"${JOBS:-2}" --target qscope_fuzzers
if [ -z "$runs" ]; then
  (cd build-fuzz && ctest -L fuzz --output-on-failure)
  exit
fi
f=build-fuzz/tests/fuzz
run_long() {  # run_long NAME SEED_DIRS...: N executions, the last lines of libFuzzer's report
  local name=$1
  shift
  echo "== $name: $runs runs"
  nice -n 10 "$f/$name" -runs="$runs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    "$f/corpus/$name" "$@" 2>&1 | grep -E "^(stat::|Done|==[0-9]+==|SUMMARY)|invariant" || true
}
run_long fuzz_npy -max_len=4096 assets/default_run/iterations/0000 assets/default_run/dataset
run_long fuzz_run_dir "$f/seeds/run_dir"
run_long fuzz_scene assets/scenes tests/app/data
run_long fuzz_web_front tests/fuzz/seeds/web_front
