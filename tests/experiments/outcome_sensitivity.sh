#!/usr/bin/env bash
# How far a trial's outcome moves when the control path's timing moves by a fraction of a
# millisecond: the floor of any "same outcome through the mesh and in process" comparison.
# Runs an experiment in process with the shipped delivery model, then with each hop's delay
# nudged (by far less than the mesh's own scheduling jitter), and prints, per variant, in how
# many trials the outcome is the same as the base run's and the median difference of the
# smallest centre distance.
#
#   tests/experiments/outcome_sensitivity.sh BUILD_DIR [EXPERIMENT_FILE] [OUT_DIR]
#   default experiment: deploy/scenarios/experiments/table1_head_on.yaml (108 trials, ~1 min each
#   variant on 2 cores)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:?usage: outcome_sensitivity.sh BUILD_DIR [EXPERIMENT_FILE] [OUT_DIR]}" && pwd)
exp=${2:-$root/deploy/scenarios/experiments/table1_head_on.yaml}
out=${3:-$(mktemp -d /tmp/orcamesh-sensitivity.XXXXXX)}
mkdir -p "$out"
exp_dir=$(cd "$(dirname "$exp")" && pwd)
name=$(python3 -c 'import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))["experiment"]["name"])' "$exp")

# variant name -> delivery: section (empty = the shipped defaults, common/trial/delivery.hpp)
declare -A variants=(
  [base]=""
  [image_plus_0.1ms]="  image: {latency_s: 0.0013, jitter_s: 0.0004}"
  [image_no_jitter]="  image: {latency_s: 0.0012, jitter_s: 0.0}"
  [image_jitter_x2]="  image: {latency_s: 0.0012, jitter_s: 0.0008}"
  [odometry_plus_0.1ms]="  odometry: {latency_s: 0.0004, jitter_s: 0.0003}"
  [preferred_plus_0.5ms]="  preferred: {latency_s: 0.001, jitter_s: 0.0005}"
)
files=()
for v in "${!variants[@]}"; do
  f="$exp_dir/.sensitivity_${v}_$$.yaml"
  sed "s/^  name: .*/  name: ${name}__$v/" "$exp" >"$f"
  if [ -n "${variants[$v]}" ]; then printf 'delivery:\n%s\n' "${variants[$v]}" >>"$f"; fi
  files+=("$f")
done
trap 'rm -f "${files[@]}"' EXIT
"$build/common/trial/orcamesh_experiments" "${files[@]}" --out "$out" --no-plots --quiet

python3 - "$out" "$name" "${!variants[@]}" <<'PY'
import csv, statistics, sys
out, name, variants = sys.argv[1], sys.argv[2], sys.argv[3:]
def load(v):
    with open(f"{out}/{name}__{v}/outcomes.csv") as f:
        return {r["trial"]: r for r in csv.DictReader(f)}
base = load("base")
print(f"{name}: {len(base)} trials; each variant against the base run (shipped delivery model)")
print(f"{'variant':<24} {'same outcome':>14} {'median |d_min diff| (m)':>24} {'dances':>7}")
print(f"{'base':<24} {'-':>14} {'-':>24} {sum(r['outcome'] == 'reciprocal_dance' for r in base.values()):>7}")
for v in sorted(variants):
    if v == "base":
        continue
    other = load(v)
    keys = [k for k in base if k in other]
    same = sum(base[k]["outcome"] == other[k]["outcome"] for k in keys)
    diff = statistics.median(abs(float(base[k]["min_center_distance_m"]) - float(other[k]["min_center_distance_m"]))
                             for k in keys)
    dances = sum(other[k]["outcome"] == "reciprocal_dance" for k in keys)
    print(f"{v:<24} {f'{same} / {len(keys)}':>14} {diff:>24.4f} {dances:>7}")
PY
echo "outcome_sensitivity: results in $out"
