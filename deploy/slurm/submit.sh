#!/usr/bin/env bash
# Runs a `bdmp bench` suite on Slurm: a job array of N shards (bench.sbatch), then the merge
# (merge.sbatch) once every shard has succeeded (--dependency=afterok).
#
#   deploy/slurm/submit.sh SUITE OUT [N]        # N shards, default 4
#
# Environment: BDMP (the bdmp binary; default: bdmp on PATH), BDMP_PLANNERS, BDMP_SEEDS,
# BDMP_RENDER (see the two job files); SBATCH_EXTRA: more sbatch options for both jobs (e.g.
# "--partition=cpu --time=01:00:00"); SUBMIT_WAIT=1: return only when the merge has finished
# (sbatch --wait), with its exit status. Logs go to OUT/logs/.
set -euo pipefail
if [ $# -lt 2 ] || [ $# -gt 3 ]; then
  echo "usage: $0 SUITE OUT [N]   (N shards, default 4)" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
suite="$1"
out="$2"
n="${3:-4}"
case "$n" in
  '' | *[!0-9]* | 0) echo "$0: N must be a whole number of shards, at least 1 (got '$n')" >&2; exit 2 ;;
esac
[ -f "$suite" ] || { echo "$0: no suite file $suite" >&2; exit 2; }
mkdir -p "$out/logs"
BDMP_SUITE="$(realpath "$suite")"
BDMP_OUT="$(realpath "$out")"
export BDMP_SUITE BDMP_OUT
# shellcheck disable=SC2086 # SBATCH_EXTRA is a list of options
array="$(sbatch --parsable ${SBATCH_EXTRA:-} --export=ALL --array="0-$((n - 1))" \
  --output="$BDMP_OUT/logs/shard_%a.txt" "$here/bench.sbatch")"
array="${array%%;*}"
wait_flag=()
if [ "${SUBMIT_WAIT:-0}" = "1" ]; then wait_flag=(--wait); fi
echo "bdmp bench: array job $array ($n shards) into $BDMP_OUT/shard_*; merge into $BDMP_OUT/merged"
# shellcheck disable=SC2086
merge="$(sbatch --parsable ${SBATCH_EXTRA:-} --export=ALL "${wait_flag[@]}" --dependency="afterok:$array" \
  --output="$BDMP_OUT/logs/merge.txt" "$here/merge.sbatch")"
echo "bdmp bench: merge job ${merge%%;*}$([ "${SUBMIT_WAIT:-0}" = "1" ] && echo ", finished")"
