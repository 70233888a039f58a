#!/usr/bin/env bash
# A Slurm job array for a wallfollow sweep: each array task trains one deterministic shard.
# Submit from the repository root after building (scripts/test or scripts/run):
#   sbatch --array=0-15 scripts/sweep-slurm.sbatch
# then merge the shards once every task has finished:
#   build/wallfollow-train --merge --out results/sweep results/shards/*
# Environment (Slurm passes the submitting shell's environment to the tasks):
#   WALLFOLLOW_RUNS        runs in the whole sweep [1000]
#   WALLFOLLOW_SWEEP_ARGS  extra wallfollow-train options, e.g. "--grid train.alpha=0.1,0.2 --eval"
#   WALLFOLLOW_SHARDS      shards in the whole sweep; set it to rerun single tasks, e.g.
#                          WALLFOLLOW_SHARDS=16 sbatch --array=5 scripts/sweep-slurm.sbatch
#                          [the array's task count]
#   WALLFOLLOW_OUT         folder of the shard folders [results/shards]
#   WALLFOLLOW_BUILD_DIR   where wallfollow-train was built [build]
# Each task's log is wallfollow-sweep-<job>_<task>.out in the submission folder (Slurm opens it
# before the task runs, so it must be a folder that exists at submission).
#SBATCH --job-name=wallfollow-sweep
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --time=00:30:00
#SBATCH --output=wallfollow-sweep-%A_%a.out
set -euo pipefail
fail() { echo "wallfollow-sweep: $*" >&2; exit 2; }
runs=${WALLFOLLOW_RUNS:-1000}
id=${SLURM_ARRAY_TASK_ID:?run this as an array job (sbatch --array=0-N)}
if [ -n "${WALLFOLLOW_SHARDS:-}" ]; then
  shards=$WALLFOLLOW_SHARDS index=$id
else
  shards=${SLURM_ARRAY_TASK_COUNT:?run this as an array job (sbatch --array=0-N)}
  # Task ids may start above 0 (--array=1-16); the shard index is relative to the first.
  index=$((id - ${SLURM_ARRAY_TASK_MIN:-0}))
fi
[ "$index" -ge 0 ] && [ "$index" -lt "$shards" ] || fail "task $id is not a shard of $shards"
train=${WALLFOLLOW_BUILD_DIR:-build}/wallfollow-train
[ -x "$train" ] || fail "no built $train in $(pwd): build first (scripts/test), or set WALLFOLLOW_BUILD_DIR"
out=${WALLFOLLOW_OUT:-results/shards}
mkdir -p "$out" 2>/dev/null && [ -w "$out" ] || fail "cannot write the output folder $out"
echo "wallfollow-sweep: shard $index/$shards of $runs runs into $out/$index"
# --resume: a resubmitted task keeps the runs its killed predecessor finished (the folder is
# made first: wallfollow-train refuses to resume a folder that does not exist, a typo's sign).
mkdir -p "$out/$index"
# shellcheck disable=SC2086
"$train" --runs "$runs" --shard "$index/$shards" --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --resume "$out/$index" --quiet ${WALLFOLLOW_SWEEP_ARGS:-}
