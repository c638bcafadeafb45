#!/usr/bin/env bash
# One trial of an experiment flown twice: in process (orcamesh_experiments, simulated time) and
# through the mesh on this host (every service a process; the drones' detector, estimator and
# avoidance from deploy/compose/drone.yaml through orcamesh_launch, the logger from world.yaml;
# orcamesh_sim and the pilots started directly), every process reading trial K's plain scenario
# (orcamesh_experiments EXPERIMENT --write-trial K). Prints both results side by side: they are
# not identical (the mesh runs on wall-clock timing, threads and DDS), only close.
#
#   tests/pipeline/compare_trial.sh BUILD_DIR [EXPERIMENT] [K]
#   default: deploy/scenarios/experiments/ci_head_on_small.yaml, trial 0
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: compare_trial.sh BUILD_DIR [EXPERIMENT] [K]}" && pwd)
exp=$(cd "$(dirname "${2:-$root/deploy/scenarios/experiments/ci_head_on_small.yaml}")" && pwd)/$(basename "${2:-ci_head_on_small.yaml}")
k=${3:-0}
mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/pipeline_trial.XXXXXX")
source "$root/tests/lib/dds_domain.sh"
dds_domain_take 180 214
scenario=$run/scenario.yaml
"$build/common/trial/orcamesh_experiments" "$exp" --write-trial "$k" --out "$scenario" --quiet ||
  { echo "compare: cannot write trial $k of $exp"; exit 1; }
echo "compare: trial $k of $exp (as $scenario); run folder $run, DDS domain $domain"

# In process: the first K+1 trials, trial K's row.
"$build/common/trial/orcamesh_experiments" "$exp" --limit $((k + 1)) --threads 1 --out "$run/inproc" --no-plots --quiet \
  >"$run/inproc.log" 2>&1 || { echo "compare: orcamesh_experiments failed"; tail "$run/inproc.log"; }

# Through the mesh.
launch="$build/common/launcher/orcamesh_launch"
source "$root/tests/lib/security.sh"
orcamesh_security_for_run "$run/security" drone1 drone2 || exit 1
# shellcheck disable=SC2206
common=($ORCAMESH_SECURITY_LAUNCH_ARGS --bin-dir "$build/services" --map "/etc/orcamesh=$root/deploy" --map "/var/lib/orcamesh=$run/db"
        -e ORCAMESH_DISCOVERY=localhost -e ORCAMESH_DOMAIN=$domain
        -e "ORCAMESH_SCENARIO=$scenario" --duration 60)
mkdir -p "$run/db" "$run/world" "$run/drone1" "$run/drone2"
pids=()
for d in drone1 drone2; do
  DRONE=$d "$launch" -f "$root/deploy/compose/drone.yaml" --label "$d" --log-dir "$run/$d" "${common[@]}" \
    2>"$run/$d/launcher.log" &
  pids+=($!)
done
"$launch" -f "$root/deploy/compose/world.yaml" --label world --log-dir "$run/world" "${common[@]}" groundtruth_logger \
  2>"$run/world/launcher.log" &
pids+=($!)
sleep 2
mesh_args=(--discovery localhost --domain "$domain")
for d in drone1 drone2; do
  "$build/services/pilot/orcamesh_pilot" --scenario "$scenario" --drone "$d" "${mesh_args[@]}" \
    >"$run/world/pilot_$d.log" 2>&1 &
  pids+=($!)
done
timeout -s TERM 90 "$build/services/sim/orcamesh_sim" --scenario "$scenario" "${mesh_args[@]}" \
  --start-gate drones,pilots,logger >"$run/world/sim.log" 2>&1
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done

echo "== in process (trial $k):"
python3 - "$run/inproc" "$k" <<'PY'
import csv, glob, sys
for f in glob.glob(sys.argv[1] + "/*/outcomes.csv"):
    for row in csv.DictReader(open(f)):
        if row.get("trial", row.get("trial_index")) == sys.argv[2]:
            print("  " + ", ".join(f"{k}={v}" for k, v in row.items()))
PY
echo "== mesh (trial $k):"
python3 "$root/deploy/flight_report.py" "$run" --score-log "$build/common/scoring/orcamesh_score_log" | grep -v "^monitor\|no monitor\|FAILED"
echo "compare: logs in $run"
