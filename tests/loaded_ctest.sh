#!/usr/bin/env bash
# Runs ctest -j2 RUNS times in a row while another process keeps one core busy (a time-shared
# busy loop, as a compiler or a second user would), and says how many runs passed: the tests
# that judge timing must hold on a loaded 2-core machine, as CI's `ctest -j2` runs them.
#
#   tests/loaded_ctest.sh BUILD_DIR RUNS [ctest arguments...]
#   tests/loaded_ctest.sh build 10 -L "mesh|pipeline|multihost"   # the timing-sensitive tests
#   tests/loaded_ctest.sh build 3                                 # the whole suite
# Exit 0 only when every run passed. Each run's ctest output: BUILD_DIR/loaded_ctest/run_K.log.
set -uo pipefail
build=${1:?usage: loaded_ctest.sh BUILD_DIR RUNS [ctest args...]}
runs=${2:?usage: loaded_ctest.sh BUILD_DIR RUNS [ctest args...]}
shift 2
logs="$build/loaded_ctest"
mkdir -p "$logs"
# The load: one busy loop, time-shared (SCHED_OTHER, nice 0), for as long as the runs take.
bash -c 'while :; do :; done' &
busy=$!
trap 'kill "$busy" 2>/dev/null' EXIT
passed=0
for ((k = 1; k <= runs; k++)); do
  start=$(date +%s)
  if ctest --test-dir "$build" -j2 --output-on-failure "$@" >"$logs/run_$k.log" 2>&1; then
    passed=$((passed + 1))
    verdict=passed
  else
    verdict="FAILED: $(grep -E '^\s+[0-9]+ - ' "$logs/run_$k.log" | sed 's/^ *//' | tr '\n' ';')"
  fi
  echo "loaded_ctest: run $k/$runs $verdict ($(grep -Eo '[0-9]+ tests failed out of [0-9]+' "$logs/run_$k.log" || echo '?'), $(( $(date +%s) - start )) s)"
done
echo "loaded_ctest: $passed of $runs runs passed with one core kept busy"
[ "$passed" -eq "$runs" ]
