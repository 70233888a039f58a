#!/usr/bin/env bash
# A Slurm job array for a wallfollow sweep: each array task trains one deterministic shard.
# Submit from the repository root after building (scripts/test or scripts/run):
#   sbatch --array=0-15 scripts/sweep-slurm.sbatch
# then merge the shards once every task has finished:
#   build/wallfollow-train --merge --out results/sweep results/shards/*
# Extra wallfollow-train options can be passed in WALLFOLLOW_SWEEP_ARGS, e.g.
#   WALLFOLLOW_SWEEP_ARGS="--grid train.alpha=0.1,0.2,0.4 --eval" sbatch --array=0-15 ...
#SBATCH --job-name=wallfollow-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --time=00:30:00
#SBATCH --output=results/shards/slurm-%A_%a.out
set -euo pipefail
runs=${WALLFOLLOW_RUNS:-1000}
shards=${SLURM_ARRAY_TASK_COUNT:?run this as an array job (sbatch --array=0-N)}
index=${SLURM_ARRAY_TASK_ID:?run this as an array job}
# Task ids may start above 0 (--array=1-16); the shard index is relative to the first.
index=$((index - ${SLURM_ARRAY_TASK_MIN:-0}))
mkdir -p results/shards
# shellcheck disable=SC2086
build/wallfollow-train --runs "$runs" --shard "$index/$shards" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --out "results/shards/$index" --quiet ${WALLFOLLOW_SWEEP_ARGS:-}
