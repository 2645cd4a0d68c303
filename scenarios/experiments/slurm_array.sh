#!/usr/bin/env bash
# Runs one experiment spec across a Slurm job array: task k of n runs shard
# k/n into its own folder; a dependent job merges the shards.
#
#   sbatch --array=1-16 scenarios/experiments/slurm_array.sh scenarios/experiments/paper.toml build/paper-shards
#   # when every task has finished (or as a dependent job, see docs/experiments.md):
#   trigrasp merge build/paper-shards/shard-* --out results/paper
#
# Interrupted or failed tasks can be resubmitted as they are: each resumes
# from the cells it already finished.
#SBATCH --job-name=trigrasp-experiment
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=trigrasp-experiment-%A_%a.log
set -euo pipefail
spec=${1:?usage: slurm_array.sh SPEC OUT_DIR}
out=${2:?usage: slurm_array.sh SPEC OUT_DIR}
: "${SLURM_ARRAY_TASK_ID:?run this under sbatch --array=1-N}"
: "${SLURM_ARRAY_TASK_COUNT:?run this under sbatch --array=1-N}"
trigrasp=${TRIGRASP:-trigrasp}
"$trigrasp" experiment "$spec" --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$out/shard-${SLURM_ARRAY_TASK_ID}"
