#!/usr/bin/env bash
# The world on its own host, watched from another host across the bridge:
# world.yaml (discovery server, sim, pilots, monitor; the logger when built) runs through
# orcamesh_launch in host 1; orcamesh_monitor runs in host 2 as a client of the discovery server
# (no multicast) and must see every sensor stream of the world at its nominal rate (within
# 10 %) over UDP: images 30 Hz, odometry 60 Hz, motion capture 100 Hz, pilots 20 Hz.
# Usage: world_over_bridge_test.sh BUILD_DIR          (exit 77 = skipped, reason printed)
set -uo pipefail
source "$(dirname "$0")/mesh_hosts.sh"
build=${1:?usage: world_over_bridge_test.sh BUILD_DIR}
MH_BOUND_S=60
mh_init "$build" 2

fails=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

services=(discovery sim pilot_drone1 pilot_drone2 monitor)
[ -x "$build/services/groundtruth_logger/orcamesh_groundtruth_logger" ] && services+=(groundtruth_logger)
# No drone runs here: the world starts at once instead of waiting for them (its start gate).
mh_start_world -e ORCAMESH_SIM_START_GATE=none "${services[@]}"

# Rates are judged outside the machine's own stalls: a VM whose host stops it for a second
# stops the world's sensors with it (the sim slips), which says nothing of the mesh.
mh_stall_probe $((4 + 8 + 5))  # the monitor's warm-up + window, and its start-up
mh_monitor 2 --once --warmup 4 --settle-max 3 --duration 8 --json "$MH_RUN/report.json" --stalls "$MH_RUN/stalls.txt" \
  --expect camera/image=30 --expect odometry=60 --expect rt/world/mocap=100 --expect preferred_velocity=20 \
  >"$MH_RUN/monitor.txt" 2>&1
rc=$?
cat "$MH_RUN/monitor.txt"
mh_stall_probe_wait
check "monitor on host 2 sees the world's streams at nominal rates over the bridge (rc $rc)" [ "$rc" -eq 0 ]
check "... and sees the world's participants on host 1's host name" python3 - "$MH_RUN/report.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
names = {p["name"] for p in j["participants"]}
assert {"world/sim", "drone1/pilot", "drone2/pilot"} <= names, names
t = {x["topic"]: x for x in j["topics"]}
assert t["rt/drone1/camera/image"]["writers"] == ["world/sim"], t["rt/drone1/camera/image"]
PY

mh_wait_world 40
rc=$?
check "the world ends by itself when the scenario ends (launcher rc $rc)" [ "$rc" -eq 0 ]
check "the sim ran the whole scenario" grep -q "sim_time_s=" "$MH_RUN/world/sim.log"
if [ -x "$build/services/groundtruth_logger/orcamesh_groundtruth_logger" ]; then
  check "the ground-truth logger on host 1 recorded the motion capture" python3 "$(dirname "$0")/truth_check.py" "$(mh_db)"
fi
mh_stop_all
python3 "$(dirname "$0")/resources.py" "$MH_RUN"
[ "$fails" -eq 0 ] || mh_dump

mh_stop_all
check "no namespace of the test is left" netns_none_left
check "no launcher or service of the test is left" mh_no_process_left

mh_finish "$fails"
[ "$fails" -eq 0 ] && echo "world over bridge: all passed" || echo "world over bridge: $fails failed"
[ "$fails" -eq 0 ]
