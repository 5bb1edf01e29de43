#!/usr/bin/env bash
#SBATCH --job-name=bdmp-bench
#SBATCH --cpus-per-task=1
# One shard of a `bdmp bench` suite per task of a job array: task K of N (SLURM_ARRAY_TASK_ID
# 0..N-1) runs `bdmp bench SUITE --shard K+1/N` into BDMP_OUT/shard_<K+1>. Submit it with
# deploy/slurm/submit.sh, which also queues the merge (merge.sbatch) after the whole array.
#
# Environment (sbatch --export=ALL passes the caller's):
#   BDMP_SUITE     the suite file (required)
#   BDMP_OUT       the output folder (required)
#   BDMP           the bdmp binary (default: bdmp on PATH)
#   BDMP_PLANNERS  comma-separated planners (default: the suite's)
#   BDMP_SEEDS     seeds per family (default: the suite's)
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?bench.sbatch runs as a job array: sbatch --array=0-3 deploy/slurm/bench.sbatch}"
: "${SLURM_ARRAY_TASK_COUNT:?bench.sbatch runs as a job array: sbatch --array=0-3 deploy/slurm/bench.sbatch}"
: "${BDMP_SUITE:?set BDMP_SUITE to the suite file, e.g. scenarios/bench/default.toml}"
: "${BDMP_OUT:?set BDMP_OUT to the output folder}"
k=$((SLURM_ARRAY_TASK_ID + 1))
args=(--quiet bench "$BDMP_SUITE" --shard "$k/$SLURM_ARRAY_TASK_COUNT" --out "$BDMP_OUT/shard_$k" --no-render)
if [ -n "${BDMP_PLANNERS:-}" ]; then args+=(--planners "$BDMP_PLANNERS"); fi
if [ -n "${BDMP_SEEDS:-}" ]; then args+=(--seeds "$BDMP_SEEDS"); fi
exec "${BDMP:-bdmp}" "${args[@]}"
