#!/usr/bin/env bash
# One task of a `cylhon simulate` job array: array task T (0-based) renders the sessions of shard T+1
# of N (session i belongs to shard (i mod N) + 1) into the shared recording folder OUT_DIR (which must be
# on a file system every node sees). No merge step: the shards fill one folder; a session folder is
# renamed into place only when complete, and sessions already there are skipped, so a resubmitted
# array finishes only what is missing.
#   sbatch --array=0-$((N-1))%K scripts/slurm/simulate.sbatch CONFIG.ini OUT_DIR [cylhon options...]
# $CYLHON: the cylhon executable (default: cylhon on PATH). $CYLHON_SHARDS: N, needed when resubmitting
# only some tasks (sbatch --array=3,5 --export=ALL,CYLHON_SHARDS=8 ...), as N is otherwise the array's size.
#SBATCH --job-name=cylhon-simulate
#SBATCH --cpus-per-task=1
#SBATCH --output=cylhon-simulate-%A_%a.out
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?simulate.sbatch is a job-array script: submit it with sbatch --array=0-N}"
CONFIG=${1:?usage: simulate.sbatch CONFIG.ini OUT_DIR [cylhon options]}
OUT=${2:?usage: simulate.sbatch CONFIG.ini OUT_DIR [cylhon options]}
shift 2
N=${CYLHON_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}}
K=$((SLURM_ARRAY_TASK_ID + 1))
((K >= 1 && K <= N)) || { echo "$0: array task $SLURM_ARRAY_TASK_ID is not one of 0..$((N - 1)): set CYLHON_SHARDS=N when resubmitting only some tasks" >&2; exit 2; }
exec "${CYLHON:-cylhon}" simulate --config "$CONFIG" --out "$OUT" --shard "$K/$N" "$@"
