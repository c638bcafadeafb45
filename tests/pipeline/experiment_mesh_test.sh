#!/usr/bin/env bash
# A small experiment batch through the whole mesh (deploy/run-experiment-mesh.sh: every service
# a process from deploy/compose/{drone,world}.yaml through orcamesh_launch, loopback, a DDS
# domain of its own), scored from the logger's databases by orcamesh_experiments --from-logs,
# and the same trials in process beside it (--compare-in-process). Checks:
#   - the driver ran every trial (exit 0) and the report has exactly one scored (not failed)
#     row per trial run, marked mode=mesh, and the in-process report the same trials, marked
#     in_process
#   - no collision in the ground truth of any mesh trial: the scoring core's collision flag 0,
#     smallest normalised contact distance > 1, and the simulator's own count 0
#   - Table I of the mesh report: the four behaviours' counts sum to the total, which is the
#     number of trials run; its header says "through the mesh"
#   - mesh_vs_in_process.csv: one row per trial with both outcomes scored and both minimum
#     separations; each mesh trial's smallest centre distance within TOL of the in-process one
#   - every process flew the trial's plain scenario RUN/trial_K/scenario.yaml (--write-trial)
#   - every trial recorded processes_left=0 and shm_left=0, and no process of the run is left
#     on the machine
#   - a trial that does not run (a simulator that ends at once) is recorded as failed with its
#     reason: the driver exits non-zero, the report has one failed row, Table I's total is 0
# Tolerance on the smallest true centre distance, |mesh - in process| <= 0.35 m: the mesh runs
# on wall-clock timing (image delivery, the services' scheduling on 2 shared cores, the
# logger's start-up), so the same seeded trial avoids a little earlier or later, and its outcome
# may differ (a dance in one, smooth in the other: 89 of 108 table1_head_on trials agreed). Over
# the 108 trials of table1_head_on (same set-up and seeds as this file's) the centre distances
# differed by 0.029 m median, 0.10 m at the 90th percentile, 0.22 m at most. The normalised
# ellipsoid distance is not compared: it weighs height twice (contact half height 0.15 m,
# radius 0.3 m) and differed by up to 1.1 where one run also climbed. 0.35 m still fails when
# the mesh drones do not avoid (the distance then falls to the start offsets, ~0.1 m, against
# ~0.8 m in process).
#
#   experiment_mesh_test.sh BUILD_DIR [TRIALS]      default: 2 trials of ci_head_on_small
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: experiment_mesh_test.sh BUILD_DIR [TRIALS]}" && pwd)
n=${2:-2}
exp=$root/deploy/scenarios/experiments/ci_head_on_small.yaml
mkdir -p "$build/Testing"
run=$(mktemp -d "$build/Testing/experiment_mesh.XXXXXX")
source "$root/tests/lib/dds_domain.sh"
dds_domain_take 180 214
echo "experiment-mesh test: $n trials of $exp; run folder $run; DDS domain $domain"

bash "$root/deploy/run-experiment-mesh.sh" --build "$build" --limit "$n" --run "$run" --out "$run/report" \
  --domain "$domain" --compare-in-process --no-plots "$exp" 2>&1 | tee "$run/driver.out"
rc=${PIPESTATUS[0]}
fails=0
if [ "$rc" -ne 0 ]; then
  echo "FAIL: run-experiment-mesh.sh exited with $rc"
  fails=$((fails + 1))
fi

python3 - "$run" "$n" <<'PY' || fails=$((fails + 1))
import csv, glob, os, re, sys
run, n = sys.argv[1], int(sys.argv[2])
TOL = 0.35  # m, smallest centre distance, see the header
bad = []
def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        bad.append(what)
rep = os.path.join(run, "report", "ci_head_on_small")
rows = list(csv.DictReader(open(os.path.join(rep, "outcomes.csv"))))
check(len(rows) == n, f"mesh outcomes.csv has one row per trial run ({len(rows)} rows, {n} trials)")
check(sorted(int(r["trial"]) for r in rows) == list(range(n)), "the rows are trials 0..%d" % (n - 1))
check(all(r["mode"] == "mesh" for r in rows), "every mesh row is marked mode=mesh")
check(all(r["outcome"] != "failed" for r in rows), "every mesh trial ran and was scored: " +
      ", ".join(f"{r['trial']}={r['outcome']}" + (f" ({r['error']})" if r["error"] else "") for r in rows))
for r in rows:
    if r["outcome"] == "failed":
        continue
    check(r["collision"] == "0" and float(r["min_normalized_distance"]) > 1.0 and r["world_collisions"] == "0",
          f"trial {r['trial']}: no collision in ground truth (scoring core {r['collision']}, smallest normalised "
          f"distance {float(r['min_normalized_distance']):.3f} > 1, simulator {r['world_collisions']})")
inproc = list(csv.DictReader(open(os.path.join(run, "report", "ci_head_on_small_in_process", "outcomes.csv"))))
check(sorted(int(r["trial"]) for r in inproc) == list(range(n)) and all(r["mode"] == "in_process" for r in inproc),
      "the in-process report holds the same trials, marked in_process")

summary = open(os.path.join(rep, "summary.md")).read()
check("through the mesh" in summary.splitlines()[0], "the mesh summary's title says 'through the mesh'")
counts, total = {}, None
for line in summary.splitlines():
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) == 7 and cells[0] in ("Reciprocal dance", "One non-cooperative", "Both non-cooperative",
                                        "Collision avoidance (smooth)"):
        counts[cells[0]] = int(cells[1])
    if len(cells) == 7 and cells[0] == "**Total**":
        total = int(cells[1])
    if line.startswith("| Behaviour |"):
        check("through the mesh" in line, "Table I's header says 'through the mesh'")
check(len(counts) == 4 and total is not None and sum(counts.values()) == total == n,
      f"Table I's counts {counts} sum to its total {total} = the {n} trials run")

cmp_rows = list(csv.DictReader(open(os.path.join(rep, "mesh_vs_in_process.csv"))))
check(len(cmp_rows) == n, f"mesh_vs_in_process.csv has a row per trial ({len(cmp_rows)})")
same = 0
for r in cmp_rows:
    m, p = r["mesh_min_center_distance_m"], r["in_process_min_center_distance_m"]
    ok = m != "" and p != "" and r["mesh_outcome"] != "failed" and r["in_process_outcome"] != "failed"
    check(ok, f"trial {r['trial']}: outcome mesh {r['mesh_outcome']} / in process {r['in_process_outcome']}, "
              f"smallest centre distance mesh {m} / in process {p} m, normalised "
              f"{r['mesh_min_normalized_distance']} / {r['in_process_min_normalized_distance']}")
    if ok:
        same += r["mesh_outcome"] == r["in_process_outcome"]
        d = abs(float(m) - float(p))
        check(d <= TOL, f"trial {r['trial']}: |mesh - in process| smallest centre distance {d:.3f} m <= {TOL} m")
print(f"info: same outcome in {same} of {len(cmp_rows)} trials (not asserted: wall-clock timing)")

for t in sorted(glob.glob(os.path.join(run, "trial_*", "trial.txt"))):
    tdir = os.path.dirname(t)
    # Every process flew the trial's plain scenario (orcamesh_experiments --write-trial), not the
    # experiment file: the sim and each drone's services name it at start-up.
    sc = os.path.join(tdir, "scenario.yaml")
    logs = [os.path.join(tdir, "world", "sim.log")] + sorted(glob.glob(os.path.join(tdir, "drone*", "*.log")))
    logs = [l for l in logs if os.path.basename(l) != "launcher.log"]
    named = [l for l in logs if os.path.exists(l) and sc in open(l, errors="replace").read()]
    check(os.path.exists(sc) and len(named) == len(logs) and len(logs) >= 4,
          f"{os.path.basename(tdir)}: sim and drone services read {sc} ({len(named)} of {len(logs)} logs name it)")
    kv = dict(l.rstrip("\n").split("=", 1) for l in open(t) if "=" in l)
    check(kv.get("processes_left") == "0" and kv.get("shm_left") == "0",
          f"{os.path.basename(os.path.dirname(t))}: nothing left at its end (processes_left="
          f"{kv.get('processes_left')}, shm_left={kv.get('shm_left')})")
sys.exit(1 if bad else 0)
PY

# A trial that does not run is recorded as failed, not skipped: the same driver with a build
# whose simulator ends at once without flying (every other executable the real one).
fake=$run/fake_build
for exe in common/launcher/orcamesh_launch common/trial/orcamesh_experiments services/pilot/orcamesh_pilot \
           services/groundtruth_logger/orcamesh_groundtruth_logger services/detector/orcamesh_detector \
           services/estimator/orcamesh_estimator services/avoidance/orcamesh_avoidance; do
  mkdir -p "$fake/$(dirname "$exe")"
  ln -s "$build/$exe" "$fake/$exe"
done
mkdir -p "$fake/services/sim"
printf '#!/bin/sh\necho "fake sim: ends at once without flying" >&2\nexit 0\n' >"$fake/services/sim/orcamesh_sim"
chmod +x "$fake/services/sim/orcamesh_sim"
bash "$root/deploy/run-experiment-mesh.sh" --build "$fake" --limit 1 --run "$run/failing" --domain "$domain" --no-plots \
  "$exp" >"$run/failing.out" 2>&1
frc=$?
cat "$run/failing.out"
python3 - "$run/failing" "$frc" <<'PY' || fails=$((fails + 1))
import csv, os, sys
run, rc = sys.argv[1], int(sys.argv[2])
bad = []
def check(ok, what):
    print(("ok: " if ok else "FAIL: ") + what)
    if not ok:
        bad.append(what)
check(rc != 0, f"a batch with a trial that did not run exits non-zero ({rc})")
kv = dict(l.rstrip("\n").split("=", 1) for l in open(os.path.join(run, "trial_000", "trial.txt")) if "=" in l)
check(kv.get("status") == "failed" and "no result" in kv.get("reason", ""),
      f"trial.txt: status {kv.get('status')}, reason '{kv.get('reason')}'")
rows = list(csv.DictReader(open(os.path.join(run, "report", "ci_head_on_small", "outcomes.csv"))))
check(len(rows) == 1 and rows[0]["outcome"] == "failed" and "no result" in rows[0]["error"],
      "the report has the trial as one failed row with its reason: %s" % [(r["outcome"], r["error"]) for r in rows])
summary = open(os.path.join(run, "report", "ci_head_on_small", "summary.md")).read()
check("1 trials failed" in summary and "| **Total** | 0 |" in summary,
      "the summary counts it as failed and Table I's total is 0")
sys.exit(1 if bad else 0)
PY

source "$(dirname "$0")/../lib/leftovers.sh"
no_process_left "$run" "$build" "$domain" || fails=$((fails + 1))

if [ "$fails" -eq 0 ]; then
  rm -rf "$run"
  echo "experiment-mesh test: all passed"
else
  for f in "$run"/trial_*/world/*.log; do
    echo "==== $f (last 10 lines)"
    tail -n 10 "$f"
  done
  echo "experiment-mesh test: $fails failed; logs kept in $run"
fi
[ "$fails" -eq 0 ]
