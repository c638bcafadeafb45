#!/usr/bin/env bash
# orcamesh_estimator's reactions to lost inputs, over real DDS on loopback, against a peer that
# plays detector and flight controller (estimator_test_peer.cpp; phases there). Its parameters
# come from hover_pair.yaml (camera 640x360, 92 deg, 0.16 m ahead; 0.2 m tags on 0.25 m cubes),
# as in the trial runner:
#   A: tracked at 3 m (+ hull offset and camera offset along world x)
#   B: odometry lost -> no relative_states at all (avoidance's deadline then makes it hover)
#   C: odometry back -> states again
#   D: detections lost -> states keep coming, drone2 coasts, and is dropped after drop_after_s
# STATES_ON (4th argument, default inputs) is the estimator's --states-on: inputs publishes after
# every frame and odometry sample (30 + 60 Hz), frames after every frame only (30 Hz), and on
# odometry while no frame came within three frame periods (D: 60 Hz again).
set -euo pipefail
estimator=$1
peer=$2
scenario=$3
states_on=${4:-inputs}
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214
out=$(mktemp -d)
trap 'kill -9 ${est_pid:-0} 2>/dev/null || true; rm -rf "$out"' EXIT

"$estimator" --scenario "$scenario" --drone drone1 --domain "$domain" --states-on "$states_on" >"$out/est.out" 2>"$out/est.err" &
est_pid=$!
"$peer" --domain "$domain" >"$out/peer.out" 2>"$out/peer.err"
kill -TERM "$est_pid"
est_rc=0
wait "$est_pid" || est_rc=$?
cat "$out/peer.out" "$out/est.out" "$out/est.err"
fail=0
source "$(dirname "$0")/../../../tests/lib/range_check.sh"
field() { grep "^phase $1 " "$out/peer.out" | sed -n "s/.*[ ]$2=\([^ ]*\).*/\1/p"; }
check "estimator exit code" 0 0 "$est_rc"
if [ "$states_on" = frames ]; then
  check "A: states (30 Hz, frames only, for 1.6 s)" 25 70 "$(field A states)"
  check "C: states after odometry is back (30 Hz)" 10 35 "$(field C states)"
  check "estimator: states published on odometry (frames missing: D, and before the first frame)" 150 320 \
    "$(python3 "$(dirname "$0")/../../../tests/lib/counters.py" --get published_on_odometry "$out/est.out")"
else
  check "A: states (60 + 30 Hz for 1.6 s)" 80 200 "$(field A states)"
  check "C: states after odometry is back" 20 150 "$(field C states)"
fi
check "A: drone2 tracked" 1 1 "$(field A drone2_tracked)"
check "A: p_rel x (m; 3 + 0.125 hull + 0.16 camera)" 3.15 3.42 "$(field A p_x)"
check "B: states while odometry is lost" 0 0 "$(field B states)"
check "C: drone2 tracked" 1 1 "$(field C drone2_tracked)"
check "D: states while detections are lost (odometry only)" 150 300 "$(field D states)"
check "D: drone2 dropped at the end (tracks in the last state)" 0 0 "$(field D tracks)"
grep -q "odometry lost, withholding states" "$out/est.err" \
  && echo "ok   withholding logged" || { echo "FAIL withholding not logged"; fail=1; }
exit $fail
