#!/bin/bash
# A batch split into shards and merged gives the report of the batch run whole, figure for
# figure (trial/shard.hpp), for each kind of experiment; and a merge refuses shards that are
# missing, cut short or run from other files.
#
#   shard_merge_test.sh BUILD_DIR SOURCE_DIR
#
# Small batches (18 trials in all, seeded): ci_head_on_small (4 trials as 3 shards of 1, 1, 2:
# Table I, trajectories), noncooperative --limit 3 (3 shards of 1: convergence fits), and
# error_vs_distance --limit 2 as 3 shards (the first has no trial: error samples and bins).
set -uo pipefail
build=$1 src=$2
bin=$build/common/trial/orcamesh_experiments
E=$src/deploy/scenarios/experiments
same="$src/tests/experiments/same_report.py"
tmp=$(mktemp -d /tmp/orcamesh-shard-test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
fails=0 passes=0
ok() { echo "ok: $*"; passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
run() { "$bin" "$@" --no-plots --quiet --threads 2 >"$tmp/last.log" 2>&1 || { cat "$tmp/last.log"; return 1; }; }

check() {  # check EXPERIMENT LIMIT
  local exp=$1 limit=$2 name k
  name=$(basename "$exp" .yaml)
  run "$E/$exp" --limit "$limit" --out "$tmp/whole/$name" || { bad "$name: the batch run whole failed"; return; }
  for k in 1 2 3; do
    run "$E/$exp" --limit "$limit" --shard "$k/3" --out "$tmp/split/$name" || { bad "$name: shard $k/3 failed"; return; }
  done
  run "$E/$exp" --merge --out "$tmp/split/$name" || { bad "$name: the merge failed"; return; }
  if /usr/bin/python3 "$same" "$tmp/whole/$name" "$tmp/split/$name"; then
    ok "$name: 3 shards merged give the report of the batch run whole"
  else
    bad "$name: the merged report differs from the batch run whole"
  fi
  grep -q "(the sum of 3 shards)" "$tmp/split/$name/$name/summary.md" || bad "$name: the merged summary does not say it was sharded"
}

check ci_head_on_small.yaml 0
check noncooperative.yaml 3
check error_vs_distance.yaml 2
[ -f "$tmp/split/ci_head_on_small/ci_head_on_small/trajectory_smooth.csv" ] ||
  bad "the merged head-on batch has no trajectory_smooth.csv"

# The suite's table (common/trial/tools/suite_table.py) from the batch run whole and from the
# merge: the same row, with the trial count, and Wilson's bound at known values.
table=$src/common/trial/tools/suite_table.py
for d in whole split; do
  /usr/bin/python3 "$table" "$tmp/$d/ci_head_on_small" >"$tmp/table_$d.md" || bad "suite_table.py failed on $d"
done
if cmp -s "$tmp/table_whole.md" "$tmp/table_split.md" && grep -q '^| ci_head_on_small | paper | plain | 4 | ' "$tmp/table_whole.md" &&
   ! grep -q '| – |' "$tmp/table_whole.md"; then
  ok "suite table: the same row from the merge as from the batch run whole ($(tail -n 1 "$tmp/table_whole.md"))"
else
  bad "suite table rows differ or lack the trials or the pilot's cost:"; cat "$tmp/table_whole.md" "$tmp/table_split.md"
fi
if PYTHONPATH=$src/common/trial/tools /usr/bin/python3 -B -c '
import suite_table as s
assert abs(s.wilson_upper(0, 3000) - 3.8415 / 3003.8415) < 1e-6
assert abs(s.wilson_upper(1, 30) - 0.16670) < 1e-4
assert s.wilson_upper(30, 30) == 1.0'; then
  ok "Wilson upper bounds: 0 of 3000, 1 of 30, 30 of 30"
else
  bad "Wilson upper bounds wrong"
fi

# Several result folders: of two batches of the same geometry x sensing x avoidance the table
# keeps the one with more trials, whichever folder comes first.
mkdir -p "$tmp/fewer"
cp -r "$tmp/whole/ci_head_on_small/ci_head_on_small" "$tmp/fewer/"
awk -F, 'NR == 2 { first = $1 } NR == 1 || $1 == first { print }' "$tmp/whole/ci_head_on_small/ci_head_on_small/outcomes.csv" \
  >"$tmp/fewer/ci_head_on_small/outcomes.csv"
/usr/bin/python3 "$table" "$tmp/fewer" >"$tmp/table_fewer.md" || bad "suite_table.py failed on the 1-trial copy"
grep -q '^| ci_head_on_small | paper | plain | 1 | ' "$tmp/table_fewer.md" ||
  { bad "the 1-trial copy is not a 1-trial batch:"; cat "$tmp/table_fewer.md"; }
for order in "$tmp/whole/ci_head_on_small $tmp/fewer" "$tmp/fewer $tmp/whole/ci_head_on_small"; do
  # shellcheck disable=SC2086  # two folders, split on purpose
  /usr/bin/python3 "$table" $order >"$tmp/table_two.md" || bad "suite_table.py failed on two folders"
  if [ "$(grep -c '^| ci_head_on_small | paper | plain |' "$tmp/table_two.md")" = 1 ] &&
     grep -q '^| ci_head_on_small | paper | plain | 4 | ' "$tmp/table_two.md"; then
    ok "suite table over two folders: one row, the 4-trial batch's, not the 1-trial copy's"
  else
    bad "suite table over two folders ($order) kept the wrong rows:"; cat "$tmp/table_two.md"
  fi
done

# The suite's grid: --sensing and --passing-rule fly the same file with another sensing option
# and passing rule, into their own folder, sharded and merged alike, labelled in the table.
S=$src/deploy/scenarios/sensing
grid=(--sensing "$S/active_yaw.yaml" --passing-rule keep_right)
gname=ci_head_on_small-active_yaw-keep_right
if run "$E/ci_head_on_small.yaml" --limit 2 "${grid[@]}" --out "$tmp/gwhole" &&
   run "$E/ci_head_on_small.yaml" --limit 2 "${grid[@]}" --shard 1/2 --out "$tmp/gsplit" &&
   run "$E/ci_head_on_small.yaml" --limit 2 "${grid[@]}" --shard 2/2 --out "$tmp/gsplit" &&
   run "$E/ci_head_on_small.yaml" "${grid[@]}" --merge --out "$tmp/gsplit"; then
  if [ -f "$tmp/gwhole/$gname/outcomes.csv" ] && /usr/bin/python3 "$same" "$tmp/gwhole" "$tmp/gsplit"; then
    ok "grid: $gname sharded and merged gives the report of the batch run whole"
  else
    bad "grid: no $gname folder, or the merged report differs"
  fi
  /usr/bin/python3 "$table" "$tmp/gwhole" >"$tmp/gtable.md" || bad "suite_table.py failed on the grid batch"
  if grep -q '^| ci_head_on_small | active_yaw | keep right | 2 | ' "$tmp/gtable.md"; then
    ok "grid: the table labels the row by the batch's experiment.csv ($(tail -n 1 "$tmp/gtable.md"))"
  else
    bad "grid: the table's row is not labelled active_yaw / keep right:"; cat "$tmp/gtable.md"
  fi
  grep -q '^ci_head_on_small-active_yaw-keep_right,ci_head_on_small,active_yaw,1,1,keep right,2,0,' \
    "$tmp/gwhole/$gname/experiment.csv" || { bad "grid: experiment.csv does not say what was flown:"; cat "$tmp/gwhole/$gname/experiment.csv"; }
else
  bad "grid: a --sensing --passing-rule batch, shard or merge failed"
fi

# What a merge must refuse (no trial is run: copies of the head-on shards).
expect_refusal() {  # expect_refusal WHAT PATTERN ARGS...
  local what=$1 pattern=$2
  shift 2
  if "$bin" "$@" --no-plots --quiet >"$tmp/refusal.log" 2>&1; then
    bad "$what: the merge succeeded"
  elif grep -q -- "$pattern" "$tmp/refusal.log"; then
    ok "$what: refused ($(grep -m1 -- "$pattern" "$tmp/refusal.log"))"
  else
    bad "$what: refused without saying '$pattern':"; cat "$tmp/refusal.log"
  fi
}
shards=$tmp/split/ci_head_on_small/ci_head_on_small.shards
cp -r "$tmp/split/ci_head_on_small" "$tmp/missing"
rm -r "$tmp/missing/ci_head_on_small.shards/2-of-3"
expect_refusal "a missing shard" "shard 2 of 3 is missing" "$E/ci_head_on_small.yaml" --merge --out "$tmp/missing"
cp -r "$tmp/split/ci_head_on_small" "$tmp/cut"
sed -i '$d' "$tmp/cut/ci_head_on_small.shards/3-of-3/partial.tsv"
expect_refusal "a partial.tsv cut short" "cut short" "$E/ci_head_on_small.yaml" --merge --out "$tmp/cut"
mkdir -p "$tmp/other"
cp "$E/ci_head_on_small.yaml" "$E/head_on.scenario.yaml" "$tmp/other/"
sed -i 's/^  trials: 4/  trials: 5/' "$tmp/other/ci_head_on_small.yaml"
expect_refusal "shards of other experiment files" "fingerprint" "$tmp/other/ci_head_on_small.yaml" --merge \
  --out "$tmp/split/ci_head_on_small"
expect_refusal "a shard K > N" "is not K/N" "$E/ci_head_on_small.yaml" --shard 4/3 --out "$tmp/x"
printf 'name: x\nrigg: []\n' >"$tmp/sensing.yaml"
expect_refusal "a sensing file with an unknown key" "rigg" "$E/ci_head_on_small.yaml" --limit 1 \
  --sensing "$tmp/sensing.yaml" --out "$tmp/y"
[ -f "$shards/1-of-3/partial.tsv" ] && [ ! -e "$shards/1-of-3/partial.tsv.tmp" ] ||
  bad "a shard folder holds no partial.tsv or a leftover temporary file"

echo "shard_merge: $passes checks passed, $fails failed"
[ "$fails" -eq 0 ]
