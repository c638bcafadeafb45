# Multi-host runs of the mesh for the tests: one network namespace per host on a private
# bridge (tests/netns/netns.sh), the world on host 1 (10.77.0.1) and drone k on host k+1,
# every service started from deploy/compose/*.yaml by orcamesh_launch, discovery through the
# world's `fastdds discovery` server or unicast peers (no multicast anywhere). Source from bash:
#
#   source tests/multihost/mesh_hosts.sh
#   mh_init BUILD_DIR 2                  # 2 drones: namespaces, run folder, unique domain
#   mh_start_drone 1; mh_start_drone 2   # drone.yaml with DRONE=drone1/2 on hosts 2/3
#   mh_start_world [launcher args]       # world.yaml on host 1; ends when the sim ends
#   mh_monitor HOST ARGS...              # orcamesh_monitor on a host (server discovery)
#   mh_stall_probe SECONDS               # watch the machine's own stalls (for --stalls)
#   mh_wait_world SECONDS                # wait for the world launcher (the flight) to end
#   mh_stop_all                          # stop every launcher (bounded), remove namespaces
#
# Every launcher has a --duration bound, and mh_stop_all runs on EXIT, so a test always ends
# within its bound and leaves no process or namespace behind.

MH_HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
MH_REPO=$(cd "$MH_HERE/../.." && pwd)
source "$MH_REPO/tests/netns/netns.sh"

MH_BUILD=""
MH_RUN=""
MH_DOMAIN=0
MH_DRONES=0
MH_BOUND_S=${MH_BOUND_S:-120}
MH_TRANSPORT=${MH_TRANSPORT:-shm_udp}
# peers (default here): every participant has every host as a unicast initial peer, so every
# participant - the monitor too - discovers every endpoint. server: clients of the world's
# `fastdds discovery`; a plain client only learns the endpoints matching its own, so the
# monitor's who-reads-whom and isolation check need peers mode (see README in this folder).
MH_DISCOVERY=${MH_DISCOVERY:-peers}
# MH_ONE_HOST=1: every drone's launcher runs on host 1 with the world (one machine: shared
# memory carries the images), for the scale benchmark's one-host figures.
MH_ONE_HOST=${MH_ONE_HOST:-0}
# Command words put before the monitor (e.g. a wrapper that reports its CPU time); none by default.
MH_MONITOR_WRAP=()
# SCHED_FIFO priority of the monitor that judges the rates (orcamesh_monitor --rt-priority; 0 =
# time-shared): below the control path's 10, above every time-shared process. The drones' services
# and the simulator run SCHED_FIFO; a time-shared monitor beside them on a loaded machine loses
# best-effort samples (with DDS Security, 4 drones on 2 cores: the images at 21-27 Hz of 30 in 9
# of 10 flights, while every detector got every frame) and reports the writers too slow.
MH_MONITOR_RT_PRIORITY=${MH_MONITOR_RT_PRIORITY:-5}
declare -A MH_LAUNCHER_PID=()

mh_log() { echo "multihost: $*" >&2; }

mh_launcher() { echo "$MH_BUILD/common/launcher/orcamesh_launch"; }

# mh_init BUILD_DIR N_DRONES
mh_init() {
  MH_BUILD=$(cd "$1" && pwd)
  MH_DRONES=$2
  netns_require
  [ -x "$(mh_launcher)" ] || { echo "FAIL: $(mh_launcher) not built"; exit 1; }
  MH_RUN=$(mktemp -d /tmp/orcamesh-multihost.XXXXXX)
  mkdir -p "$MH_RUN/run"
  MH_DOMAIN=$((10 + $$ % 200))
  # DDS Security as deployed (Fast DDS 2.9 cannot reach a secured discovery server: server
  # mode runs insecure, and says so).
  source "$MH_REPO/tests/lib/security.sh"
  if [ "$MH_DISCOVERY" = server ]; then export ORCAMESH_INSECURE=1; fi
  orcamesh_security_for_run "$MH_RUN/security" $(seq -f "drone%g" 1 "$MH_DRONES") || exit 1
  netns_create "$(mh_host_count)"
  trap 'mh_stop_all' EXIT
  trap 'mh_stop_all; exit 130' INT
  trap 'mh_stop_all; exit 143' TERM
  mh_log "run folder $MH_RUN, domain $MH_DOMAIN, hosts ${NETNS_HOSTS[*]}"
}

mh_host_count() { if [ "$MH_ONE_HOST" = 1 ]; then echo 1; else echo $((MH_DRONES + 1)); fi; }
# Host of drone K: K+1, or 1 with MH_ONE_HOST=1.
mh_drone_host() { if [ "$MH_ONE_HOST" = 1 ]; then echo 1; else echo $(($1 + 1)); fi; }
mh_world_addr() { netns_addr 1; }
mh_peers() {
  local i list=""
  for ((i = 1; i <= $(mh_host_count); i++)); do list+="${list:+,}$(netns_addr "$i")"; done
  echo "$list"
}

# Common launcher arguments: the build tree for /usr/local/bin, the repository's deploy/ for
# /etc/orcamesh, the run folder for /var/lib/orcamesh.
mh_launch_args() {
  echo $ORCAMESH_SECURITY_LAUNCH_ARGS --bin-dir "$MH_BUILD/services" --map "/etc/orcamesh=$MH_REPO/deploy" \
    --map "/var/lib/orcamesh=$MH_RUN/run" \
    --backoff-initial 0.2 --backoff-max 2 \
    -e "ORCAMESH_DOMAIN=$MH_DOMAIN" -e "ORCAMESH_TRANSPORT=$MH_TRANSPORT" \
    -e "ORCAMESH_DISCOVERY=$MH_DISCOVERY" -e "ORCAMESH_PEERS=$(mh_peers)" \
    -e "ORCAMESH_WORLD_ADDR=$(mh_world_addr)" -e "ORCAMESH_DISCOVERY_SERVER=$(mh_world_addr):11811"
}

# mh_start_drone K [launcher args...]: drone.yaml for droneK on host K+1 (host 1 with
# MH_ONE_HOST=1), in the background.
mh_start_drone() {
  local k=$1
  shift
  local label="drone$k"
  mkdir -p "$MH_RUN/$label"
  # shellcheck disable=SC2046
  "$(mh_launcher)" -f "$MH_REPO/deploy/compose/drone.yaml" --netns "$(netns_name "$(mh_drone_host "$k")")" \
    --label "$label" --log-dir "$MH_RUN/$label" --status-file "$MH_RUN/$label/status.json" \
    --duration "$MH_BOUND_S" $(mh_launch_args) -e "DRONE=$label" "$@" \
    >"$MH_RUN/$label/launcher.log" 2>&1 &
  MH_LAUNCHER_PID[$label]=$!
}

# mh_start_world [launcher args...]: world.yaml on host 1; stops when the sim ends.
mh_start_world() {
  mkdir -p "$MH_RUN/world"
  # shellcheck disable=SC2046
  "$(mh_launcher)" -f "$MH_REPO/deploy/compose/world.yaml" --netns "$(netns_name 1)" \
    --label world --log-dir "$MH_RUN/world" --status-file "$MH_RUN/world/status.json" \
    --duration "$MH_BOUND_S" --exit-code-from sim $(mh_launch_args) "$@" \
    >"$MH_RUN/world/launcher.log" 2>&1 &
  MH_LAUNCHER_PID[world]=$!
}

# mh_monitor HOST ARGS...: the monitor on host HOST (1 = world); in server mode a SUPER_CLIENT
# of the world's server (a plain client would not hear of the endpoints it does not match).
mh_monitor() {
  local host=$1 super=()
  shift
  [ "$MH_DISCOVERY" = server ] && super=(--super-client)
  netns_exec "$host" "${MH_MONITOR_WRAP[@]}" "$MH_BUILD/services/monitor/orcamesh_monitor" "${super[@]}" \
    --rt-priority "$MH_MONITOR_RT_PRIORITY" --domain "$MH_DOMAIN" --discovery "$MH_DISCOVERY" \
    --discovery-server "$(mh_world_addr):11811" --peers "$(mh_peers)" --transport "$MH_TRANSPORT" \
    --qos-file "$MH_REPO/deploy/qos/orcamesh_qos.xml" "$@"
}

# mh_stall_probe SECONDS: watches the machine itself for SECONDS in the background: a SCHED_FIFO
# 99 thread's wake-ups 5 ms or more late are stalls of the core it runs on (on a VM, the host
# taking it away; here 60 % of such time both cores stop at once; see
# common/observe/include/orcamesh/observe/stalls.hpp). They go to $MH_RUN/stalls.txt
# as they end, for the monitor's --stalls; mh_stall_probe_wait prints the probe's summary.
mh_stall_probe() {
  [ -x "$MH_BUILD/tests/pipeline/machine_stall_probe" ] || { echo "FAIL: machine_stall_probe is not built"; exit 1; }
  : >"$MH_RUN/stalls.txt"
  "$MH_BUILD/tests/pipeline/machine_stall_probe" --duration "$1" --threshold-ms 5 --out "$MH_RUN/stalls.txt" \
    >"$MH_RUN/stall_probe.txt" 2>&1 &
  MH_PROBE_PID=$!
}
mh_stall_probe_wait() {
  [ -n "${MH_PROBE_PID:-}" ] && wait "$MH_PROBE_PID"
  MH_PROBE_PID=""
  cat "$MH_RUN/stall_probe.txt"
}

# mh_wait_world SECONDS: waits for the world launcher; returns its exit code (124 on timeout).
mh_wait_world() {
  local pid=${MH_LAUNCHER_PID[world]} t=0
  while kill -0 "$pid" 2>/dev/null; do
    if [ "$t" -ge "$(($1 * 10))" ]; then return 124; fi
    sleep 0.1
    t=$((t + 1))
  done
  wait "$pid"
}

# mh_service_pid LABEL SERVICE: pid of the latest start of SERVICE under launcher LABEL.
mh_service_pid() {
  sed -n "s/.* $2: started pid \([0-9]*\).*/\1/p" "$MH_RUN/$1/launcher.log" | tail -n1
}

# mh_status LABEL SERVICE FIELD: a field of the launcher's status file (after it ended).
mh_status() {
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(next(s for s in d['services'] if s['name']==sys.argv[2])[sys.argv[3]])" \
    "$MH_RUN/$1/status.json" "$2" "$3"
}

# Stops every launcher (SIGTERM: they stop their services), waits up to 20 s, then removes
# the namespaces (which kills anything left inside). Idempotent.
mh_stop_all() {
  local label pid t
  if [ -n "${MH_PROBE_PID:-}" ]; then  # an interrupted test: the probe would run to its end
    kill -TERM "$MH_PROBE_PID" 2>/dev/null
    wait "$MH_PROBE_PID" 2>/dev/null
    MH_PROBE_PID=""
  fi
  for label in "${!MH_LAUNCHER_PID[@]}"; do
    kill -TERM "${MH_LAUNCHER_PID[$label]}" 2>/dev/null
  done
  for label in "${!MH_LAUNCHER_PID[@]}"; do
    pid=${MH_LAUNCHER_PID[$label]}
    t=0
    while kill -0 "$pid" 2>/dev/null && [ "$t" -lt 200 ]; do sleep 0.1; t=$((t + 1)); done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  MH_LAUNCHER_PID=()
  netns_cleanup
}

# True when no launcher and no service any launcher of this run started is still alive.
mh_no_process_left() {
  local pid left=0
  for pid in $(sed -n 's/.*: started pid \([0-9]*\).*/\1/p' "$MH_RUN"/*/launcher.log 2>/dev/null); do
    if [ -e "/proc/$pid" ] && ! grep -q '^State:.*Z' "/proc/$pid/status" 2>/dev/null; then
      echo "still running: pid $pid $(tr '\0' ' ' <"/proc/$pid/cmdline" 2>/dev/null)" >&2
      left=1
    fi
  done
  if pgrep -f "machine_stall_probe .*$MH_RUN/" >/dev/null; then
    echo "still running: the machine stall probe of $MH_RUN" >&2
    left=1
  fi
  [ "$left" -eq 0 ]
}

# mh_db: the ground-truth logger's database of this run ("" when there is none).
mh_db() { ls "$MH_RUN"/run/groundtruth_*.db 2>/dev/null | head -n1; }

# mh_finish FAILS: removes the run folder after a passing test, keeps it (and says where)
# after a failing one.
mh_finish() {
  if [ "$1" -eq 0 ]; then rm -rf "$MH_RUN"; else mh_log "logs kept in $MH_RUN"; fi
}

# mh_dump: the logs, for a failing test.
mh_dump() {
  local f
  for f in "$MH_RUN"/*/*.log; do
    [ -f "$f" ] || continue
    echo "----- $f (last 15 lines)"
    tail -n 15 "$f"
  done
}
