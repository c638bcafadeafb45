#!/bin/bash
# Submits an experiment batch to Slurm as an array of shards and a merge that runs after them.
#
#   deploy/slurm/submit.sh --shards N --out DIR [--bin PATH] [--limit N] [--trials N] [--cpus-per-task C]
#                          [--sensing FILE] [--passing-rule RULE]
#                          [--cpu-nice L] [--partition P] [--wait] EXPERIMENT.yaml... [-- MERGE_OPTIONS...]
#
#   --shards N         array tasks 1..N; task K runs shard K/N of each experiment (trial/shard.hpp)
#   --out DIR          shared folder: shards write DIR/<name>.shards/K-of-N/, the merge DIR/<name>/
#   --bin PATH         orcamesh_experiments (default: build/common/trial/orcamesh_experiments)
#   --limit N          the first N trials of each batch only (default 0: all)
#   --trials N         batches of N trials instead of the files' counts (seeds first_seed onwards)
#   --sensing FILE     fly the batches with this sensing option (shards and merge alike)
#   --passing-rule R   fly the batches with this passing rule, plain or keep_right (shards and merge)
#   --cpus-per-task C  threads per shard (default 1)
#   --cpu-nice L       run each shard at nice L (default 0)
#   --partition P      Slurm partition (default: the cluster's default)
#   --wait             block until the merge job ends; exit with its status
#   MERGE_OPTIONS      given to the merge, e.g. --no-plots, --readme README.md
#
# Prints "array=JOBID merge=JOBID". Paths are made absolute: the jobs run in another folder.
# Every node must see DIR, the binary and the experiment files at the same paths.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
shards="" out="" bin="$here/../../build/common/trial/orcamesh_experiments" cpus=1 cpu_nice=0
shard_opts=() merge_batch=()
partition=() wait_merge=0 experiments=() merge_opts=()
usage() { sed -n '2,21p' "$0" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --shards) shards=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --limit) shard_opts+=(--limit "$2"); shift 2 ;;
    --trials) shard_opts+=(--trials "$2"); merge_batch+=(--trials "$2"); shift 2 ;;
    --sensing) f=$(realpath "$2"); shard_opts+=(--sensing "$f"); merge_batch+=(--sensing "$f"); shift 2 ;;
    --passing-rule) shard_opts+=(--passing-rule "$2"); merge_batch+=(--passing-rule "$2"); shift 2 ;;
    --cpus-per-task) cpus=$2; shift 2 ;;
    --cpu-nice) cpu_nice=$2; shift 2 ;;
    --partition) partition=(--partition "$2"); shift 2 ;;
    --wait) wait_merge=1; shift ;;
    --) shift; merge_opts=("$@"); break ;;
    -h|--help) usage ;;
    -*) echo "submit.sh: unknown option $1" >&2; usage ;;
    *) experiments+=("$(realpath "$1")"); shift ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards N (N >= 1) is required" >&2; exit 2; }
[ -n "$out" ] || { echo "submit.sh: --out DIR is required" >&2; exit 2; }
[ ${#experiments[@]} -gt 0 ] || { echo "submit.sh: no experiment file" >&2; exit 2; }
[ -x "$bin" ] || { echo "submit.sh: $bin is not an executable (--bin)" >&2; exit 2; }
bin=$(realpath "$bin")
mkdir -p "$out/slurm-logs"
out=$(realpath "$out")

array=$(sbatch --parsable "${partition[@]}" --array="1-$shards" --cpus-per-task="$cpus" \
  --output="$out/slurm-logs/shard-%a.out" "$here/shard.sbatch" "$bin" "$out" "$shards" "$cpu_nice" \
  "${experiments[@]}" "${shard_opts[@]}")
array=${array%%;*}
wait_opt=()
[ "$wait_merge" -eq 1 ] && wait_opt=(--wait)
set +e
merge=$(sbatch --parsable "${partition[@]}" "${wait_opt[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$out/slurm-logs/merge.out" "$here/merge.sbatch" "$bin" "$out" "${experiments[@]}" "${merge_batch[@]}" \
  "${merge_opts[@]}")
status=$?
set -e
echo "array=$array merge=${merge%%;*}"
exit "$status"
