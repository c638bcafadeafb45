#!/usr/bin/env bash
# orcamesh_groundtruth_logger over real DDS on loopback (the mesh's localhost mode): with
# orcamesh_sim publishing world/mocap and drone1's orcamesh_pilot its preferred velocity, the
# logger records both into a new database; SIGINT closes it (exit 0); no row is dropped and
# its final counters line (tests/lib/counters.py) says so; the scoring tool reads the database
# back; a second logger refuses to overwrite the file; a logger restarted at once with the
# default name writes a new file (names carry milliseconds and the pid).
set -euo pipefail
logger=$1
sim=$2
pilot=$3
score=$4
scenario=$5
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214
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
counters="$(dirname "$0")/../../../tests/lib/counters.py"
get() { /usr/bin/python3 "$counters" --get "$1" "$out/logger.out"; }
check "final counters line is the logger's last line" 1 1 \
  "$(tail -n1 "$out/logger.out" | grep -c '^counters groundtruth_logger drone1: ')"
check "final line: mocap rows written" 150 100000 "$(get mocap_written)"
check "final line: mocap written = the table's rows" 0 0 \
  "$(( $(get mocap_written) - $(q "SELECT COUNT(*) FROM mocap") ))"
check "final line: mocap written = accepted" 0 0 "$(( $(get mocap_written) - $(get mocap_accepted) ))"
check "final line: velocity rows dropped" 0 0 "$(get velocity_dropped)"
check "final line: mocap rows dropped" 0 0 "$(get mocap_dropped)"
check "final line: failed transactions" 0 0 "$(get transactions_failed)"
check "final line: closing row written" 1 1 "$(get closing_row_written)"
refuse_rc=0
"$logger" --scenario "$scenario" --db "$out/run.db" --domain "$domain" >/dev/null 2>&1 || refuse_rc=$?
check "second logger on the same file refused (exit code)" 1 1 "$refuse_rc"
# Default names: a logger restarted at once (within the same second) starts a new file.
mkdir "$out/restart"
restart_rc=0
for k in 1 2; do
  ( cd "$out/restart" && exec "$logger" --scenario "$scenario" --domain "$domain" ) >"$out/restart$k.out" 2>&1 &
  logger_pid=$!
  for _ in $(seq 100); do grep -q "recording" "$out/restart$k.out" && break; sleep 0.05; done
  kill -INT "$logger_pid"
  wait "$logger_pid" || restart_rc=$?
done
cat "$out/restart1.out" "$out/restart2.out"
check "restarted loggers' exit codes" 0 0 "$restart_rc"
check "restarted loggers' files" 2 2 "$(ls "$out/restart"/groundtruth_*.db | wc -l)"
closed=0
for db in "$out/restart"/groundtruth_*.db; do
  closed=$(( closed + $(sqlite3 "$db" "SELECT COUNT(*) FROM run WHERE key='closed_unix_s'") ))
done
check "restarted loggers' files closed" 2 2 "$closed"
exit $fail
