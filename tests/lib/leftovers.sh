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

# services_ended_cleanly RUN_DIR
#     every process the launchers of RUN_DIR started (RUN_DIR/*/launcher.log) ended with exit
#     code 0 or by the stop's signal, none by a crash signal (SIGSEGV, SIGABRT, SIGBUS, SIGILL,
#     SIGFPE), and no log of the run holds a sanitizer's report (AddressSanitizer,
#     LeakSanitizer, UndefinedBehaviorSanitizer: a build with ORCAMESH_SANITIZE ends the process
#     non-zero on its first finding, common/cmake/sanitizer_defaults.cpp). Prints "ok: ..." and
#     returns 0, or prints "FAIL: ..." with the offending lines and returns 1.
services_ended_cleanly() {
  local run=$1 bad reports
  bad=$(grep -h -E ": (exit code [1-9][0-9]*|signal (4|6|7|8|11) )" "$run"/*/launcher.log 2>/dev/null || true)
  reports=$(grep -l -r -E "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error: |SUMMARY: UndefinedBehaviorSanitizer" "$run" 2>/dev/null || true)
  if [ -n "$bad" ] || [ -n "$reports" ]; then
    [ -n "$bad" ] && { echo "FAIL: processes of the run ended badly:"; echo "$bad"; }
    [ -n "$reports" ] && { echo "FAIL: sanitizer reports in:"; echo "$reports"; }
    return 1
  fi
  echo "ok: every process of the run ended cleanly, no sanitizer report"
}
