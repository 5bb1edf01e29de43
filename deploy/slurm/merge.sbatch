#!/usr/bin/env bash
#SBATCH --job-name=bdmp-bench-merge
#SBATCH --cpus-per-task=1
# Merges the shards of bench.sbatch (BDMP_OUT/shard_*) into BDMP_OUT/merged: results.csv and
# summary.md byte-identical to one unsharded `bdmp bench` run's. Queued by submit.sh with
# --dependency=afterok on the array, so it runs only when every shard succeeded.
#
# Environment: BDMP_OUT (required), BDMP (default: bdmp on PATH), BDMP_RENDER=1 to draw
# success.png and times.png too (needs a graphics adapter on the node: a GPU, or Mesa's
# lavapipe or llvmpipe).
set -euo pipefail
: "${BDMP_OUT:?set BDMP_OUT to the output folder of the shards}"
shopt -s nullglob
shards=("$BDMP_OUT"/shard_*)
if [ "${#shards[@]}" -eq 0 ]; then
  echo "merge.sbatch: no shard folders in $BDMP_OUT (expected shard_1 ... shard_N from bench.sbatch)" >&2
  exit 1
fi
args=(--quiet bench merge "${shards[@]}" --out "$BDMP_OUT/merged")
if [ "${BDMP_RENDER:-0}" != "1" ]; then args+=(--no-render); fi
exec "${BDMP:-bdmp}" "${args[@]}"
