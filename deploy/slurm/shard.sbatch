#!/bin/bash
# One shard of an experiment batch, as a task of a Slurm array (submit.sh submits it):
#   sbatch --array=1-N shard.sbatch BIN OUT N CPU_NICE EXPERIMENT.yaml... [--limit L] [--trials T] [--sensing F] [--passing-rule R]
# Task K runs orcamesh_experiments --shard K/N with the rest of the arguments, SLURM_CPUS_PER_TASK
# worker threads, at nice CPU_NICE (0: as submitted), into OUT/<name>.shards/K-of-N/ (the
# shard's own report and partial.tsv, which the merge reads).
#SBATCH --job-name=orcamesh-shard
#SBATCH --ntasks=1
set -euo pipefail
bin=$1 out=$2 shards=$3 cpu_nice=$4
shift 4
k=${SLURM_ARRAY_TASK_ID:?shard.sbatch runs as a task of an array job (sbatch --array=1-N)}
exec nice -n "$cpu_nice" "$bin" "$@" --shard "$k/$shards" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet
