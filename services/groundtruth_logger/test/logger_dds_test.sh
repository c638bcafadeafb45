#!/usr/bin/env bash
# orcamesh_groundtruth_logger over real DDS on loopback (the mesh's localhost mode): with
# orcamesh_sim publishing world/mocap and drone1's orcamesh_pilot its preferred velocity, the
# logger records both into a new database; SIGINT closes it (exit 0); no row is dropped; the
# scoring tool reads the database back; a second logger refuses to overwrite the file.
set -euo pipefail
logger=$1
sim=$2
pilot=$3
score=$4
scenario=$5
domain=$(( 100 + RANDOM % 100 ))
out=$(mktemp -d)
trap 'kill -9 ${sim_pid:-0} ${pilot_pid:-0} ${logger_pid:-0} 2>/dev/null || true; rm -rf "$out"' EXIT

"$logger" --scenario "$scenario" --db "$out/run.db" --notes "logger_dds_test" --domain "$domain" \
  >"$out/logger.out" 2>"$out/logger.err" &
logger_pid=$!
"$sim" --scenario "$scenario" --duration 0 --domain "$domain" >"$out/sim.out" 2>"$out/sim.err" &
sim_pid=$!
"$pilot" --scenario "$scenario" --drone drone1 --rate 20 --domain "$domain" >"$out/pilot.out" 2>"$out/pilot.err" &
pilot_pid=$!
sleep 5
kill -INT "$logger_pid"
logger_rc=0
wait "$logger_pid" || logger_rc=$?
kill -INT "$sim_pid" "$pilot_pid"
wait "$sim_pid" || true
wait "$pilot_pid" || true
cat "$out/logger.out" "$out/logger.err"

fail=0
source "$(dirname "$0")/../../../tests/lib/range_check.sh"
q() { sqlite3 "$out/run.db" "$1"; }
check "logger exit code" 0 0 "$logger_rc"
# About 3 s of 100 Hz mocap for each of the scenario's drones reached the logger.
check "mocap rows of drone1" 150 100000 "$(q "SELECT COUNT(*) FROM mocap WHERE drone='drone1'")"
check "preferred velocity rows of drone1" 20 100000 "$(q "SELECT COUNT(*) FROM velocity WHERE drone='drone1' AND kind='preferred'")"
check "rows dropped" 0 0 "$(q "SELECT COALESCE(SUM(dropped), 0) FROM drops")"
check "drones in metadata" 2 100 "$(q "SELECT COUNT(*) FROM drone")"
check "run closed" 1 1 "$(q "SELECT COUNT(*) FROM run WHERE key='closed_unix_s'")"
check "scoring tool exit code" 0 0 "$("$score" "$out/run.db" >"$out/score.out" 2>&1; echo $?)"
check "mocap table in the score's drop report" 1 1 "$(grep -c '^| mocap |' "$out/score.out")"
refuse_rc=0
"$logger" --scenario "$scenario" --db "$out/run.db" --domain "$domain" >/dev/null 2>&1 || refuse_rc=$?
check "second logger on the same file refused (exit code)" 1 1 "$refuse_rc"
exit $fail
