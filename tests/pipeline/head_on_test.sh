#!/usr/bin/env bash
# Two drones flown head-on at each other by their pilots, on this host, every service a separate
# process started from deploy/compose/{world,drone}.yaml through orcamesh_launch (by
# deploy/run-mesh.sh, localhost discovery, a DDS domain of its own so that other meshes on the
# machine do not mix in). Checks, from the ground truth (deploy/flight_report.py --check):
#   - no collision: the logger's motion capture never brings the contact ellipsoids into
#     contact, the simulator counts no collision and the scoring core finds none
#   - both pass: their x order at the end is the opposite of the start
#   - both resume their pilots' velocity: from 1.5 s after the pass, >= 90 % of each drone's
#     commands within 0.05 m/s of its preferred velocity
#   - the monitor's isolation check passes and saw all 6 control-path participants
#   - the logger's ROS 2 bag is in rosbag2's format, every message in it decodes, and the flight
#     scored from the bag equals the flight scored from the logger's database; every participant
#     of the (secured) flight is in the ROS 2 graph (tests/bag/flight_bag_check.sh)
# and that no process of the run is left, every one ended cleanly (exit code 0 or the stop's
# signal) and no log holds a sanitizer's report (the ASan/UBSan build runs this flight too).
# The run folder is made under BUILD_DIR/Testing and removed when the test passes (kept, with
# its logs, when it fails).
#
#   head_on_test.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: head_on_test.sh BUILD_DIR}" && pwd)
for exe in detector/orcamesh_detector estimator/orcamesh_estimator avoidance/orcamesh_avoidance sim/orcamesh_sim \
           pilot/orcamesh_pilot monitor/orcamesh_monitor groundtruth_logger/orcamesh_groundtruth_logger; do
  [ -x "$build/services/$exe" ] || { echo "FAIL: $build/services/$exe is not built"; exit 1; }
done
[ -x "$build/common/launcher/orcamesh_launch" ] || { echo "FAIL: orcamesh_launch is not built"; exit 1; }

mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/pipeline_head_on.XXXXXX")
# A domain and discovery-server port of this run only (ports of domain d: 7400 + 250 d ...).
source "$root/tests/lib/dds_domain.sh"
dds_domain_take 180 214
export ORCAMESH_MESH_RUN=$run ORCAMESH_DOMAIN=$domain ORCAMESH_DISCOVERY_PORT=$((20000 + domain))
echo "pipeline: run folder $run, DDS domain $domain"

# Bounded: the scenario is 20 s of simulated time; the mesh is stopped after 75 s whatever happens.
timeout -s TERM -k 5 75 bash "$root/deploy/run-mesh.sh" "$build" head_on >"$run/run-mesh.out" 2>&1 &
mesh_pid=$!
wait "$mesh_pid"
mesh_rc=$?
cat "$run/run-mesh.out"

fails=0
if [ "$mesh_rc" -ne 0 ]; then
  echo "FAIL: run-mesh.sh exited with $mesh_rc"
  fails=$((fails + 1))
fi
score_log="$build/common/scoring/orcamesh_score_log"
report=(python3 "$root/deploy/flight_report.py" "$run" --check)
[ -x "$score_log" ] && report+=(--score-log "$score_log")
if ! "${report[@]}"; then
  fails=$((fails + 1))
fi

bash "$root/tests/bag/flight_bag_check.sh" "$run" "$build" drone1 drone2 || fails=$((fails + 1))

# Nothing of the run may be left: no process whose command line names this build's services
# or the run folder.
source "$(dirname "$0")/../lib/leftovers.sh"
no_process_left "$run" "$build" "$domain" || fails=$((fails + 1))
services_ended_cleanly "$run" || fails=$((fails + 1))

finish_run "$run" "pipeline head-on" "$fails"
