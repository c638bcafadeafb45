#!/usr/bin/env bash
# Validates every compose file of deploy/compose offline with `docker-compose config` (no
# engine needed) and checks the properties the deployment relies on.
# Usage: compose_config_test.sh REPO_ROOT ORCAMESH_LAUNCH
set -uo pipefail
root=${1:?usage: compose_config_test.sh REPO_ROOT ORCAMESH_LAUNCH}
launcher=${2:?usage: compose_config_test.sh REPO_ROOT ORCAMESH_LAUNCH}
compose_dir="$root/deploy/compose"
command -v docker-compose >/dev/null || { echo "FAIL: docker-compose is not installed (deploy/install-deps.sh installs it)"; exit 1; }

source "$root/tests/lib/check_cmd.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Every file, with the variables each needs, validates.
check "drone.yaml validates for drone1" env DRONE=drone1 docker-compose -f "$compose_dir/drone.yaml" config -q
check "drone.yaml validates for drone4 with peers discovery and UDP only" \
  env DRONE=drone4 ORCAMESH_DISCOVERY=peers ORCAMESH_PEERS=10.77.0.1,10.77.0.2 ORCAMESH_TRANSPORT=udp \
  docker-compose -f "$compose_dir/drone.yaml" config -q
check "world.yaml validates" docker-compose -f "$compose_dir/world.yaml" config -q
check "world.yaml validates with the four-drone profile" \
  docker-compose -f "$compose_dir/world.yaml" --profile four config -q
check "world.yaml validates with the eight-drone profile" \
  docker-compose -f "$compose_dir/world.yaml" --profile eight config -q
check "world.yaml validates with the twelve-drone profile" \
  docker-compose -f "$compose_dir/world.yaml" --profile twelve config -q
for f in "$compose_dir"/*.yaml; do
  check "$(basename "$f") validates with DRONE set" env DRONE=drone1 docker-compose -f "$f" config -q
done

# drone.yaml refuses to run without a drone id, naming the variable.
env -u DRONE docker-compose -f "$compose_dir/drone.yaml" config -q >"$tmp/err" 2>&1
rc=$?
check "drone.yaml without DRONE fails (rc $rc)" [ "$rc" -ne 0 ]
check "... and the message names DRONE" grep -q "set DRONE" "$tmp/err"

# The resolved files keep the settings the deployment relies on, for every service.
DRONE=drone2 docker-compose -f "$compose_dir/drone.yaml" config >"$tmp/drone.yaml"
docker-compose -f "$compose_dir/world.yaml" --profile twelve config >"$tmp/world.yaml"
props=$(cat <<'PY'
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
expect = sys.argv[2].split(",")
services = doc["services"]
bad = []
if sorted(services) != sorted(expect):
    bad.append("services %s, expected %s" % (sorted(services), sorted(expect)))
for name, s in services.items():
    if s.get("restart") not in ("always", "on-failure", "unless-stopped"):
        bad.append(name + ": no restart policy")
    env = s.get("environment") or {}
    vols = [v if isinstance(v, str) else "%s:%s:%s" % (v.get("source"), v.get("target"), "ro" if v.get("read_only") else "rw")
            for v in (s.get("volumes") or [])]
    if name != "discovery":
        # DDS Security by default: the material read-only at /run/secrets/orcamesh, not insecure.
        if env.get("ORCAMESH_SECURITY_DIR") != "/run/secrets/orcamesh":
            bad.append(name + ": ORCAMESH_SECURITY_DIR is not /run/secrets/orcamesh")
        if str(env.get("ORCAMESH_INSECURE")) not in ("0", "false", "False"):
            bad.append(name + ": insecure by default (ORCAMESH_INSECURE=%s)" % env.get("ORCAMESH_INSECURE"))
        if not any(v.endswith(":/run/secrets/orcamesh:ro") for v in vols):
            bad.append(name + ": no read-only security volume at /run/secrets/orcamesh (%s)" % vols)
    cmd = s.get("command") or []
    if name != "discovery":
        if "--discovery" not in cmd or "--domain" not in cmd:
            bad.append(name + ": no --discovery/--domain options")
        else:
            mode = cmd[cmd.index("--discovery") + 1]
            if mode not in ("server", "peers"):
                bad.append(name + ": default discovery %s needs multicast or stays on one host" % mode)
if bad: print("\n".join(bad))
sys.exit(1 if bad else 0)
PY
)
check "drone.yaml: detector, estimator, avoidance; restart, security, unicast discovery" \
  python3 -c "$props" "$tmp/drone.yaml" detector,estimator,avoidance
check "world.yaml: discovery, sim, pilots, logger, monitor, live view; restart, security, unicast discovery" \
  python3 -c "$props" "$tmp/world.yaml" \
  discovery,sim,pilot_drone1,pilot_drone2,pilot_drone3,pilot_drone4,pilot_drone5,pilot_drone6,pilot_drone7,pilot_drone8,pilot_drone9,pilot_drone10,pilot_drone11,pilot_drone12,groundtruth_logger,monitor,liveview
check "world.yaml: the live view serves on loopback unless told otherwise" \
  python3 -c 'import sys, yaml; c = yaml.safe_load(open(sys.argv[1]))["services"]["liveview"]["command"]; sys.exit(c[c.index("--listen") + 1] != "127.0.0.1:8090")' "$tmp/world.yaml"
check "drone.yaml's commands carry the drone id" grep -q -- "- drone2" "$tmp/drone.yaml"

# Confinement (deploy/compose/README.md): per file, one service owns the project's network and
# IPC namespaces (ipc: shareable, its own address on the deployment's external network) and
# every other joins it (ipc and network_mode "service:<owner>", and depends on it, so the
# launcher starts them in the same order); nothing of the host's (network, IPC, PID, user
# namespace), no privileged container; every service as the image's non-root user 10001:10001,
# cap_drop ALL and no capability added, no-new-privileges, a read-only root filesystem with a
# tmpfs /tmp; the real-time priority a service asks for within its rtprio limit; the only
# writable volume the logger's run folder.
confined=$(cat <<'PY'
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
services = doc["services"]
bad = []
owners = [n for n, s in services.items() if s.get("ipc") == "shareable"]
if len(owners) != 1:
    bad.append("one service with ipc: shareable expected, got %s" % owners)
owner = owners[0] if owners else None
def deps(name, seen=()):
    d = services[name].get("depends_on") or []
    d = list(d) if isinstance(d, (list, dict)) else []
    out = set(d)
    for x in d:
        if x not in seen:
            out |= deps(x, seen + (name,))
    return out
for name, s in services.items():
    for key in ("network_mode", "ipc", "pid", "userns_mode"):
        if str(s.get(key, "")) == "host":
            bad.append("%s: %s host" % (name, key))
    if s.get("privileged"):
        bad.append(name + ": privileged")
    if name == owner:
        if "network_mode" in s or not s.get("networks"):
            bad.append(name + ": the owner must be on the deployment's network, not in another's")
        if not s.get("shm_size"):
            bad.append(name + ": the owner sets no shm_size for the project's /dev/shm")
    else:
        want = "service:%s" % owner
        if s.get("ipc") != want or s.get("network_mode") != want:
            bad.append("%s: ipc %s, network_mode %s, expected %s for both" % (name, s.get("ipc"), s.get("network_mode"), want))
        if owner not in deps(name):
            bad.append("%s: does not depend on %s, whose namespaces it joins" % (name, owner))
    user = str(s.get("user", ""))
    if user != "10001:10001":
        bad.append("%s: user %r, expected the image's 10001:10001 (non-root)" % (name, user))
    if [str(c).upper() for c in s.get("cap_drop") or []] != ["ALL"]:
        bad.append("%s: cap_drop %s, expected [ALL]" % (name, s.get("cap_drop")))
    if s.get("cap_add"):
        bad.append("%s: cap_add %s (no service uses a capability)" % (name, s.get("cap_add")))
    if "no-new-privileges:true" not in (s.get("security_opt") or []):
        bad.append(name + ": no security_opt no-new-privileges:true")
    if s.get("read_only") is not True:
        bad.append(name + ": root filesystem not read-only")
    if "/tmp" not in [str(t).split(":")[0] for t in (s.get("tmpfs") or [])]:
        bad.append(name + ": no tmpfs /tmp")
    cmd = [str(a) for a in s.get("command") or []]
    if "--rt-priority" in cmd:
        prio = int(cmd[cmd.index("--rt-priority") + 1])
        limit = (s.get("ulimits") or {}).get("rtprio")
        limit = limit.get("hard") if isinstance(limit, dict) else limit
        if limit is None or prio > int(limit):
            bad.append("%s: --rt-priority %d above its rtprio limit %s" % (name, prio, limit))
    for v in s.get("volumes") or []:
        target = v.get("target") if isinstance(v, dict) else str(v).split(":")[1]
        ro = v.get("read_only") if isinstance(v, dict) else str(v).endswith(":ro")
        if not ro and not (name == "groundtruth_logger" and target == s.get("working_dir")):
            bad.append("%s: writable volume %s (only the logger's run folder may be)" % (name, target))
nets = doc.get("networks") or {}
if not nets or not all(n.get("external") for n in nets.values()):
    bad.append("networks %s: expected the deployment's external network" % nets)
if bad: print("\n".join(bad))
sys.exit(1 if bad else 0)
PY
)
# Every drone's file is drone.yaml with its DRONE (no file is generated per drone; the id is only
# in the commands): drone2's, resolved above, and drone8's, the last the world's profiles fly.
DRONE=drone8 docker-compose -f "$compose_dir/drone.yaml" config >"$tmp/drone8.yaml"
for f in drone drone8; do
  check "drone.yaml ($f): one namespace owner, non-root 10001, no capability, no-new-privileges, read-only, nothing of the host's" \
    python3 -c "$confined" "$tmp/$f.yaml"
done
check "world.yaml (profile twelve: every service): the same" python3 -c "$confined" "$tmp/world.yaml"
DRONE=drone3 ORCAMESH_ADDR=10.77.0.13 ORCAMESH_NETWORK=lan docker-compose -f "$compose_dir/drone.yaml" config >"$tmp/addr.yaml"
check "drone.yaml: ORCAMESH_ADDR and ORCAMESH_NETWORK reach the detector's network" \
  python3 -c "
import sys, yaml
d = yaml.safe_load(open(sys.argv[1]))
ok = d['services']['detector']['networks']['mesh']['ipv4_address'] == '10.77.0.13' and d['networks']['mesh']['name'] == 'lan'
sys.exit(0 if ok else 1)" "$tmp/addr.yaml"
# A service given the host's IPC would be caught: the check is not vacuous.
sed 's/ipc: service:detector/ipc: host/' "$tmp/drone.yaml" >"$tmp/host_ipc.yaml"
check "the confinement check refuses a service with ipc: host" bash -c "! python3 -c \"\$1\" '$tmp/host_ipc.yaml' >/dev/null" _ "$confined"
grep -v "user: 10001:10001" "$tmp/drone.yaml" >"$tmp/root.yaml"
check "the confinement check refuses a service without the non-root user" bash -c "! python3 -c \"\$1\" '$tmp/root.yaml' >/dev/null" _ "$confined"

# One source of core parameters: every drone service (detector, estimator, avoidance) and the
# world's sim, pilots and logger read the same plain scenario file (a mesh trial's is written by
# orcamesh_experiments --write-trial), as the in-process trial runner does; none is given a trial
# index or experiment file (--trial), and no drone service a parameter file of its own (--config).
same_params=$(cat <<'PY'
import sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
names = sys.argv[2].split(",")
scenario = sys.argv[3]
bad = []
for name in names:
    cmd = [str(a) for a in doc["services"][name]["command"]]
    if cmd.count("--scenario") != 1 or cmd[cmd.index("--scenario") + 1] != scenario:
        bad.append("%s: --scenario should be %s once in %s" % (name, scenario, cmd))
    if "--trial" in cmd:
        bad.append(name + ": has --trial (a trial is a plain scenario file of its own)")
    if "--config" in cmd:
        bad.append(name + ": has --config (core parameters must come from the scenario)")
if bad: print("\n".join(bad))
sys.exit(1 if bad else 0)
PY
)
check "drone.yaml: detector, estimator, avoidance default to --scenario head_on.yaml, no --trial, no --config" \
  python3 -c "$same_params" "$tmp/drone.yaml" detector,estimator,avoidance /etc/orcamesh/scenarios/head_on.yaml
DRONE=drone2 ORCAMESH_SCENARIO=/var/lib/orcamesh/trial_007.yaml \
  docker-compose -f "$compose_dir/drone.yaml" config >"$tmp/drone_trial.yaml"
check "drone.yaml: ORCAMESH_SCENARIO reaches all three drone services" \
  python3 -c "$same_params" "$tmp/drone_trial.yaml" detector,estimator,avoidance /var/lib/orcamesh/trial_007.yaml
ORCAMESH_SCENARIO=/var/lib/orcamesh/trial_007.yaml \
  docker-compose -f "$compose_dir/world.yaml" --profile twelve config >"$tmp/world_trial.yaml"
check "world.yaml: the same ORCAMESH_SCENARIO reaches the sim, every pilot and the logger" \
  python3 -c "$same_params" "$tmp/world_trial.yaml" \
  sim,pilot_drone1,pilot_drone2,pilot_drone3,pilot_drone4,pilot_drone5,pilot_drone6,pilot_drone7,pilot_drone8,pilot_drone9,pilot_drone10,pilot_drone11,pilot_drone12,groundtruth_logger \
  /var/lib/orcamesh/trial_007.yaml

# The launcher reads the same files to the same services and commands as docker-compose.
cmp_services() {  # file profile-args... : same service names and argv as docker-compose config
  local f=$1
  shift
  DRONE=drone2 "$launcher" -f "$f" "$@" --dry-run >"$tmp/dry" || return 1
  DRONE=drone2 docker-compose -f "$f" "$@" config >"$tmp/dc" || return 1
  python3 - "$tmp/dry" "$tmp/dc" <<'PY'
import shlex, sys, yaml
dry, dc = sys.argv[1], sys.argv[2]
launch = {}
name = None
for line in open(dry):
    if not line.startswith(" "):
        name = line.strip().rstrip(":")
    elif line.strip().startswith("command:"):
        launch[name] = shlex.split(line.strip()[len("command:"):])
compose = {n: [str(a) for a in s["command"]] for n, s in yaml.safe_load(open(dc))["services"].items()}
if launch != compose:
    for n in sorted(set(launch) | set(compose)):
        if launch.get(n) != compose.get(n):
            print("differs:", n, launch.get(n), compose.get(n))
    sys.exit(1)
PY
}
check "launcher and docker-compose agree on drone.yaml" cmp_services "$compose_dir/drone.yaml"
check "launcher and docker-compose agree on world.yaml (profile twelve: every service)" \
  cmp_services "$compose_dir/world.yaml" --profile twelve

# Profiles select the pilots (docker-compose config lists every service whatever the profile,
# so this is checked on the launcher, which applies them as docker-compose up does).
pilots() { "$launcher" -f "$compose_dir/world.yaml" "$@" --dry-run | grep -c '^pilot_drone'; }
check "world.yaml runs 2 pilots by default" [ "$(pilots)" = 2 ]
check "world.yaml runs 4 pilots with --profile four" [ "$(pilots --profile four)" = 4 ]
check "world.yaml runs 8 pilots with --profile eight" [ "$(pilots --profile eight)" = 8 ]
check "world.yaml runs 12 pilots with --profile twelve" [ "$(pilots --profile twelve)" = 12 ]

[ "$fails" -eq 0 ] && echo "compose config: all passed" || echo "compose config: $fails failed"
[ "$fails" -eq 0 ]
