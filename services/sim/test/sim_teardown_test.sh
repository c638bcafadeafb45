#!/usr/bin/env bash
# Regression test: orcamesh_sim ends by itself at the end of its scenario, every time, while a
# peer floods cmd_velocity for both drones and reads images/odometry slowly (issue: about one
# run in eight hung after the loop, printed no final line and ignored SIGTERM; cause: the
# command slots written by the cmd_velocity handlers were freed before the readers).
# Each run must exit 0 with its final "sim_time_s=" line. A run still alive after 30 s is a
# hang (a real run here takes about 2 s); the bound is a hang detector, not a speed check.
set -euo pipefail
sim=$1
peer=$2
scenario=$3
runs=${4:-12}
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214
out=$(mktemp -d)
trap 'kill -9 ${sim_pid:-0} ${peer_pid:-0} 2>/dev/null || true; rm -rf "$out"' EXIT

"$peer" --drones drone1 drone2 --domain "$domain" >"$out/peer.out" 2>"$out/peer.err" &
peer_pid=$!
fail=0
for i in $(seq 1 "$runs"); do
  # MALLOC_PERTURB_ fills freed memory with garbage, so a use after free (the cause of the
  # hang: a handler locking a freed mutex) hangs at once instead of only now and then.
  MALLOC_PERTURB_=${MALLOC_PERTURB_:-165} "$sim" --scenario "$scenario" --duration 1.5 --domain "$domain" \
    >"$out/sim.out" 2>"$out/sim.err" &
  sim_pid=$!
  waited=0
  while kill -0 "$sim_pid" 2>/dev/null && [ "$waited" -lt 300 ]; do sleep 0.1; waited=$((waited + 1)); done
  if kill -0 "$sim_pid" 2>/dev/null; then
    echo "FAIL run $i: sim still running 30 s after start (hang); SIGTERM then SIGKILL"
    kill -TERM "$sim_pid" 2>/dev/null || true; sleep 2; kill -9 "$sim_pid" 2>/dev/null || true
    wait "$sim_pid" 2>/dev/null || true
    fail=1; continue
  fi
  rc=0; wait "$sim_pid" || rc=$?
  if [ "$rc" -ne 0 ]; then echo "FAIL run $i: exit code $rc"; cat "$out/sim.err"; fail=1; continue; fi
  if ! grep -q '^sim_time_s=1.5' "$out/sim.out"; then echo "FAIL run $i: no final line"; cat "$out/sim.out"; fail=1; continue; fi
  echo "ok   run $i: exit 0, $(grep '^sim_time_s=' "$out/sim.out")"
done
kill -INT "$peer_pid"; peer_rc=0; wait "$peer_pid" || peer_rc=$?
cat "$out/peer.out"
[ "$peer_rc" -eq 0 ] || { echo "FAIL flood peer exit code $peer_rc"; fail=1; }
grep -q '^flood_written=[1-9]' "$out/peer.out" || { echo "FAIL the peer wrote no commands"; fail=1; }
exit $fail
