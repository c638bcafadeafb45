# Sourced by the mesh tests: after a run, nothing of it may be left.
#
#   no_process_left RUN_DIR BUILD_DIR DOMAIN
#       prints "ok: no process of the run is left" and returns 0, or prints "FAIL: ..." with the
#       offending command lines and returns 1. A process is the run's when its command line
#       names RUN_DIR, or names BUILD_DIR/services/ with `--domain DOMAIN`.
#
#   finish_run RUN_DIR LABEL FAILS
#       FAILS 0: removes RUN_DIR, prints "LABEL: all passed" and returns 0; otherwise prints the
#       last 15 lines of every RUN_DIR/*/*.log and "LABEL: FAILS failed; logs kept in RUN_DIR"
#       and returns 1.
no_process_left() {
  local run=$1 build=$2 domain=$3 left
  sleep 1
  left=$(pgrep -af -- "$run" | grep -v pgrep || true)
  left+=$(pgrep -af -- "$build/services/" | grep -v pgrep | grep -E -- "--domain $domain( |$)" || true)
  if [ -n "$left" ]; then
    echo "FAIL: processes of the run are left:"
    echo "$left"
    return 1
  fi
  echo "ok: no process of the run is left"
}

finish_run() {
  local run=$1 label=$2 fails=$3 f
  if [ "$fails" -eq 0 ]; then
    rm -rf "$run"
    echo "$label: all passed"
    return 0
  fi
  for f in "$run"/*/*.log; do
    echo "==== $f (last 15 lines)"
    tail -n 15 "$f"
  done
  echo "$label: $fails failed; logs kept in $run"
  return 1
}
