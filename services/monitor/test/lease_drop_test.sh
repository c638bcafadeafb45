#!/usr/bin/env bash
# A participant that falls silent for longer than its lease (5 s, mesh/participant.cpp) is
# dropped by the others, and each says so, naming it: once the watcher reads the peer's samples,
# the peer is frozen (SIGSTOP) until the watcher says it dropped it (30 s at most), then thawed.
# Real DDS on loopback (localhost discovery), without DDS Security.
# Usage: lease_drop_test.sh MONITOR_TEST_PEER
set -uo pipefail
peer=${1:?}
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null; kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT

"$peer" --domain "$domain" --drone drone1 --name frozen --write odometry --rate 10 >"$tmp/frozen.log" 2>&1 &
frozen=$!
pids+=($frozen)
"$peer" --domain "$domain" --drone drone1 --name watcher --read odometry >"$tmp/watcher.log" 2>&1 &
pids+=($!)
# The watcher must know the peer before the freeze (it then has a lease to lose): its first sample.
for _ in $(seq 300); do grep -q "first sample read" "$tmp/watcher.log" && break; sleep 0.1; done
fails=0
if ! grep -q "first sample read" "$tmp/watcher.log"; then
  echo "FAIL: the watcher read no sample of the peer in 30 s"; fails=$((fails + 1))
fi
if grep -q "dropped participant 'drone1/frozen'" "$tmp/watcher.log"; then
  echo "FAIL: the peer was dropped before it was frozen"; fails=$((fails + 1))
fi
kill -STOP "$frozen"
# The lease is 5 s: frozen until the watcher says it dropped the peer (30 s at most).
for _ in $(seq 300); do grep -q "dropped participant 'drone1/frozen'" "$tmp/watcher.log" && break; sleep 0.1; done
kill -CONT "$frozen"
cat "$tmp/watcher.log"
if grep -q "\[warning\] drone1/watcher: dropped participant 'drone1/frozen' ([0-9a-f.]*): its lease expired" "$tmp/watcher.log"; then
  echo "ok: the watcher dropped the frozen peer and named it"
else
  echo "FAIL: no warning naming the frozen peer in the watcher's log"; fails=$((fails + 1))
fi
[ "$fails" -eq 0 ]
