#!/usr/bin/env bash
# Scale benchmark of the whole mesh on this machine: N drones (each on its own namespace host,
# the world on another) fly through a common centre from a circle, everything started from the
# compose files through orcamesh_launch. Per N it prints CPU and peak memory per service, the
# simulator's real-time slips, the detections rate, and the control-path latency: image stamp ->
# cmd_velocity written, each frame followed through detections and relative_states by
# tests/pipeline/control_path_latency from the writers' DDS source stamps (one machine, one
# clock: the observer's own scheduling does not count); also the command's age when the
# simulator's physics step applies it (its stamp is the avoidance's newest input) and the age
# the monitor sees (reception minus stamp, which includes the monitor's own scheduling).
# Real time is taken to hold when the simulator did not slip in flight (a slip in the first 2 s
# of world time, while 30-odd processes start at once, is reported but not counted), every
# drone's detections run at >= 29 Hz by its detector's own counter (mesh/stats, over the
# monitor's window; the monitor itself takes no image payloads), the command's age when the
# vehicle applies it has a p99 under 50 ms, the mesh uses at most 1.4 cores in flight
# (cpu_window.py, over the same window), and the pipeline issue's latency targets hold
# for image stamp -> cmd_velocity: median within the detector's own time per frame plus 2 ms,
# p99 under one camera period (33 ms). The drones' cameras are spread over the camera period
# (drones[k].camera_phase = k/N): independent drones' cameras are not synchronised.
# A SCHED_FIFO 99 probe (tests/pipeline/machine_stall_probe) records when the machine itself
# stops (wake-ups >= 5 ms late: the hypervisor or the kernel, nothing a process can preempt);
# the same targets are also judged over the frames no such stall touched, reported beside the
# verdict over all frames.
#
#   bench_scale.sh BUILD_DIR [N ...]      default N: 2 4 6 8        (root needed)
#
# Environment: MH_ONE_HOST=1 puts every drone on the world's host (one machine, images over
# shared memory) instead of one host each; MH_DISCOVERY=peers (default) | server; NETNS_MTU
# (default 9000) sets the links' MTU; BENCH_KEEP=1 keeps each run's folder (logs, status files);
# BENCH_WARMUP_S (default 4) is the observers' warm-up (the flight lasts it + 16 s);
# BENCH_SENSING=deploy/scenarios/sensing/X.yaml gives every drone that option's camera rig;
# BENCH_STATES_ON=frames runs every estimator with --states-on frames (relative_states, and so the
# avoidance's commands, at 30 Hz instead of 90: drone.yaml's ORCAMESH_STATES_ON).
set -uo pipefail
source "$(dirname "$0")/mesh_hosts.sh"
build=${1:?usage: bench_scale.sh BUILD_DIR [N ...]}
shift
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(2 4 6 8)
here=$(cd "$(dirname "$0")" && pwd)
summary=$(mktemp)

for n in "${counts[@]}"; do
  (
    MH_BOUND_S=90
    # The observers' warm-up, s (BENCH_WARMUP_S; default 4): with DDS Security every pair of
    # participants authenticates first, which takes longer than 4 s at 6 drones or more.
    warm=${BENCH_WARMUP_S:-4}
    MH_BOUND_S=$((warm + 86))
    mh_init "$build" "$n"
    scen="$MH_RUN/circle_$n.yaml"
    python3 - "$MH_REPO/deploy/scenarios/head_on.yaml" "$n" "$scen" $((warm + 16)) "$warm" <<'PY'
import math, os, sys, yaml
base = yaml.safe_load(open(sys.argv[1]))
n = int(sys.argv[2])
warm_s = int(sys.argv[5])
template = base["drones"][0]
drones = []
for k in range(n):
    a = 2 * math.pi * k / n
    x, y = 4.0 * math.cos(a), 4.0 * math.sin(a)
    d = dict(template)
    d["name"] = f"drone{k + 1}"
    d["start"] = {"position_m": [round(-x, 3), round(-y, 3), 2.0], "yaw_deg": round(math.degrees(a), 1)}
    # The drones set off as much later as the warm-up is longer than the default 4 s, so the
    # encounter falls in the observers' window whatever BENCH_WARMUP_S is (with the same start
    # and a longer warm-up, the window saw drones that had passed each other, and no tag).
    start_s = template["pilot"]["start_time_s"] + max(0, warm_s - 4)
    d["pilot"] = dict(template["pilot"], direction=[round(math.cos(a), 4), round(math.sin(a), 4), 0],
                      start_time_s=start_s)
    # Independent drones' cameras are not synchronised: spread their frames over the period.
    d["camera_phase"] = round(k / n, 4)
    d.pop("tags", None)
    drones.append(d)
base["drones"] = drones
base["duration_s"] = int(sys.argv[4])
if os.environ.get("BENCH_SENSING"):  # a sensing option's camera rig (deploy/scenarios/sensing/)
    sensing = yaml.safe_load(open(os.environ["BENCH_SENSING"]))
    if "rig" not in sensing:
        sys.exit(f"BENCH_SENSING={os.environ['BENCH_SENSING']}: no rig: section")
    base["rig"] = sensing["rig"]
yaml.safe_dump(base, open(sys.argv[3], "w"), sort_keys=False)
PY
    for ((k = 1; k <= n; k++)); do
      mh_start_drone "$k" -e "ORCAMESH_SCENARIO=$scen" -e "ORCAMESH_STATES_ON=${BENCH_STATES_ON:-inputs}"
    done
    world=(discovery sim groundtruth_logger)
    for ((k = 1; k <= n; k++)); do world+=("pilot_drone$k"); done
    profile=eight
    [ "$n" -gt 8 ] && profile=twelve  # the pilots of drone9..12 (world.yaml)
    mh_start_world -e "ORCAMESH_SCENARIO=$scen" --profile "$profile" "${world[@]}"
    # The monitor runs outside the launchers: its CPU and peak memory come from this wrapper.
    MH_MONITOR_WRAP=(python3 -c 'import resource, subprocess, sys
rc = subprocess.call(sys.argv[2:])
r = resource.getrusage(resource.RUSAGE_CHILDREN)
open(sys.argv[1], "w").write(f"{r.ru_utime + r.ru_stime:.2f} {r.ru_maxrss / 1024:.1f}\n")
sys.exit(rc)' "$MH_RUN/monitor_rusage.txt")
    # Control-path latency from the writers' DDS source stamps (one machine, one clock), so the
    # observer's own scheduling does not count (tests/pipeline/control_path_latency.cpp).
    observe=()
    for ((k = 1; k <= n; k++)); do observe+=(--observe "drone$k"); done
    # When the machine itself stops (a SCHED_FIFO 99 thread's late wake-ups), so the frames
    # those stalls hit can be told apart (tests/pipeline/machine_stall_probe.cpp).
    mh_stall_probe $((warm + 10 + 5))  # the observers' warm-up + window, and their start-up
    # Both observers run SCHED_FIFO below the control path, as the flights' monitor does
    # (MH_MONITOR_RT_PRIORITY, mesh_hosts.sh): time-shared, a secured mesh starves them.
    observer_rt=()
    if [ "$MH_MONITOR_RT_PRIORITY" -gt 0 ] && chrt -f "$MH_MONITOR_RT_PRIORITY" true 2>/dev/null; then
      observer_rt=(chrt -f "$MH_MONITOR_RT_PRIORITY")
    fi
    netns_exec 1 "${observer_rt[@]}" "$MH_BUILD/tests/pipeline/control_path_latency" "${observe[@]}" --domain "$MH_DOMAIN" \
      --discovery "$MH_DISCOVERY" --discovery-server "$(mh_world_addr):11811" --peers "$(mh_peers)" \
      --transport "$MH_TRANSPORT" --qos-file "$MH_REPO/deploy/qos/orcamesh_qos.xml" --warmup "$warm" --duration $((warm + 10)) \
      --stalls "$MH_RUN/stalls.txt" \
      >"$MH_RUN/latency.txt" 2>&1 &
    latency_pid=$!
    # The mesh's own CPU over the same window (the flight only, from /proc; tests/multihost/cpu_window.py).
    python3 "$here/cpu_window.py" --warmup "$warm" --duration 10 --out "$MH_RUN/cpu_window.txt" &
    cpu_pid=$!
    # The monitor takes no image payloads (BENCH_MONITOR_IMAGES=1: it does): the images' and
    # detections' rates come from the services' own counters (own_counters in its report).
    monitor_images=(--no-images)
    [ "${BENCH_MONITOR_IMAGES:-0}" = 1 ] && monitor_images=()
    mh_monitor 1 --once --warmup "$warm" --settle-max 5 --duration 10 --check-isolation "${monitor_images[@]}" --json "$MH_RUN/report.json" >/dev/null 2>&1
    wait "$latency_pid"
    wait "$cpu_pid"
    mh_stall_probe_wait >/dev/null
    mh_wait_world 60
    mh_stop_all
    echo "=== $n drones"
    python3 "$here/resources.py" "$MH_RUN"
    echo "--- in flight (the monitor's 10 s window, /proc):"
    cat "$MH_RUN/cpu_window.txt" 2>/dev/null
    read -r mon_cpu mon_rss <"$MH_RUN/monitor_rusage.txt" 2>/dev/null || { mon_cpu=?; mon_rss=?; }
    echo "monitor ($((warm + 10)) s: $warm s warm-up, 10 s measured): cpu_s $mon_cpu, peak rss $mon_rss MiB"
    # No final line: the sim did not finish the 20 s scenario within the bound (fell behind).
    slips=$(sed -n 's/.*slips=\([0-9]*\).*/\1/p' "$MH_RUN/world/sim.log")
    MH_REPO="$MH_REPO" python3 - "$MH_RUN/report.json" "$n" "${slips:-?}" "$MH_RUN" <<'PY' | tee -a "$summary"
import glob, json, os, re, sys
import yaml
j = json.load(open(sys.argv[1]))
n, slips, run = int(sys.argv[2]), sys.argv[3], sys.argv[4]
sim = open(run + "/world/sim.log", errors="replace").read()
slip_times = [float(x) for x in re.findall(r"slip \d+ at t=([0-9.]+) s", sim)]
startup_slips = sum(1 for x in slip_times if x < 2.0)
flight_slips = int(slips) - startup_slips if slips.isdigit() else None
m = re.search(r"cmd_age_median_ms=(\S+) cmd_age_p99_ms=(\S+)", sim)
act_med, act_p99 = (float(m.group(1)), float(m.group(2))) if m else (float("nan"), float("nan"))
lat = open(run + "/latency.txt", errors="replace").read() if os.path.exists(run + "/latency.txt") else ""
m = re.search(r"^all: image_stamp->cmd_velocity_written\s+n=(\d+) median_ms=(\S+) p99_ms=(\S+)", lat, re.M)
cmd_n, cmd_med, cmd_p99 = (int(m.group(1)), float(m.group(2)), float(m.group(3))) if m else (0, float("nan"), float("nan"))
m = re.search(r"^all: image_published->cmd_velocity_written\s+n=(\d+) median_ms=(\S+) p99_ms=(\S+)", lat, re.M)
pub_med, pub_p99 = (float(m.group(2)), float(m.group(3))) if m else (float("nan"), float("nan"))
m = re.search(r"^all: image_stamp->cmd_velocity_outside_stalls\s+n=(\d+) median_ms=(\S+) p99_ms=(\S+)", lat, re.M)
clear_n, clear_med, clear_p99 = (int(m.group(1)), float(m.group(2)), float(m.group(3))) if m else (0, float("nan"), float("nan"))
m = re.search(r"^all: .*frames_in_machine_stalls=(\d+)", lat, re.M)
in_stall = int(m.group(1)) if m else -1
probe = open(run + "/stall_probe.txt", errors="replace").read() if os.path.exists(run + "/stall_probe.txt") else ""
m = re.search(r"(SCHED_FIFO|time-shared) .*stalls=(\d+) stalled_ms=(\S+) max_late_ms=(\S+)", probe)
stall_text = (f"{m.group(2)} machine stalls >= 5 ms ({m.group(3)} ms in all, longest {m.group(4)} ms; "
              f"{m.group(1)} probe)") if m else "machine stalls not measured"
t = {x["topic"]: x for x in j["topics"]}
# What the monitor received (it may fall behind when the mesh takes both cores) and what each drone's own counters
# say over the same window (mesh/stats): the detector's detections written, its images taken.
det = [t.get(f"rt/drone{k}/detections", {}).get("rate_hz") for k in range(1, n + 1)]
def own(topic, participant, writer):
    for e in t.get(topic, {}).get("own_counters", []):
        if e["participant"] == participant and e["writer"] == writer:
            return e["rate_hz"]
    return None
# One detections sample per camera frame: per camera, with a rig (BENCH_SENSING) of several.
cameras = len(yaml.safe_load(open(os.environ["BENCH_SENSING"]))["rig"]) if os.environ.get("BENCH_SENSING") else 1
own_det = [own(f"rt/drone{k}/detections", f"drone{k}/detector", True) for k in range(1, n + 1)]
own_det = [d / cameras if d is not None else None for d in own_det]
own_img = [own(f"rt/drone{k}/camera/image", f"drone{k}/detector", False) for k in range(1, n + 1)]
flight_cores = float("nan")
if os.path.exists(run + "/cpu_window.txt"):
    m = re.search(r"^total cores=(\S+)", open(run + "/cpu_window.txt").read(), re.M)
    flight_cores = float(m.group(1)) if m else float("nan")
ages = [t.get(f"rt/drone{k}/cmd_velocity", {}).get("age_ms", {}) for k in range(1, n + 1)]
med = max((a.get("median") or 0) for a in ages)
p99 = max((a.get("p99") or 0) for a in ages)
cpu, wall = 0.0, 0.0
for f in glob.glob(run + "/*/status.json"):
    for s in json.load(open(f))["services"]:
        cpu += s.get("cpu_s", 0)
        wall = max(wall, s.get("wall_s", 0))
# The pipeline issue's targets: median within the detector's time plus 2 ms (the detector's own
# median time per frame, median_detect_ms of its counters line, median over drones), p99 under 33 ms.
det_ms = []
sys.path.insert(0, os.path.join(os.environ.get("MH_REPO", "."), "tests", "lib"))
import counters  # the services' counters line, read one way
for f in glob.glob(run + "/drone*/detector.log"):
    p = counters.last_in(f)
    if p and "median_detect_ms" in p[2]:
        det_ms.append(p[2]["median_detect_ms"])
det_ms = sorted(det_ms)[len(det_ms) // 2] if det_ms else float("nan")
# Issue 17's bar: no slip in flight, every drone's own detections >= 29 Hz, the command's age when
# the vehicle applies it p99 < 50 ms, the mesh at most 1.4 cores in flight; and the pipeline
# latency targets.
rates_ok = (flight_slips == 0 and all(d is not None and d >= 29.0 for d in own_det)
            and act_p99 < 50.0 and flight_cores <= 1.4)
realtime = rates_ok and cmd_p99 < 33 and cmd_med <= det_ms + 2.0
# The same targets over the frames no machine stall touched: what the mesh does when the
# machine runs it (a stalled core runs nothing, whatever its priority; no scheduling of ours can avoid it).
realtime_clear = rates_ok and clear_n > 0 and clear_p99 < 33 and clear_med <= det_ms + 2.0
print(f"N={n} ({'one host' if os.environ.get('MH_ONE_HOST') == '1' else 'a host per drone'}, "
      f"{os.environ.get('MH_DISCOVERY', 'peers')} discovery, MTU {os.environ.get('NETNS_MTU', '9000')}, "
      f"states on {os.environ.get('BENCH_STATES_ON', 'inputs')}): "
      f"sim slips {slips} ({startup_slips} at start-up), detections Hz per camera ({cameras} a drone) by the drones' own counters "
      f"{['%.1f' % d if d is not None else '-' for d in own_det]} (images taken {['%.1f' % d if d is not None else '-' for d in own_img]}; "
      f"at the monitor {['%.1f' % d if d else '-' for d in det]}), mesh in flight {flight_cores:.2f} cores, "
      f"image stamp->cmd_velocity written median {cmd_med:.1f} ms (detector {det_ms:.1f} ms + 2 = target) "
      f"p99 {cmd_p99:.1f} ms ({cmd_n} frames; "
      f"from image published: {pub_med:.1f} / {pub_p99:.1f} ms), cmd age at actuation {act_med:.1f} / {act_p99:.1f} ms; "
      f"cmd age at the monitor median(max over drones) {med:.1f} ms p99 {p99:.1f} ms, total CPU {cpu:.1f} s over {wall:.1f} s, "
      f"isolation {'ok' if j['isolation']['ok'] else 'VIOLATED'}, real time: {'yes' if realtime else 'no'}; "
      f"{stall_text}: {in_stall} frames touched, the other {clear_n}: median {clear_med:.1f} ms p99 {clear_p99:.1f} ms, "
      f"real time outside machine stalls: {'yes' if realtime_clear else 'no'}")
PY
    if [ "${BENCH_KEEP:-0}" = 1 ]; then echo "=== kept $MH_RUN"; else rm -rf "$MH_RUN"; fi
  )
done
echo "=== summary"
cat "$summary"
rm -f "$summary"
