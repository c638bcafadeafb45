#!/usr/bin/env bash
# A ROS 2 user's Cyclone DDS client (orcamesh_ros2_client, this folder) against a real flight:
# drone1 and drone2 from deploy/compose/drone.yaml, the world's discovery server, logger,
# simulator, monitor and drone2's pilot from world.yaml, all through orcamesh_launch on loopback in a DDS
# domain of this test; drone1's pilot is the client. The client must discover the participants,
# read every rt/ topic with ROS 2 types and profiles and find its payloads right, and fly drone1
# (see ros2_client_main.cpp); then nothing of the run may be left.
#
#   ros2_client_test.sh BUILD_DIR localhost|server [WRITER_QOS]
#     localhost: the mesh's default discovery (well-known ports on 127.0.0.1); the client's
#                Cyclone has 127.0.0.1 as its peer.
#     server:    every orcamesh process is a client of the world's `fastdds discovery` server.
#                Cyclone 0.10 has no discovery-server client; a ROS 2 user's Cyclone can only
#                name the server's locator and the well-known ports as unicast peers, and Fast DDS
#                2.9 answers neither (neither the server nor its clients take a plain SPDP
#                participant). So this mode checks what is true: the client, given both, discovers
#                nothing while the flight runs in server mode (it listens from start-up until 5 s
#                after drone2's avoidance hears its pilot), and drone1's avoidance hears no
#                preferred velocity from the client.
#                If Fast DDS starts answering, the test fails and asks for the full checks.
#     WRITER_QOS: the client's preferred_velocity QoS: ros2_default (default: rclcpp's QoS(10),
#                infinite deadline and lease), or mesh (deadline 100 ms, lease 500 ms).
# Insecure (ORCAMESH_INSECURE=1): the client holds no identity of the mesh's PKI (README.md).
# The run folder is under BUILD_DIR/Testing, removed when the test passes.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: ros2_client_test.sh BUILD_DIR localhost|server [WRITER_QOS]}" && pwd)
mode=${2:?usage: ros2_client_test.sh BUILD_DIR localhost|server [WRITER_QOS]}
writer_qos=${3:-ros2_default}
case $mode in localhost | server) ;; *) echo "FAIL: mode '$mode' is not localhost or server"; exit 2 ;; esac
launch="$build/common/launcher/orcamesh_launch"
client="$build/tests/ros2/orcamesh_ros2_client"
for exe in "$launch" "$client" "$build"/services/{detector,estimator,avoidance,sim,pilot,groundtruth_logger}/orcamesh_*; do
  [ -x "$exe" ] || { echo "FAIL: $exe is not built"; exit 1; }
done

source "$root/tests/lib/dds_domain.sh"
dds_domain_take 220 229
# The discovery server's port: in this domain's own block of ports, above its participants'.
port=$((7400 + 250 * domain + 200))
export ORCAMESH_INSECURE=1
mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/ros2_${mode}.XXXXXX")
echo "ros2: $mode discovery, run folder $run, server port $port"

# The flight: head-on, long enough to outlast the client (the test stops it when the client ends).
/usr/bin/python3 - "$root/deploy/scenarios/head_on.yaml" "$run/scenario.yaml" >"$run/expect" <<'EOF' || exit 1
import sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
s["duration_s"] = 60
yaml.safe_dump(s, open(sys.argv[2], "w"))
c = s["camera"]
print(c["width_px"], c["height_px"], c["hfov_deg"], s["dynamics"]["max_speed_mps"], ",".join(d["name"] for d in s["drones"]))
EOF
read -r width height hfov max_speed drones <"$run/expect"

common=(--bin-dir "$build/services" --map "/etc/orcamesh=$root/deploy" --map "/var/lib/orcamesh=$run" --duration 80
        -e "ORCAMESH_DISCOVERY=$mode" -e "ORCAMESH_DOMAIN=$domain" -e ORCAMESH_SCENARIO=/var/lib/orcamesh/scenario.yaml
        -e ORCAMESH_WORLD_ADDR=127.0.0.1 -e "ORCAMESH_DISCOVERY_PORT=$port" -e "ORCAMESH_DISCOVERY_SERVER=127.0.0.1:$port"
        -e ORCAMESH_SIM_START_GATE=drones,logger)  # drone1's pilot is the client, not world/pilot_drone1
pids=()
stop() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
}
trap stop EXIT
world=(discovery groundtruth_logger sim monitor)
participants=(--participant world/sim --participant world/groundtruth_logger --participant world/monitor)
for d in ${drones//,/ }; do
  mkdir -p "$run/$d"
  DRONE=$d "$launch" -f "$root/deploy/compose/drone.yaml" --label "$d" --log-dir "$run/$d" "${common[@]}" \
    2>"$run/$d/launcher.log" &
  pids+=($!)
  for s in detector estimator avoidance; do participants+=(--participant "$d/$s"); done
  [ "$d" = drone1 ] || { world+=("pilot_$d"); participants+=(--participant "$d/pilot"); }
done
mkdir -p "$run/world"
"$launch" -f "$root/deploy/compose/world.yaml" --label world --log-dir "$run/world" "${common[@]}" "${world[@]}" \
  2>"$run/world/launcher.log" &
pids+=($!)

client_args=(--peer 127.0.0.1)
[ "$mode" = server ] && client_args=(--peer "127.0.0.1:$port" --peer 127.0.0.1 --expect-alone 50)
timeout -s TERM -k 5 60 "$client" --domain "$domain" --drones "$drones" "${client_args[@]}" --pilot-drone drone1 \
  ${ROS2_CLIENT_TRACE:+--cyclone-trace "$run/cyclone.trace"} --writer-qos "$writer_qos" --image-width "$width" --image-height "$height" --hfov-deg "$hfov" --max-speed "$max_speed" \
  "${participants[@]}" --pilot-reader drone1/avoidance --pilot-reader world/groundtruth_logger \
  --pilot-reader world/monitor --timeout 45 \
  >"$run/client.out" 2>&1 &
client_pid=$!
if [ "$mode" = server ]; then
  # The client listens while the flight comes up in server mode; once drone2's avoidance hears
  # its pilot (the Fast DDS side discovered through the server), 5 s more, then it is stopped.
  for _ in $(seq 1 450); do
    grep -q "preferred_velocity back" "$run/drone2/avoidance.log" 2>/dev/null && break
    kill -0 "$client_pid" 2>/dev/null || break
    sleep 0.1
  done
  sleep 5
  kill -INT "$client_pid" 2>/dev/null
fi
wait "$client_pid"
client_rc=$?
cat "$run/client.out"
stop

fails=0
if [ "$client_rc" -ne 0 ]; then
  echo "FAIL: the ROS 2 client exited with $client_rc"
  fails=$((fails + 1))
fi
if [ "$mode" = server ]; then
  # The flight did run in server mode: drone2's avoidance heard its (Fast DDS) pilot through the
  # server; drone1's avoidance heard nothing from the Cyclone client.
  heard2=$(/usr/bin/python3 "$root/tests/lib/counters.py" --get preferred_in "$run/drone2/avoidance.log")
  heard1=$(/usr/bin/python3 "$root/tests/lib/counters.py" --get preferred_in "$run/drone1/avoidance.log")
  echo "server mode: preferred velocities heard by drone2's avoidance ${heard2:-none}, by drone1's ${heard1:-none}"
  if ! [ "${heard2:-0}" -gt 0 ] 2>/dev/null; then
    echo "FAIL: drone2's avoidance heard no preferred velocity: the mesh did not fly in server mode"
    fails=$((fails + 1))
  fi
  if [ "${heard1:-x}" != 0 ]; then
    echo "FAIL: drone1's avoidance heard '${heard1:-?}' preferred velocities, expected 0 (the client is alone)"
    fails=$((fails + 1))
  fi
fi
source "$root/tests/lib/leftovers.sh"
no_process_left "$run" "$build" "$domain" || fails=$((fails + 1))
finish_run "$run" "ros2 $mode" "$fails"
