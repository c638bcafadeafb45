#!/usr/bin/env bash
# Validates every compose file of deploy/compose offline with `docker-compose config` (no
# engine needed) and checks the properties the deployment relies on.
# Usage: compose_config_test.sh REPO_ROOT ORCAMESH_LAUNCH
set -uo pipefail
root=${1:?usage: compose_config_test.sh REPO_ROOT ORCAMESH_LAUNCH}
launcher=${2:?usage: compose_config_test.sh REPO_ROOT ORCAMESH_LAUNCH}
compose_dir="$root/deploy/compose"
command -v docker-compose >/dev/null || { echo "FAIL: docker-compose is not installed (deploy/install-deps.sh installs it)"; exit 1; }

fails=0
check() {
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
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
docker-compose -f "$compose_dir/world.yaml" --profile eight config >"$tmp/world.yaml"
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
    if s.get("network_mode") != "host" or s.get("ipc") != "host":
        bad.append(name + ": needs network_mode host and ipc host (SHM across containers)")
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
check "drone.yaml: detector, estimator, avoidance; restart, host network+ipc, server discovery" \
  python3 -c "$props" "$tmp/drone.yaml" detector,estimator,avoidance
check "world.yaml: discovery, sim, pilots, logger, monitor; restart, host network+ipc, server discovery" \
  python3 -c "$props" "$tmp/world.yaml" \
  discovery,sim,pilot_drone1,pilot_drone2,pilot_drone3,pilot_drone4,pilot_drone5,pilot_drone6,pilot_drone7,pilot_drone8,groundtruth_logger,monitor
check "drone.yaml's commands carry the drone id" grep -q -- "- drone2" "$tmp/drone.yaml"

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
  docker-compose -f "$compose_dir/world.yaml" --profile eight config >"$tmp/world_trial.yaml"
check "world.yaml: the same ORCAMESH_SCENARIO reaches the sim, every pilot and the logger" \
  python3 -c "$same_params" "$tmp/world_trial.yaml" \
  sim,pilot_drone1,pilot_drone2,pilot_drone3,pilot_drone4,pilot_drone5,pilot_drone6,pilot_drone7,pilot_drone8,groundtruth_logger \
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
check "launcher and docker-compose agree on world.yaml (profile eight: every service)" \
  cmp_services "$compose_dir/world.yaml" --profile eight

# Profiles select the pilots (docker-compose config lists every service whatever the profile,
# so this is checked on the launcher, which applies them as docker-compose up does).
pilots() { "$launcher" -f "$compose_dir/world.yaml" "$@" --dry-run | grep -c '^pilot_drone'; }
check "world.yaml runs 2 pilots by default" [ "$(pilots)" = 2 ]
check "world.yaml runs 4 pilots with --profile four" [ "$(pilots --profile four)" = 4 ]
check "world.yaml runs 8 pilots with --profile eight" [ "$(pilots --profile eight)" = 8 ]

[ "$fails" -eq 0 ] && echo "compose config: all passed" || echo "compose config: $fails failed"
[ "$fails" -eq 0 ]
