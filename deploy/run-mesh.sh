#!/usr/bin/env bash
# Runs the whole mesh on this machine as local processes, from the same compose files that
# are deployed as containers: deploy/compose/world.yaml once and deploy/compose/drone.yaml per
# drone of the scenario, each through orcamesh_launch. Everything stays on loopback
# (ORCAMESH_DISCOVERY=localhost). Ends when the scenario ends; prints the monitor's report
# taken during the flight, the simulator's ground truth and the logger's database.
#
#   deploy/run-mesh.sh [BUILD_DIR] [SCENARIO]      default: build, head_on
#   SCENARIO is a file name in deploy/scenarios/ (head_on, crossing_4, ...), or the path of a
#   scenario file elsewhere (it has a '/'; every process reads it where it is).
# Logs: BUILD_DIR/run/<utc>/{world,droneN}/<service>.log (or $ORCAMESH_MESH_RUN/...); the
# DDS domain is $ORCAMESH_DOMAIN (default 0). The flight is live in a browser at
# http://127.0.0.1:8090/ (orcamesh_liveview; $ORCAMESH_LIVEVIEW_LISTEN sets HOST:PORT).
# DDS Security is on: the run's material is made in
# <run>/security (or taken from $ORCAMESH_SECURITY_DIR, topped up for the scenario's drones);
# ORCAMESH_INSECURE=1 runs without it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
scenario=${2:-head_on}
if [[ $scenario == */* ]]; then
  [ -f "$scenario" ] || { echo "run-mesh: no scenario $scenario" >&2; exit 2; }
  scenario_file=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")
  scenario_env=$scenario_file  # local processes: no --map applies to it
else
  scenario_file="$root/deploy/scenarios/${scenario%.yaml}.yaml"
  [ -f "$scenario_file" ] || { echo "run-mesh: no scenario $scenario_file" >&2; exit 2; }
  scenario_env=/etc/orcamesh/scenarios/$(basename "$scenario_file")
fi
launch="$build/common/launcher/orcamesh_launch"
run=${ORCAMESH_MESH_RUN:-$build/run/$(date -u +%Y%m%dT%H%M%SZ)}
mkdir -p "$run/db"

drones=$(python3 -c 'import sys, yaml; print(" ".join(d["name"] for d in yaml.safe_load(open(sys.argv[1]))["drones"]))' "$scenario_file")
# DDS Security, as deployed: this run's CA, identities and permissions (ORCAMESH_INSECURE=1: none).
source "$root/tests/lib/security.sh"
orcamesh_security_for_run "${ORCAMESH_SECURITY_DIR:-$run/security}" $drones
# shellcheck disable=SC2206
common=($ORCAMESH_SECURITY_LAUNCH_ARGS --bin-dir "$build/services" --map "/etc/orcamesh=$root/deploy" --map "/var/lib/orcamesh=$run/db"
        -e ORCAMESH_DISCOVERY=localhost -e "ORCAMESH_SCENARIO=$scenario_env"
        --duration 600)
# The live view (world.yaml's liveview service) on loopback: $ORCAMESH_LIVEVIEW_LISTEN, default
# 127.0.0.1:8090.
liveview=${ORCAMESH_LIVEVIEW_LISTEN:-127.0.0.1:8090}
pids=()
stop() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap stop EXIT INT TERM

for d in $drones; do
  mkdir -p "$run/$d"
  DRONE=$d "$launch" -f "$root/deploy/compose/drone.yaml" --label "$d" --log-dir "$run/$d" "${common[@]}" \
    2>"$run/$d/launcher.log" &
  pids+=($!)
done
world=(discovery groundtruth_logger sim liveview)
for d in $drones; do world+=("pilot_$d"); done
mkdir -p "$run/world"
"$launch" -f "$root/deploy/compose/world.yaml" --label world --log-dir "$run/world" --exit-code-from sim \
  -e "ORCAMESH_LIVEVIEW_LISTEN=$liveview" "${common[@]}" "${world[@]}" 2>"$run/world/launcher.log" &
world_pid=$!

echo "run-mesh: $scenario with drones: $drones; logs in $run"
echo "run-mesh: live view at http://$liveview/ (while the flight runs)"
"$build/services/monitor/orcamesh_monitor" --discovery localhost --domain "${ORCAMESH_DOMAIN:-0}" --once --warmup 4 --settle-max 3 --duration 8 \
  --check-isolation --json "$run/monitor.json" || true
wait "$world_pid" || true
stop
echo "run-mesh: ground truth from the simulator:"
grep -h "^collision\|^sim_time_s" "$run/world/sim.log" || true
ls "$run"/db/*.db 2>/dev/null | sed 's/^/run-mesh: logger database: /' || true
ls -d "$run"/db/*_bag 2>/dev/null | sed 's/^/run-mesh: ROS 2 bag (rosbag2 sqlite3): /' || true
