#!/usr/bin/env bash
# Flies a batch of an experiment's trials through the whole mesh of processes on this machine
# and writes the same report as the in-process runner (orcamesh_experiments), marked "through
# the mesh": Table I beside the paper's, outcomes.csv, error_bins.csv, the figures, results.md.
#
#   deploy/run-experiment-mesh.sh [options] EXPERIMENT.yaml
#     --build DIR            build tree (default: build)
#     --trials A..B          trials A to B of the experiment, inclusive (default: all)
#     --limit N              the first N trials (0..N-1)
#     --run DIR              run folder, one sub-folder per trial (default:
#                            BUILD/run/mesh-<experiment>-<utc>)
#     --out DIR              report folder (default: RUN/report)
#     --compare-in-process   also run the same trials in process and report them side by side
#     --no-plots             no matplotlib figures
#     --domain D             DDS domain of the batch (default: 200 + PID % 30)
#     --transport T          shm_udp (default, as deployed) | udp
#     --max-failed N         stop the batch after N failed trials (default 0: never)
#     --no-namespaces        run the trials in the host's PID namespace and /dev/shm
#
# Per trial K, everything from scratch and on loopback (ORCAMESH_DISCOVERY=localhost, the
# batch's own DDS domain):
#   0. trial K as a plain scenario file: `orcamesh_experiments EXPERIMENT --write-trial K --out
#      RUN/trial_K/scenario.yaml` (trial K's seed, start offsets and pilot speeds, and the
#      experiment's pipeline: section: exactly the trial, and the drones' core parameters, the
#      in-process runner flies as trial K);
#   1. each cooperative drone's detector, estimator and avoidance from drone.yaml, then the
#      ground-truth logger, the simulator and the pilots from deploy/compose/world.yaml, every
#      one through orcamesh_launch with ORCAMESH_SCENARIO=RUN/trial_K/scenario.yaml (no process
#      reads the experiment file); the logger writes RUN/trial_K/db/groundtruth_*.db;
#   2. the world's launcher ends when the simulator ends (--exit-code-from sim) or after the
#      scenario's duration + 30 s (a timeout); then the drones are stopped;
#   3. the trial is recorded in RUN/trial_K/trial.txt: ok, or failed with the reason (the sim
#      crashed or was restarted, exited non-zero, did not end in time, printed no result; the
#      logger was restarted); a failed trial is reported as failed, never skipped;
#   4. every process of the trial must be gone and no shared-memory segment left: when this
#      runs as root (or may make user namespaces), each trial runs in a PID namespace with a
#      private /dev/shm (tmpfs), so nothing can outlive it and other users of the machine's
#      /dev/shm are neither counted nor touched; the counts found before leaving it are
#      recorded (processes_left, shm_left). Without namespaces the trial runs in the host's,
#      and processes of the batch's domain and Fast DDS port files of its ports are counted.
# A progress line per trial: k/N, elapsed, ETA, the trial's outcome and the running tally.
# At the end: orcamesh_experiments EXPERIMENT --from-logs RUN --out OUT (the scoring and
# report code of the in-process batch). Exit status 0 when every trial ran and was scored.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
range="" limit="" run="" out="" compare=0 plots=1 domain="" transport=shm_udp max_failed=0 exp="" try_ns=1
usage() { sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --trials) range=$2; shift 2 ;;
    --limit) limit=$2; shift 2 ;;
    --run) run=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --compare-in-process) compare=1; shift ;;
    --no-plots) plots=0; shift ;;
    --domain) domain=$2; shift 2 ;;
    --transport) transport=$2; shift 2 ;;
    --max-failed) max_failed=$2; shift 2 ;;
    --no-namespaces) try_ns=0; shift ;;
    -h|--help) usage ;;
    -*) echo "run-experiment-mesh: unknown option $1" >&2; usage ;;
    *) [ -z "$exp" ] || usage; exp=$1; shift ;;
  esac
done
[ -n "$exp" ] || usage
[ -f "$exp" ] || { echo "run-experiment-mesh: no experiment file $exp" >&2; exit 2; }
exp=$(cd "$(dirname "$exp")" && pwd)/$(basename "$exp")
build=$(cd "$build" && pwd) || exit 2
launch=$build/common/launcher/orcamesh_launch
experiments=$build/common/trial/orcamesh_experiments
for exe in "$launch" "$experiments" "$build/services/sim/orcamesh_sim" "$build/services/pilot/orcamesh_pilot" \
           "$build/services/groundtruth_logger/orcamesh_groundtruth_logger" "$build/services/detector/orcamesh_detector" \
           "$build/services/estimator/orcamesh_estimator" "$build/services/avoidance/orcamesh_avoidance"; do
  [ -x "$exe" ] || { echo "run-experiment-mesh: $exe is not built" >&2; exit 2; }
done

# name, number of trials, duration of a trial (s), drone names, cooperative drones (a drone
# with `cooperative: false` runs no on-board services, as in the in-process runner: the sim
# flies it on its pilot's preferred velocity)
read -r name ntrials duration drones coop < <(python3 - "$exp" <<'PY'
import os, sys, yaml
doc = yaml.safe_load(open(sys.argv[1]))
e = doc["experiment"]
sc = yaml.safe_load(open(os.path.join(os.path.dirname(sys.argv[1]), e["scenario"])))
print(e["name"], e.get("trials", 1), e.get("duration_s", sc.get("duration_s", 20)),
      ",".join(d["name"] for d in sc["drones"]),
      ",".join(d["name"] for d in sc["drones"] if d.get("cooperative", True)) or "-")
PY
) || { echo "run-experiment-mesh: cannot read $exp" >&2; exit 2; }
[ -n "${coop:-}" ] || { echo "run-experiment-mesh: cannot read $exp" >&2; exit 2; }
[ "$coop" = - ] && coop=""

first=0 last=$((ntrials - 1))
if [ -n "$range" ]; then
  [[ "$range" =~ ^([0-9]+)\.\.([0-9]+)$ ]] || { echo "run-experiment-mesh: --trials expects A..B" >&2; exit 2; }
  first=${BASH_REMATCH[1]} last=${BASH_REMATCH[2]}
elif [ -n "$limit" ]; then
  last=$((limit - 1))
fi
if [ "$first" -gt "$last" ] || [ "$last" -ge "$ntrials" ]; then
  echo "run-experiment-mesh: trials $first..$last: the experiment has trials 0..$((ntrials - 1))" >&2
  exit 2
fi
total=$((last - first + 1))
domain=${domain:-$((200 + $$ % 30))}
run=${run:-$build/run/mesh-$name-$(date -u +%Y%m%dT%H%M%SZ)}
mkdir -p "$run" || exit 2
run=$(cd "$run" && pwd)
out=${out:-$run/report}
# Seconds: world launcher's bound (the sim should end after `duration`), the whole trial's bound.
world_limit=$(python3 -c "import math; print(math.ceil($duration + 30))")
trial_limit=$((world_limit + 30))

# Namespaces: a PID namespace (nothing outlives the trial) with a private /dev/shm.
use_ns=0
if [ "$try_ns" = 1 ] && unshare --mount --pid --fork --kill-child --mount-proc --propagation private \
     /bin/sh -c 'mount -t tmpfs orcamesh_probe /dev/shm' >/dev/null 2>&1; then
  use_ns=1
fi

export ORCAMESH_DOMAIN=$domain ORCAMESH_DISCOVERY=localhost ORCAMESH_TRANSPORT=$transport
# DDS Security, as deployed: one CA, identities and permissions for the batch (made once;
# ORCAMESH_INSECURE=1: none).
source "$root/tests/lib/security.sh"
orcamesh_security_for_run "${ORCAMESH_SECURITY_DIR:-$run/security}" ${drones//,/ }
export ORCAMESH_SECURITY_LAUNCH_ARGS
export ORCAMESH_DISCOVERY_PORT=$((30000 + $$ % 20000))
# one block per invocation (a run folder may be extended with more trials)
cat >>"$run/batch.txt" <<EOF
experiment=$name
experiment_file=$exp
trials=$first..$last
domain=$domain
transport=$transport
namespaces=$use_ns
started_utc=$(date -u +%Y-%m-%dT%H:%M:%SZ)
EOF
echo "run-experiment-mesh: $name trials $first..$last ($total, ~${duration} s each in real time) through the mesh;" \
     "drones $drones (on-board services: ${coop:-none}); DDS domain $domain; run folder $run; $( [ $use_ns = 1 ] && echo "one PID namespace and private /dev/shm per trial" || echo "no namespaces (host /dev/shm)")"

# One trial: run inside its namespaces (or not). Arguments: TRIAL_DIR K.
body=$run/.trial_body.sh
cat >"$body" <<'BODY'
#!/usr/bin/env bash
set -u
tdir=$1 k=$2
if [ "$USE_NS" = 1 ]; then
  mount -t tmpfs -o mode=1777 orcamesh_trial_shm /dev/shm || { echo "no private /dev/shm" >"$tdir/body_error.txt"; exit 90; }
fi
# Every process of the trial reads the trial's plain scenario (written before the body ran).
# shellcheck disable=SC2206
common=($ORCAMESH_SECURITY_LAUNCH_ARGS --bin-dir "$BUILD/services" --map "/etc/orcamesh=$ROOT/deploy"
        --map "/var/lib/orcamesh=$tdir/db" -e "ORCAMESH_SCENARIO=$tdir/scenario.yaml")
pids=()
for d in ${COOP_DRONES//,/ }; do
  mkdir -p "$tdir/$d"
  DRONE=$d "$LAUNCH" -f "$ROOT/deploy/compose/drone.yaml" --label "$d" --log-dir "$tdir/$d" "${common[@]}" \
    --duration $((WORLD_LIMIT + 10)) --status-file "$tdir/$d/status.json" 2>"$tdir/$d/launcher.log" &
  pids+=($!)
done
# The drones' participants are up and discovering before the world starts its clock.
sleep 2
world=(groundtruth_logger sim)
for d in ${DRONES//,/ }; do world+=("pilot_$d"); done
"$LAUNCH" -f "$ROOT/deploy/compose/world.yaml" --label world --log-dir "$tdir/world" --exit-code-from sim \
  --duration "$WORLD_LIMIT" --status-file "$tdir/world/status.json" "${common[@]}" "${world[@]}" \
  2>"$tdir/world/launcher.log"
echo "world_rc=$?" >"$tdir/body.txt"
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
# What is left of the trial before it is left.
: >"$tdir/left_processes.txt"
: >"$tdir/left_shm.txt"
if [ "$USE_NS" = 1 ]; then
  for p in /proc/[0-9]*; do
    pid=${p#/proc/}
    [ "$pid" = 1 ] && continue
    [ -r "$p/cmdline" ] || continue
    read -r _ _ state _ <"$p/stat" 2>/dev/null || continue
    [ "$state" = Z ] && continue  # dead, not yet reaped
    cmd=$(tr '\0' ' ' <"$p/cmdline")
    # (the listing's own helpers were not there when the glob was expanded)
    echo "$pid $cmd" >>"$tdir/left_processes.txt"
  done
  ls -A /dev/shm >"$tdir/left_shm.txt"
else
  pgrep -af -- "--domain $ORCAMESH_DOMAIN( |$)" | grep -F -- "$BUILD/" >"$tdir/left_processes.txt"
  # Fast DDS port files of this domain's ports (7400 + 250 d ... + 249), held by nobody.
  lo=$((7400 + 250 * ORCAMESH_DOMAIN)) hi=$((7400 + 250 * ORCAMESH_DOMAIN + 249))
  for f in /dev/shm/fastrtps_port* /dev/shm/sem.fastrtps_port*; do
    [ -e "$f" ] || continue
    n=${f##*port}; n=${n%%_*}
    [[ "$n" =~ ^[0-9]+$ ]] && [ "$n" -ge $lo ] && [ "$n" -le $hi ] || continue
    fuser -s "$f" 2>/dev/null || echo "$(basename "$f")" >>"$tdir/left_shm.txt"
  done
  # Our own leftovers (this domain, this build) are ended by their process id.
  while read -r pid _; do kill -KILL "$pid" 2>/dev/null; done <"$tdir/left_processes.txt"
fi
echo "processes_left=$(grep -c . "$tdir/left_processes.txt")" >>"$tdir/body.txt"
echo "shm_left=$(grep -c . "$tdir/left_shm.txt")" >>"$tdir/body.txt"
BODY
export ROOT=$root BUILD=$build LAUNCH=$launch DRONES=$drones COOP_DRONES=$coop WORLD_LIMIT=$world_limit USE_NS=$use_ns

current=""
on_signal() {
  echo
  echo "run-experiment-mesh: interrupted; stopping trial ${current:-?}" >&2
  [ -n "${trial_pid:-}" ] && kill -TERM "$trial_pid" 2>/dev/null
  [ -n "${trial_pid:-}" ] && wait "$trial_pid" 2>/dev/null
  exit 130
}
trap on_signal INT TERM

clock() { local t=${1%.*}; [ "$t" -ge 60 ] && printf "%dm%02ds" $((t / 60)) $((t % 60)) || printf "%ds" "$t"; }
declare -A tally=([smooth]=0 [reciprocal_dance]=0 [one_noncooperative]=0 [both_noncooperative]=0 [failed]=0)
batch_t0=$(date +%s.%N)
done_n=0 failed_n=0
for ((k = first; k <= last; k++)); do
  current=$k
  tdir=$(printf "%s/trial_%03d" "$run" "$k")
  rm -rf "$tdir"
  mkdir -p "$tdir/db" "$tdir/world"
  # Trial K as the plain scenario every process reads (a failure here is the experiment's, not
  # the trial's: the same for every trial, so the batch stops).
  if ! "$experiments" "$exp" --write-trial "$k" --out "$tdir/scenario.yaml" --quiet >"$tdir/write_trial.log" 2>&1; then
    echo "run-experiment-mesh: cannot write trial $k's scenario: $(cat "$tdir/write_trial.log")" >&2
    exit 2
  fi
  t0=$(date +%s.%N)
  if [ "$use_ns" = 1 ]; then
    timeout -s TERM -k 5 "$trial_limit" unshare --mount --pid --fork --kill-child --mount-proc --propagation private \
      bash "$body" "$tdir" "$k" >"$tdir/body.log" 2>&1 &
  else
    timeout -s TERM -k 5 "$trial_limit" bash "$body" "$tdir" "$k" >"$tdir/body.log" 2>&1 &
  fi
  trial_pid=$!
  wait "$trial_pid"
  body_rc=$?
  trial_pid=""
  t1=$(date +%s.%N)
  wall=$(python3 -c "print(f'{$t1 - $t0:.3f}')")
  # Did the trial run? (sim started once, ended by itself with code 0 and printed its result;
  # the logger ran throughout.)
  reason=$(python3 - "$tdir" "$body_rc" "$trial_limit" <<'PY'
import json, os, sys
tdir, rc, limit = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def svc(status, name):
    for s in status.get("services", []):
        if s["name"] == name:
            return s
    return None
if rc in (124, 137):
    print(f"timeout: the trial did not end within {limit} s"); sys.exit()
path = os.path.join(tdir, "world", "status.json")
if not os.path.exists(path):
    print(f"the world's launcher left no status (trial script exit {rc})"); sys.exit()
st = json.load(open(path))
sim, logger = svc(st, "sim"), svc(st, "groundtruth_logger")
if sim is None or sim["starts"] == 0:
    print("the sim did not start" + (": " + sim["last_error"] if sim and sim["last_error"] else "")); sys.exit()
if sim["starts"] > 1:
    e = sim["last_exit"] or {}
    print(f"the sim crashed and was restarted ({sim['starts']} starts; last exit "
          f"{'signal' if e.get('signaled') else 'code'} {e.get('code')})"); sys.exit()
if sim["running"] or sim["last_exit"] is None:
    print("timeout: the sim did not end within the world's limit"); sys.exit()
e = sim["last_exit"]
if e["signaled"] or e["code"] != 0:
    print(f"the sim ended with {'signal' if e['signaled'] else 'exit code'} {e['code']}"); sys.exit()
log = os.path.join(tdir, "world", "sim.log")
if not os.path.exists(log) or "sim_time_s=" not in open(log, errors="replace").read():
    print("the sim printed no result"); sys.exit()
if logger is None or logger["starts"] != 1:
    print(f"the logger was restarted ({logger['starts'] if logger else 0} starts)"); sys.exit()
print("")
PY
)
  restarts=$(python3 - "$tdir" "$coop" <<'PY'
import json, os, sys
n = 0
for d in filter(None, sys.argv[2].split(",")):
    p = os.path.join(sys.argv[1], d, "status.json")
    if os.path.exists(p):
        n += sum(s["restarts"] for s in json.load(open(p))["services"])
print(n)
PY
)
  {
    echo "experiment=$name"
    echo "trial=$k"
    echo "status=$([ -z "$reason" ] && echo ok || echo failed)"
    echo "reason=$reason"
    echo "wall_s=$wall"
    echo "drone_service_restarts=$restarts"
    echo "trial_script_rc=$body_rc"
    [ -f "$tdir/body.txt" ] && cat "$tdir/body.txt"
    grep -h "^sim_time_s=" "$tdir/world/sim.log" 2>/dev/null | sed 's/^/sim_result=/'
  } >"$tdir/trial.txt"
  left=$(grep -h "^processes_left=\|^shm_left=" "$tdir/trial.txt" | tr '\n' ' ')
  if [ -z "$reason" ]; then
    line=$("$experiments" "$exp" --from-logs "$run" --score-trial "$k" 2>&1)
    outcome=$(sed -n 's/.*outcome=\([a-z_]*\).*/\1/p' <<<"$line")
    [ -n "$outcome" ] || outcome=failed
    detail=$(sed -n 's/.*min_normalized=\([0-9.]*\).*/min n \1/p' <<<"$line")
    [ "$outcome" = failed ] && detail=$(sed -n 's/.*error=//p' <<<"$line")
  else
    outcome=failed detail=$reason
  fi
  [ -n "${tally[$outcome]+x}" ] || outcome=failed  # an outcome the tally does not know is a bug, shown as failed
  tally[$outcome]=$((${tally[$outcome]:-0} + 1))
  [ "$outcome" = failed ] && failed_n=$((failed_n + 1))
  done_n=$((done_n + 1))
  now=$(date +%s.%N)
  elapsed=$(python3 -c "print($now - $batch_t0)")
  eta=$(python3 -c "print($elapsed / $done_n * ($total - $done_n))")
  printf "run-experiment-mesh: [%d/%d] trial %d: %s (%s; %.1f s%s)  elapsed %s  ETA %s  | smooth %d, dance %d, one non-coop %d, both non-coop %d, failed %d\n" \
    "$done_n" "$total" "$k" "$outcome" "$detail" "$wall" "$( [ -n "${left// /}" ] && grep -q "=[1-9]" <<<"$left" && echo "; LEFT: $left")" \
    "$(clock "$elapsed")" "$(clock "$eta")" "${tally[smooth]}" "${tally[reciprocal_dance]}" \
    "${tally[one_noncooperative]}" "${tally[both_noncooperative]}" "${tally[failed]}"
  if [ "$max_failed" -gt 0 ] && [ "$failed_n" -ge "$max_failed" ]; then
    echo "run-experiment-mesh: $failed_n trials failed; stopping the batch (--max-failed $max_failed)"
    break
  fi
done
trap - INT TERM
echo "finished_utc=$(date -u +%Y-%m-%dT%H:%M:%SZ)" >>"$run/batch.txt"

args=("$exp" --from-logs "$run" --out "$out" --quiet)
[ "$compare" = 1 ] && args+=(--compare-in-process)
[ "$plots" = 1 ] || args+=(--no-plots)
"$experiments" "${args[@]}"
rc=$?
echo "run-experiment-mesh: report in $out (results.md); trials in $run"
exit $rc
