#!/usr/bin/env bash
# Runs every libFuzzer harness of a fuzz build on a copy of its committed seed corpus.
#
#   tests/fuzz/run-fuzzers.sh BUILD_DIR SECONDS_EACH [HARNESS...]
#
# BUILD_DIR: a build configured with -DORCAMESH_FUZZ=ON (target orcamesh_fuzzers built).
# SECONDS_EACH: libFuzzer's -max_total_time per harness (0: no limit, with FUZZ_ARGS=-runs=N).
# HARNESS: names (fuzz_scenario ...) to run only those; default every fuzz_* of BUILD_DIR.
# Environment:
#   FUZZ_JOBS=N     harnesses run side by side (default 1; each is one libFuzzer process, -jobs 1)
#   FUZZ_ARGS="..." more libFuzzer flags, e.g. "-runs=1000000"
#   FUZZ_OUT=DIR    logs, working corpora and crash artifacts (default BUILD_DIR/fuzz-out)
#   FUZZ_TIMEOUT=S  one input slower than S seconds of wall time is a finding (default 30; a
#                   loaded or niced machine needs more)
#
# Prints one line per harness (executions, crash artifacts, exit status) and exits 1 when any
# harness crashed (a crash, leak, timeout or OOM artifact, or a non-zero exit). The committed
# corpus is never modified; to keep new inputs, merge them by hand (README.md).
set -euo pipefail

if [ $# -lt 2 ]; then
  sed -n '2,18p' "$0" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
seconds=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
out=${FUZZ_OUT:-$build/fuzz-out}
jobs=${FUZZ_JOBS:-1}
read -r -a extra <<<"${FUZZ_ARGS:-}"

if [ $# -gt 0 ]; then
  harnesses=("$@")
else
  harnesses=()
  for f in "$build"/tests/fuzz/fuzz_*; do
    name=$(basename "$f")
    [ -x "$f" ] && [ -d "$here/corpus/$name" ] && harnesses+=("$name")
  done
fi
if [ ${#harnesses[@]} -eq 0 ]; then
  echo "run-fuzzers: no harnesses in $build/tests/fuzz (configure with -DORCAMESH_FUZZ=ON and build orcamesh_fuzzers)" >&2
  exit 2
fi

# One harness: a fresh copy of its corpus, libFuzzer with artifacts in its own folder, and a
# summary line "name execs crashes status seconds" in $out/<name>/summary.
run_one() {
  local name=$1 bin="$build/tests/fuzz/$1" dir="$out/$1"
  rm -rf "$dir"
  mkdir -p "$dir/corpus" "$dir/artifacts"
  if [ ! -x "$bin" ] || [ ! -d "$here/corpus/$name" ]; then
    echo "$name 0 0 missing 0" >"$dir/summary"
    return
  fi
  cp -r "$here/corpus/$name/." "$dir/corpus/"
  local start status=0
  start=$(date +%s)
  "$bin" -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-30}" -rss_limit_mb=2048 -print_final_stats=1 \
         -artifact_prefix="$dir/artifacts/" "${extra[@]}" "$dir/corpus" >"$dir/log" 2>&1 || status=$?
  local execs crashes
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -1)
  crashes=$(find "$dir/artifacts" -type f | wc -l)
  echo "$name ${execs:-0} $crashes $status $(( $(date +%s) - start ))" >"$dir/summary"
}

mkdir -p "$out"
running=0
for name in "${harnesses[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  run_one "$name" &
  running=$((running + 1))
done
wait

failed=0
printf '%-24s %12s %8s %6s %6s\n' harness executions crashes exit seconds
for name in "${harnesses[@]}"; do
  read -r n execs crashes status secs <"$out/$name/summary"
  printf '%-24s %12s %8s %6s %6s\n' "$n" "$execs" "$crashes" "$status" "$secs"
  if [ "$status" != 0 ] || [ "$crashes" != 0 ]; then
    failed=1
    echo "  $name: log $out/$name/log" >&2
    find "$out/$name/artifacts" -type f -printf '  %p\n' >&2
    grep -m3 -E 'ERROR: |SUMMARY: |terminate called|what\(\)' "$out/$name/log" | sed 's/^/    /' >&2 || true
  fi
done
exit "$failed"
