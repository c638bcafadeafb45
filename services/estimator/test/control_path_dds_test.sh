#!/usr/bin/env bash
# The detector and estimator shells over real DDS on loopback (the mesh's localhost mode),
# each a separate process, fed by the real simulator: drone1 and drone2 hover 4 m apart facing
# each other (hover_pair.yaml). All three read the same scenario file (--scenario): the detector
# and estimator build their core parameters from it exactly as the trial runner does. Checks:
#  - the simulator's camera_info agrees with the scenario's intrinsics the detector uses (no
#    mismatch among the camera_info samples it compared), the detector publishes one Detections
#    per frame and sees drone2's tags;
#  - the estimator tracks drone2 at the true relative position (+4 m along world x) and
#    publishes relative states at about the odometry + frame rate;
#  - after the simulator stops, the estimator reports its odometry deadline miss (a loaded
#    machine may stall the simulator for a deadline while it flies too: each such episode must
#    end with the odometry back, and the last one, after the stop, must not), and both shells
#    exit cleanly on SIGINT / SIGTERM with exit code 0.
set -euo pipefail
sim=$1
detector=$2
estimator=$3
scenario=$4
source "$(dirname "$0")/../../../tests/lib/dds_domain.sh"
dds_domain_take 180 214
out=$(mktemp -d)
trap 'kill -9 ${sim_pid:-0} ${det_pid:-0} ${est_pid:-0} 2>/dev/null || true; rm -rf "$out"' EXIT

"$sim" --scenario "$scenario" --duration 0 --domain "$domain" >"$out/sim.out" 2>"$out/sim.err" &
sim_pid=$!
"$detector" --scenario "$scenario" --drone drone1 --domain "$domain" >"$out/det.out" 2>"$out/det.err" &
det_pid=$!
"$estimator" --scenario "$scenario" --drone drone1 --domain "$domain" >"$out/est.out" 2>"$out/est.err" &
est_pid=$!
sleep 6
sim_stopped_at=$(date '+%Y-%m-%d %H:%M:%S.%3N')   # spdlog's clock and format
kill -INT "$sim_pid"
sim_rc=0
wait "$sim_pid" || sim_rc=$?
sleep 1   # > the estimator's 0.2 s odometry deadline
kill -TERM "$est_pid"
est_rc=0
wait "$est_pid" || est_rc=$?
kill -INT "$det_pid"
det_rc=0
wait "$det_pid" || det_rc=$?
echo "--- detector"; cat "$out/det.out" "$out/det.err"
echo "--- estimator"; cat "$out/est.out" "$out/est.err"

fail=0
source "$(dirname "$0")/../../../tests/lib/range_check.sh"
field() { python3 "$(dirname "$0")/../../../tests/lib/counters.py" --get "$2" "$out/$1"; }
check "sim exit code" 0 0 "$sim_rc"
check "detector exit code" 0 0 "$det_rc"
check "estimator exit code" 0 0 "$est_rc"
check "detector frames published (~30 Hz for ~5 s)" 90 200 "$(field det.out written)"
check "detector camera_info samples compared with the scenario's camera (latched, 1 Hz, 6 s)" 3 20 "$(field det.out camera_info_seen)"
check "detector camera_info mismatches (sim's camera_info == scenario intrinsics within 1e-3 px)" 0 0 \
  "$(field det.out camera_info_mismatches)"
check "detector bad images (size != the scenario's camera)" 0 0 "$(field det.out bad_images)"
check "detections (drone2's front tag in about every frame)" 80 400 "$(field det.out detections)"
check "estimator tracks born" 1 1 "$(field est.out tracks_born)"
check "estimator states published" 200 2000 "$(field est.out written)"
check "estimator detections applied" 80 400 "$(field est.out detections_applied)"
# The odometry deadline: every loss episode before the stop ended with the odometry back (a stall
# of the loaded machine), the last one came after the simulator stopped and never ended.
episodes=$(field est.out odometry_lost_episodes)
backs=$(grep -c "odometry back" "$out/est.err" || true)
check "estimator: odometry loss episodes (at least the one after the sim stopped)" 1 100 "$episodes"
check "estimator: loss episodes that ended with the odometry back (all but the last)" \
  $((episodes - 1)) $((episodes - 1)) "$backs"
last_odometry_line=$(grep -E "odometry (lost|back)" "$out/est.err" | tail -1)
last_loss_at=$(sed -n 's/^\[\([^]]*\)\].*odometry lost.*/\1/p' <<<"$last_odometry_line")
if [ -n "$last_loss_at" ] && [[ "$last_loss_at" > "$sim_stopped_at" ]]; then
  echo "ok   the last odometry loss ($last_loss_at) came after the sim was stopped ($sim_stopped_at)"
else
  echo "FAIL the last odometry line is not a loss after the sim was stopped ($sim_stopped_at): '$last_odometry_line'"
  fail=1
fi
track=$(grep "^track drone2 " "$out/est.out" || true)
p=$(sed -n 's/.*p_rel=\([^ ]*\).*/\1/p' <<<"$track")
check "p_rel x of drone2 (m, truth 4.0)" 3.8 4.2 "$(cut -d, -f1 <<<"$p")"
check "p_rel y of drone2 (m, truth 0.0)" -0.15 0.15 "$(cut -d, -f2 <<<"$p")"
check "p_rel z of drone2 (m, truth 0.0)" -0.15 0.15 "$(cut -d, -f3 <<<"$p")"
grep -q "odometry lost, withholding states" "$out/est.err" \
  && echo "ok   estimator withholds states on the odometry deadline miss" \
  || { echo "FAIL no odometry-deadline reaction logged"; fail=1; }
exit $fail
