#!/bin/bash
# The merge after every shard of the array (submit.sh submits it with --dependency=afterok):
#   sbatch merge.sbatch BIN OUT EXPERIMENT.yaml... [--trials T] [--sensing F] [--passing-rule R] [--no-plots] [--readme README.md]
# Writes OUT/<name>/ and OUT/results.md as the batch run whole would (orcamesh_experiments --merge).
#SBATCH --job-name=orcamesh-merge
#SBATCH --ntasks=1
set -euo pipefail
bin=$1 out=$2
shift 2
exec "$bin" "$@" --merge --out "$out"
