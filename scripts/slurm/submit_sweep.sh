#!/usr/bin/env bash
# Submits `cylhon sweep` to Slurm: one job array over the sweep's points (task T computes shard T+1
# of N into the node cache), then the final run as a job chained with --dependency=afterok, which
# writes OUT/metrics.csv, table.md and plot.png (scripts/slurm/sweep.sbatch).
#   scripts/slurm/submit_sweep.sh CONFIG OUT [--shards N] [--max-running K] [--cylhon PATH]
#       [--logs DIR] [--dry-run] [-- SBATCH_OPTIONS...]
#   --shards N       tasks in the array (default: the number of points, at most 16)
#   --max-running K  at most K of them at once (default N)
#   --cylhon PATH    the cylhon executable, on a shared file system (default build/cylhon)
#   --logs DIR       the jobs' logs (default cache/slurm-logs)
#   --dry-run        print the sbatch commands instead of submitting
#   SBATCH_OPTIONS   passed to every sbatch, e.g. -- --partition=cpu --time=04:00:00
# [sweep] work_dir must be on a file system every node sees. Prints the two job ids, the final last.
# After a failure, run it again: finished nodes are cached, so only what is missing runs.
set -euo pipefail
cd "$(dirname "$0")/../.."
usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[[ $# -ge 2 ]] || usage
CONFIG=$1
OUT=$2
shift 2
SHARDS=
MAX_RUNNING=
CYLHON=build/cylhon
LOGS=cache/slurm-logs
DRY_RUN=0
SBATCH_OPTIONS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --shards) SHARDS=$2; shift 2 ;;
    --max-running) MAX_RUNNING=$2; shift 2 ;;
    --cylhon) CYLHON=$2; shift 2 ;;
    --logs) LOGS=$2; shift 2 ;;
    --dry-run) DRY_RUN=1; shift ;;
    --) shift; SBATCH_OPTIONS=("$@"); break ;;
    *) echo "submit_sweep.sh: unknown argument $1" >&2; usage ;;
  esac
done
CYLHON=$(cd "$(dirname "$CYLHON")" && pwd)/$(basename "$CYLHON")
# The plan first: a bad config is refused here, before anything is queued.
points=$("$CYLHON" sweep --config "$CONFIG" --out "$OUT" --plan | sed -n 's/^points: \([0-9]*\)$/\1/p')
[[ -n $points ]] || { echo "submit_sweep.sh: cylhon sweep --plan did not print the points" >&2; exit 1; }
SHARDS=${SHARDS:-$((points < 16 ? points : 16))}
[[ $SHARDS =~ ^[1-9][0-9]*$ ]] || { echo "submit_sweep.sh: --shards must be a positive integer" >&2; exit 2; }
MAX_RUNNING=${MAX_RUNNING:-$SHARDS}
mkdir -p "$LOGS"
export CYLHON
submit() {  # prints the job id (or the command, with --dry-run)
  if [[ $DRY_RUN -eq 1 ]]; then echo "sbatch $*" >&2; echo "DRY$RANDOM"; return; fi
  sbatch --parsable "$@"
}
array=$(submit --array="0-$((SHARDS - 1))%$MAX_RUNNING" --output="$LOGS/sweep-%A_%a.out" \
  "${SBATCH_OPTIONS[@]}" scripts/slurm/sweep.sbatch "$CONFIG" "$OUT")
final=$(submit --dependency="afterok:$array" --output="$LOGS/sweep-final-%j.out" \
  "${SBATCH_OPTIONS[@]}" scripts/slurm/sweep.sbatch "$CONFIG" "$OUT")
echo "submit_sweep.sh: $points point(s) in $SHARDS task(s): array $array, final run $final (afterok) -> $OUT" >&2
echo "$array"
echo "$final"
