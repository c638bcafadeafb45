#!/usr/bin/env bash
# Control-path latency bench in the running mesh: the head-on flight of deploy/run-mesh.sh
# (every service a process, from the compose files, localhost discovery, a DDS domain of its
# own) observed by control_path_latency, which pairs each camera frame's detections,
# relative_states and cmd_velocity by their stamps and prints, per drone, median / p99 of
#   image stamp -> detections written   (render + image transport + detector)
#   image stamp -> cmd_velocity written (the whole control path)
#   detections -> cmd_velocity          (estimator + ORCA + two DDS hops)
# Then, for comparison, the detector core's own per-frame time on the simulator's frames
# (common/vision vision_sim_bench), when that benchmark is built.
# Target (issue 5): image->cmd median within the detector's time + 2 ms, p99 < 33 ms.
# The run folder is made under BUILD_DIR/Testing and removed at the end.
#
#   tests/pipeline/latency_bench.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: latency_bench.sh BUILD_DIR}" && pwd)
bench="$build/tests/pipeline/control_path_latency"
[ -x "$bench" ] || { echo "control_path_latency is not built (target control_path_latency)"; exit 1; }
mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/pipeline_latency.XXXXXX")
source "$root/tests/lib/dds_domain.sh"
dds_domain_take 180 214
export ORCAMESH_MESH_RUN=$run ORCAMESH_DOMAIN=$domain ORCAMESH_DISCOVERY_PORT=$((20000 + domain))
timeout -s TERM -k 5 75 bash "$root/deploy/run-mesh.sh" "$build" head_on >"$run/run-mesh.out" 2>&1 &
mesh_pid=$!
# The pilots start 1 s into the scenario; the drones meet about 7 s in: observe 2..18 s.
sleep 2
"$bench" --observe drone1 --observe drone2 --discovery localhost --domain "$domain" --duration 16 --warmup 1
rc=$?
wait "$mesh_pid"
grep -h "^sim_time_s" "$run/world/sim.log" | sed 's/^/simulator: /'
python3 "$root/deploy/flight_report.py" "$run" | grep "collision:"
echo "detectors' own exit lines (per-frame timing where the detector reports it):"
grep -h "^counters detector" "$run"/drone*/detector.log || true
if [ -x "$build/common/vision/vision_sim_bench" ]; then
  echo "detector core per frame on sim frames (vision_sim_bench, one thread):"
  "$build/common/vision/vision_sim_bench" --benchmark_filter='BM_TagDetectorCoreSimFrames' \
    --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "_median" || true
fi
rm -rf "$run"
exit "$rc"
