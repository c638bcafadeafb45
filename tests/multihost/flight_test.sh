#!/usr/bin/env bash
# Whole flights on a multi-host mesh: the world on host 1, each drone's detector, estimator and
# avoidance on its own host (network namespaces on a private bridge), every service started from
# deploy/compose/*.yaml through orcamesh_launch, discovery by unicast peers (no multicast), with
# DDS Security as deployed (every participant authenticated, permissions enforced; mh_init).
# The monitor that judges the rates runs SCHED_FIFO below the control path (mesh_hosts.sh,
# MH_MONITOR_RT_PRIORITY): time-shared, it was starved by the secured four-drone mesh and lost
# images, which had kept these flights insecure until 2026-12-25.
#
# Usage: flight_test.sh BUILD_DIR MODE
#   head_on         two drones head-on: no collision in ground truth (the sim's own collision
#                   check on the true ellipsoids), the isolation check passes, every topic the
#                   world writes at its nominal rate within 10 % in the monitor's report (outside
#                   machine stalls), every drone's control path one output per input from its
#                   services' own counters (chain_check.py), no service restarted
#   crossing_4      four drones crossing (deploy/scenarios/crossing_4.yaml, profile four): same
#   crossing_4_frames  the same with every estimator on --states-on frames (ORCAMESH_STATES_ON):
#                   one state per applied frame (odometry only while frames are missing), so
#                   relative_states, commands and status follow the camera, not camera + odometry
#   kill_estimator  head-on; drone1's estimator hangs (SIGSTOP, 1 s) and is killed (SIGKILL) before the encounter: the
#                   avoidance turns to its stale-relative-state failsafe, the restart policy
#                   brings the estimator back (restarted once), and still no collision
#   loss            head-on with 10 % random packet loss on drone2's host link: no collision,
#                   isolation holds, the control path's chain as above
# Exit 0 pass, 1 fail, 77 skipped (namespaces cannot be made here; the reason is printed).
set -uo pipefail
source "$(dirname "$0")/mesh_hosts.sh"
build=${1:?usage: flight_test.sh BUILD_DIR MODE}
mode=${2:?usage: flight_test.sh BUILD_DIR MODE}

drones=2
scenario=head_on.yaml
profile=()
states_on=inputs
case "$mode" in
  head_on | kill_estimator | loss) ;;
  crossing_4) drones=4 scenario=crossing_4.yaml profile=(--profile four) ;;
  crossing_4_frames) drones=4 scenario=crossing_4.yaml profile=(--profile four) states_on=frames ;;
  *) echo "unknown mode $mode"; exit 1 ;;
esac
for exe in detector/orcamesh_detector estimator/orcamesh_estimator avoidance/orcamesh_avoidance sim/orcamesh_sim \
           pilot/orcamesh_pilot monitor/orcamesh_monitor; do
  [ -x "$build/services/$exe" ] || { echo "FAIL: $build/services/$exe is not built"; exit 1; }
done
MH_BOUND_S=90
mh_init "$build" "$drones"

fails=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

scen="/etc/orcamesh/scenarios/$scenario"
for ((k = 1; k <= drones; k++)); do
  mh_start_drone "$k" -e "ORCAMESH_SCENARIO=$scen" -e "ORCAMESH_STATES_ON=$states_on"
done
[ "$mode" = loss ] && netns_loss 3 10

world_services=(discovery sim monitor)
for ((k = 1; k <= drones; k++)); do world_services+=("pilot_drone$k"); done
[ -x "$build/services/groundtruth_logger/orcamesh_groundtruth_logger" ] && world_services+=(groundtruth_logger)
mh_start_world -e "ORCAMESH_SCENARIO=$scen" "${profile[@]}" "${world_services[@]}"

if [ "$mode" = kill_estimator ]; then
  # The drones start flying 1 s into the scenario and meet about 4 s later: kill 2 s after
  # the pilot's velocity first reaches drone1's avoidance (the world's clock runs by then;
  # the mesh's start-up, DDS Security handshakes included, takes a machine-dependent time).
  for ((w = 0; w < 200; w++)); do
    grep -q "preferred_velocity back" "$MH_RUN/drone1/avoidance.log" 2>/dev/null && break
    sleep 0.1
  done
  sleep 2
  victim=$(mh_service_pid drone1 estimator)
  if [ -n "$victim" ]; then
    # Freeze it first (a hung process) so that its outage is longer than the avoidance's
    # relative-state deadline (0.3 s) however fast the restart policy brings it back (0.1 s
    # backoff + start-up can be quicker than the deadline on an idle machine), then kill it.
    mh_log "freezing drone1's estimator (pid $victim) for 1 s, then killing it with SIGKILL"
    kill -STOP "$victim"
    sleep 1
    kill -KILL "$victim"
  else
    echo "FAIL: drone1's estimator pid not found in its launcher log"
    fails=$((fails + 1))
  fi
fi

# The monitor watches from the world host while the drones fly. It judges the rates of what
# the world produces against its nominal rate (+-10 %, outside machine stalls): the sim's camera
# (30 Hz; camera_info latched, once a second), odometry (60 Hz) and motion capture (100 Hz), the
# pilots' 20 Hz. The control path's own topics (detections, relative_states, cmd_velocity,
# avoidance/status) are derived from those inputs: what they mean is "one detection per image,
# one state per applied frame (and odometry sample), one command per state", so they are judged
# from the services' own counters after the flight (chain_check.py), not by a wall-clock rate
# that a busy machine moves.
rates_checked() { [ "$mode" = head_on ] || [ "$mode" = crossing_4 ] || [ "$mode" = crossing_4_frames ]; }
expect=(--expect camera/image=30 --expect camera/camera_info=1 --expect odometry=60 --expect rt/world/mocap=100
        --expect preferred_velocity=20)
monitor_args=(--once --warmup 4 --settle-max 3 --duration 10 --check-isolation --json "$MH_RUN/report.json")
rates_checked && monitor_args+=("${expect[@]}" --stalls "$MH_RUN/stalls.txt")
mh_stall_probe $((4 + 3 + 10 + 5))  # the monitor's warm-up, its wait for every reader to match (3 s at most), window, start-up
mh_monitor 1 "${monitor_args[@]}" >"$MH_RUN/monitor.txt" 2>&1
rc=$?
grep -v "^      " "$MH_RUN/monitor.txt"
mh_stall_probe_wait
if rates_checked; then
  check "isolation holds and every topic runs at its nominal rate +-10 % (monitor rc $rc)" [ "$rc" -eq 0 ]
else
  check "isolation holds (monitor rc $rc)" [ "$rc" -eq 0 ]
fi
check "the isolation check saw every drone's control path" python3 - "$MH_RUN/report.json" "$drones" <<'PY'
import json, sys
iso = json.load(open(sys.argv[1]))["isolation"]
assert iso["ok"] and iso["control_participants"] == 3 * int(sys.argv[2]), iso
PY

# drone.yaml runs the control path SCHED_FIFO (ORCAMESH_RT_PRIORITY, default 10): every thread
# of each service, Fast DDS's included (they inherit it from the main thread).
sched_of() { ps -L -o cls=,rtprio= -p "$1" | sort -u | tr -s ' ' | xargs; }
for svc in detector estimator avoidance; do
  pid=$(mh_service_pid drone1 "$svc")
  classes=$(sched_of "${pid:-0}" 2>/dev/null)
  check "drone1's $svc runs SCHED_FIFO 10 on every thread ($(ps -L -o tid= -p "${pid:-0}" | wc -l) threads: $classes)" \
    [ "$classes" = "FF 10" ]
done

mh_wait_world 60
rc=$?
check "the world ends by itself when the scenario ends (launcher rc $rc)" [ "$rc" -eq 0 ]
check "the sim ran the whole scenario" grep -q "sim_time_s=" "$MH_RUN/world/sim.log"
check "no collision in ground truth (sim: $(grep -o 'collisions=[0-9]*' "$MH_RUN/world/sim.log"))" \
  grep -q "collisions=0 " "$MH_RUN/world/sim.log"

db=$(mh_db)
if [ -n "$db" ]; then
  truth_args=("$db")
  [ "$mode" = kill_estimator ] && truth_args+=(--hover-stale drone1)
  check "the logger's motion capture shows no contact between any two drones" \
    python3 "$(dirname "$0")/truth_check.py" "${truth_args[@]}"
fi

mh_stop_all
case "$mode" in
  kill_estimator)
    check "drone1's estimator was restarted once by its restart policy" \
      [ "$(mh_status drone1 estimator restarts)" = 1 ]
    check "drone1's avoidance noticed the missing relative states (failsafe)" \
      grep -q "relative_states deadline missed\|stale" "$MH_RUN/drone1/avoidance.log"
    ;;
  *)
    for ((k = 1; k <= drones; k++)); do
      for s in detector estimator avoidance; do
        check "drone$k/$s ran once, never restarted" [ "$(mh_status "drone$k" "$s" starts)" = 1 ]
      done
    done
    ;;
esac
if [ "$mode" != kill_estimator ]; then
  # Every service printed its counters at its clean stop (mh_stop_all): the chain, per drone.
  python3 "$(dirname "$0")/chain_check.py" "$MH_RUN" "$drones" "$states_on"
  check "every drone's control path kept one output per input (chain_check.py above)" [ $? -eq 0 ]
fi
python3 "$(dirname "$0")/resources.py" "$MH_RUN"
[ "$fails" -eq 0 ] || mh_dump
check "no namespace of the test is left" netns_none_left
check "no launcher or service of the test is left" mh_no_process_left

mh_finish "$fails"
[ "$fails" -eq 0 ] && echo "flight $mode: all passed" || echo "flight $mode: $fails failed"
[ "$fails" -eq 0 ]
