#!/usr/bin/env bash
# Runs one experiment spec across a Slurm job array: task k of an array of n
# runs shard k/n into OUT/shard-k; a dependent job merges the shards.
#
#   jid=$(sbatch --parsable --array=1-16 --cpus-per-task=2 --time=02:00:00 \
#           scenarios/experiments/slurm_array.sh scenarios/experiments/paper.toml build/paper-shards)
#   sbatch --dependency=afterok:$jid --wrap "trigrasp merge build/paper-shards/shard-* --out results/paper"
#
# Resources are sbatch's options, not fixed here: --cpus-per-task (the
# shard's threads; default 1), --time, --mem, --partition as the cluster
# needs. A task that failed or was cancelled is resubmitted alone with the
# shard count as third argument (an array of one task does not know n):
#
#   sbatch --array=7 scenarios/experiments/slurm_array.sh SPEC OUT 16
#
# and resumes from the cells it already finished. Set TRIGRASP to the
# program when it is not on PATH (sbatch exports the environment).
#SBATCH --job-name=trigrasp-experiment
#SBATCH --output=trigrasp-experiment-%A_%a.log
set -euo pipefail
usage="usage: sbatch --array=1-N slurm_array.sh SPEC OUT_DIR [N]"
spec=${1:?$usage}
out=${2:?$usage}
: "${SLURM_ARRAY_TASK_ID:?$usage}"
n=${3:-${SLURM_ARRAY_TASK_COUNT:?$usage}}
trigrasp=${TRIGRASP:-trigrasp}
exec "$trigrasp" experiment "$spec" --shard "${SLURM_ARRAY_TASK_ID}/${n}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$out/shard-${SLURM_ARRAY_TASK_ID}"
