#!/usr/bin/env bash
# A camera rig through the whole mesh: two drones on parallel courses, drone2 2 m to drone1's
# left (tests/pipeline/side_camera.yaml, 8 s), every drone with the paper's forward camera and a
# left camera. Every service is a separate process started from deploy/compose/{world,drone}.yaml
# through orcamesh_launch by deploy/run-mesh.sh (DDS Security on, localhost discovery, a DDS
# domain of this test), so the left camera's images travel on rt/<d>/camera/left/image under the
# signed permissions, the detector runs a node per camera, and the estimator places each
# detection with its camera's mount. Checks (tests/pipeline/side_camera_check.py, from the
# logger's database, the simulator's log and the services' counters lines): from the truth, the
# forward camera of drone1 can never see drone2; yet drone1 detects drone2, its estimator tracks
# it within 0.35 m (median) and its avoidance lists it as a neighbour; drone2, with no camera
# facing drone1, never detects it; no collision; and no process of the run is left.
# Counts and estimates only: no rate or wall-clock figure is judged. The control path runs
# time-shared unless the environment says otherwise (ORCAMESH_RT_PRIORITY and
# ORCAMESH_SIM_RT_PRIORITY default 0 here; ORCAMESH_SIM_NICE is passed on): what is judged does
# not depend on scheduling. The run folder is removed when the test passes (kept when it fails).
#
#   side_camera_test.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: side_camera_test.sh BUILD_DIR}" && pwd)
for exe in detector/orcamesh_detector estimator/orcamesh_estimator avoidance/orcamesh_avoidance sim/orcamesh_sim \
           pilot/orcamesh_pilot monitor/orcamesh_monitor groundtruth_logger/orcamesh_groundtruth_logger \
           liveview/orcamesh_liveview; do
  [ -x "$build/services/$exe" ] || { echo "FAIL: $build/services/$exe is not built"; exit 1; }
done
[ -x "$build/common/launcher/orcamesh_launch" ] || { echo "FAIL: orcamesh_launch is not built"; exit 1; }

source "$root/tests/lib/dds_domain.sh"
dds_domain_take 90 99
mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/pipeline_side_camera.XXXXXX")
export ORCAMESH_MESH_RUN=$run ORCAMESH_DOMAIN=$domain ORCAMESH_DISCOVERY_PORT=$((21000 + domain))
export ORCAMESH_LIVEVIEW_LISTEN=127.0.0.1:$((18000 + domain))
export ORCAMESH_RT_PRIORITY=${ORCAMESH_RT_PRIORITY:-0} ORCAMESH_SIM_RT_PRIORITY=${ORCAMESH_SIM_RT_PRIORITY:-0}
echo "side camera: run folder $run, DDS domain $domain"

# Bounded: 8 s of simulated time after the start gate; the mesh is stopped after 75 s whatever happens.
timeout -s TERM -k 5 75 bash "$root/deploy/run-mesh.sh" "$build" "$here/side_camera.yaml" >"$run/run-mesh.out" 2>&1
mesh_rc=$?
cat "$run/run-mesh.out"

fails=0
if [ "$mesh_rc" -ne 0 ]; then
  echo "FAIL: run-mesh.sh exited with $mesh_rc"
  fails=$((fails + 1))
fi
python3 "$here/side_camera_check.py" "$run" || fails=$((fails + 1))

source "$root/tests/lib/leftovers.sh"
no_process_left "$run" "$build" "$domain" || fails=$((fails + 1))

finish_run "$run" "pipeline side camera" "$fails"
