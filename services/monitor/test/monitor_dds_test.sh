#!/usr/bin/env bash
# orcamesh_monitor over real DDS on loopback (localhost discovery) against real processes:
#  1. a clean two-drone mesh: the isolation check passes, the report lists who reads whom,
#     and the measured rates are the peers' rates within 10 %;
#  2. a rogue reader of drone2 on drone1's topic: the check exits 3 naming the pair;
#  3. the same rogue reader in discovery-server mode (needs network namespaces; skipped with a
#     message otherwise): the monitor, a super client, still sees it;
#  4. a writer no reader of the monitor can match (it offers a 5 s lease, the monitor asks 1 s):
#     the window waits --settle-max for it, the report names the reader short of its writer, and
#     the topic beside it is measured as usual.
# Usage: monitor_dds_test.sh ORCAMESH_MONITOR MONITOR_TEST_PEER
set -uo pipefail
monitor=${1:?}
peer=${2:?}
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214  # four domains, each held: the peers, an empty one, the server one, the unmatched one
main_domain=$domain; dds_domain_take 180 214; empty_domain=$domain; dds_domain_take 180 214; server_domain=$domain
dds_domain_take 180 214; unmatched_domain=$domain; domain=$main_domain
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fails=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
start() { "$peer" --domain "$domain" "$@" >>"$tmp/peers.log" 2>&1 & pids+=($!); }

start --drone drone1 --name avoidance --write cmd_velocity --read preferred_velocity --rate 50
start --drone drone1 --name pilot --write preferred_velocity --rate 20
start --drone drone2 --name avoidance --write cmd_velocity --read preferred_velocity --rate 50

"$monitor" --domain "$domain" --once --warmup 2 --duration 4 --check-isolation --json "$tmp/report.json" \
  --expect cmd_velocity=50 --expect preferred_velocity=20 >"$tmp/out.txt" 2>&1
rc=$?
cat "$tmp/out.txt"
check "clean mesh: monitor exits 0 (isolation and rates ok), rc $rc" [ "$rc" -eq 0 ]
check "report says isolation ok over 2 control-path participants" python3 - "$tmp/report.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
iso = j["isolation"]
assert iso["ok"] and iso["control_participants"] == 2, iso
t = {x["topic"]: x for x in j["topics"]}
pv = t["rt/drone1/preferred_velocity"]
assert pv["writers"] == ["drone1/pilot"] and "drone1/avoidance" in pv["readers"], pv
assert "drone2/avoidance" not in pv["readers"], pv
assert t["rt/drone2/cmd_velocity"]["writers"] == ["drone2/avoidance"], t["rt/drone2/cmd_velocity"]
for name in ("rt/drone1/cmd_velocity", "rt/drone2/cmd_velocity"):
    assert abs(t[name]["rate_hz"] - 50) <= 5, (name, t[name]["rate_hz"])
    assert t[name]["latency_ms"]["median"] is not None and t[name]["latency_ms"]["median"] < 1000
    assert t[name]["writers_alive"] == 1, t[name]  # a 50 Hz writer: a sample within the 1 s lease
    assert t[name]["writers_lost"] == 0, t[name]    # 20 ms apart: no gap near the lease
hosts = {p["name"]: p["host"] for p in j["participants"]}
assert hosts["drone1/pilot"], hosts
PY

# Nothing of drone2 may read drone1: a rogue estimator of drone2 subscribes to drone1's commands.
start --drone drone2 --name estimator --read cmd_velocity --read-ns drone1 --rate 10
"$monitor" --domain "$domain" --check-isolation --duration 3 --no-subscribe >"$tmp/iso.txt" 2>&1
rc=$?
cat "$tmp/iso.txt"
check "rogue cross-drone reader: check exits 3 (rc $rc)" [ "$rc" -eq 3 ]
check "... naming reader, topic and writer" \
  grep -q "drone2/estimator.* reads rt/drone1/cmd_velocity from drone1/avoidance" "$tmp/iso.txt"

# With no control-path participant at all there is nothing to prove: not a pass.
"$monitor" --domain "$empty_domain" --check-isolation --duration 2 --no-subscribe >"$tmp/empty.txt" 2>&1
rc=$?
check "empty mesh: check exits 3 with 'nothing to check' (rc $rc)" bash -c "[ $rc -eq 3 ] && grep -q 'NOTHING TO CHECK' '$tmp/empty.txt'"

# 3. Discovery-server mode (the compose default), in a loopback-only network namespace of its
# own: the monitor is a SUPER_CLIENT there, so it learns endpoints that match none of its own
# (--no-subscribe: it reads only mesh/stats) and still finds the rogue cross-drone reader.
ns="om_mon_$$"
if ip netns add "$ns" 2>/dev/null && ip -n "$ns" link set lo up 2>/dev/null; then
  port=$((13000 + $$ % 5000))
  sdomain=$server_domain
  srv=(--discovery server --discovery-server "127.0.0.1:$port" --transport udp)
  ip netns exec "$ns" fast-discovery-server -i 0 -l 127.0.0.1 -p "$port" >"$tmp/server.log" 2>&1 & spid=$!
  sstart() { ip netns exec "$ns" "$peer" --domain "$sdomain" "${srv[@]}" "$@" >>"$tmp/speers.log" 2>&1 & pids+=($!); }
  sstart --drone drone1 --name avoidance --write cmd_velocity --read preferred_velocity --rate 50
  sstart --drone drone1 --name pilot --write preferred_velocity --rate 20
  sstart --drone drone2 --name estimator --read cmd_velocity --read-ns drone1 --rate 10
  ip netns exec "$ns" "$monitor" --domain "$sdomain" "${srv[@]}" --check-isolation --duration 4 --no-subscribe \
    >"$tmp/srv_iso.txt" 2>&1
  rc=$?
  cat "$tmp/srv_iso.txt"
  check "server mode: the monitor sees the rogue reader of two ordinary clients (rc $rc, want 3)" [ "$rc" -eq 3 ]
  check "... naming reader, topic and writer" \
    grep -q "drone2/estimator.* reads rt/drone1/cmd_velocity from drone1/avoidance" "$tmp/srv_iso.txt"
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  pids=()
  kill -TERM "$spid" 2>/dev/null; wait "$spid" 2>/dev/null
  ip netns del "$ns"
else
  ip netns del "$ns" 2>/dev/null
  echo "SKIPPED (not counted as passed): server-mode part, network namespaces unavailable here"
fi

# 4. A reader that never matches its writer (with DDS Security a reader-writer pair whose key
# material was lost never matches; here a lease the monitor's reader cannot accept).
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
pids=()
udomain=$unmatched_domain
ustart() { "$peer" --domain "$udomain" "$@" >>"$tmp/upeers.log" 2>&1 & pids+=($!); }
ustart --drone drone1 --name pilot --write preferred_velocity --rate 20
ustart --drone drone3 --name avoidance --write cmd_velocity --rate 20 --writer-lease 5
for _ in $(seq 100); do [ "$(grep -c ' up$' "$tmp/upeers.log" 2>/dev/null)" -ge 2 ] && break; sleep 0.1; done
"$monitor" --domain "$udomain" --once --warmup 3 --settle-max 8 --duration 4 --json "$tmp/unmatched.json" \
  --expect preferred_velocity=20 >"$tmp/unmatched.txt" 2>"$tmp/unmatched.err"
rc=$?
cat "$tmp/unmatched.txt" "$tmp/unmatched.err"
check "unmatchable writer: the measured topic's rate holds (rc $rc)" [ "$rc" -eq 0 ]
check "... that reader matched none, took nothing; the other reader matched its writer" \
  python3 - "$tmp/unmatched.json" <<'PY'
import json, sys
t = {x["topic"]: x for x in json.load(open(sys.argv[1]))["topics"]}
bad, good = t["rt/drone3/cmd_velocity"], t["rt/drone1/preferred_velocity"]
assert bad["reader_matched"] == 0 and bad.get("samples", 0) == 0, bad
assert good["reader_matched"] == 1 and abs(good["rate_hz"] - 20) <= 2, good
PY
check "... the text report names it, the window waited its --settle-max 8 s and said so" bash -c "
  grep -q 'reader of rt/drone3/cmd_velocity: matches 0 of its 1 writer$' '$tmp/unmatched.txt' &&
  ! grep -q 'reader of rt/drone1/preferred_velocity' '$tmp/unmatched.txt' &&
  grep -q 'the window starts [0-9]*[.][0-9] s after the warm-up, once the readers had had 8 s more to match' '$tmp/unmatched.err'"

[ "$fails" -eq 0 ] && echo "monitor dds test: all passed" || echo "monitor dds test: $fails failed"
[ "$fails" -eq 0 ]
