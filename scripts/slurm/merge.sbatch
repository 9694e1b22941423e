#!/usr/bin/env bash
# The merge job after a describe/reconstruct array: joins OUT.shard1ofN.h5 ... OUT.shardNofN.h5 into
# OUT.h5 (`cylhon merge` checks the shards are 1/N..N/N of one run with the same options, and writes
# what a single run writes). Chain it on the array so it runs only when every task succeeded:
#   array=$(sbatch --parsable --array=0-$((N-1))%K scripts/slurm/describe.sbatch IN.h5 OUT.h5)
#   sbatch --dependency=afterok:$array scripts/slurm/merge.sbatch OUT.h5 N
# Skipped when OUT.h5 exists. $CYLHON_REMOVE_SHARDS=1 removes the shard files after a good merge.
# $CYLHON: the cylhon executable (default: cylhon on PATH).
#SBATCH --job-name=cylhon-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=cylhon-merge-%j.out
set -euo pipefail
OUT=${1:?usage: merge.sbatch OUT.h5 N}
N=${2:?usage: merge.sbatch OUT.h5 N}
if [[ -f $OUT ]]; then echo "merge: $OUT exists, skipped"; exit 0; fi
shards=()
for ((k = 1; k <= N; k++)); do shards+=("${OUT%.h5}.shard${k}of${N}.h5"); done
"${CYLHON:-cylhon}" merge --out "$OUT" "${shards[@]}"
if [[ ${CYLHON_REMOVE_SHARDS:-0} == 1 ]]; then rm -f "${shards[@]}"; fi
