#!/usr/bin/env bash
# `cylhon sweep` on Slurm (scripts/slurm/submit_sweep.sh submits both kinds):
#   an array task T (0-based) computes the points of shard T+1 of N into the sweep's node cache
#   ([sweep] work_dir, on a file system every node sees) and writes no results;
#   a plain job (submitted with --dependency=afterok:ARRAY) is the final run: it finds every node
#   done, computes whatever a failed task left, and writes OUT (metrics.csv, table.md, plot.png).
#   sbatch --array=0-$((N-1)) scripts/slurm/sweep.sbatch CONFIG OUT [cylhon options...]
#   sbatch --dependency=afterok:ARRAY scripts/slurm/sweep.sbatch CONFIG OUT [cylhon options...]
# A killed or failed task resumes at its first unfinished node when resubmitted: nodes are recorded
# only when complete. $CYLHON: the cylhon executable (default: cylhon on PATH). $CYLHON_SHARDS: N,
# needed when resubmitting only some tasks, as N is otherwise the array's size.
#SBATCH --job-name=cylhon-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=cylhon-sweep-%A_%a.out
set -euo pipefail
CONFIG=${1:?usage: sweep.sbatch CONFIG OUT [cylhon options]}
OUT=${2:?usage: sweep.sbatch CONFIG OUT [cylhon options]}
shift 2
THREADS=${SLURM_CPUS_PER_TASK:-1}
if [[ -z ${SLURM_ARRAY_TASK_ID:-} ]]; then
  exec "${CYLHON:-cylhon}" sweep --config "$CONFIG" --out "$OUT" --threads "$THREADS" "$@"
fi
N=${CYLHON_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}}
K=$((SLURM_ARRAY_TASK_ID + 1))
((K >= 1 && K <= N)) || { echo "$0: array task $SLURM_ARRAY_TASK_ID is not one of 0..$((N - 1)): set CYLHON_SHARDS=N when resubmitting only some tasks" >&2; exit 2; }
exec "${CYLHON:-cylhon}" sweep --config "$CONFIG" --out "$OUT" --shard "$K/$N" --threads "$THREADS" "$@"
