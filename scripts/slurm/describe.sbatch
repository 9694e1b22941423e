#!/usr/bin/env bash
# One task of a `cylhon describe` job array: array task T (0-based) describes shard T+1 of N.
#   sbatch --array=0-$((N-1))%K scripts/slurm/describe.sbatch CANDIDATES.h5 OUT.h5 [cylhon options...]
# writes OUT.shard<K>of<N>.h5 (N = the array's size, or $CYLHON_SHARDS); join them with merge.sbatch.
# A shard whose output exists is skipped (outputs are written to a temporary name and renamed, so a
# present file is a complete one): resubmitting a failed array redoes only what is missing.
# $CYLHON: the cylhon executable (default: cylhon on PATH). $CYLHON_SHARDS: N, needed when resubmitting
# only some tasks (sbatch --array=3,5 --export=ALL,CYLHON_SHARDS=8 ...), as N is otherwise the array's size.
#SBATCH --job-name=cylhon-describe
#SBATCH --cpus-per-task=1
#SBATCH --output=cylhon-describe-%A_%a.out
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?describe.sbatch is a job-array script: submit it with sbatch --array=0-N}"
CANDIDATES=${1:?usage: describe.sbatch CANDIDATES.h5 OUT.h5 [cylhon options]}
OUT=${2:?usage: describe.sbatch CANDIDATES.h5 OUT.h5 [cylhon options]}
shift 2
N=${CYLHON_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))}}
K=$((SLURM_ARRAY_TASK_ID + 1))
((K >= 1 && K <= N)) || { echo "$0: array task $SLURM_ARRAY_TASK_ID is not one of 0..$((N - 1)): set CYLHON_SHARDS=N when resubmitting only some tasks" >&2; exit 2; }
SHARD_OUT=${OUT%.h5}.shard${K}of${N}.h5
if [[ -f $SHARD_OUT ]]; then echo "describe shard $K/$N: $SHARD_OUT exists, skipped"; exit 0; fi
exec "${CYLHON:-cylhon}" describe --candidates "$CANDIDATES" --out "$SHARD_OUT" --shard "$K/$N" "$@"
