#!/usr/bin/env bash
# The main job (`make reproduce`): from nothing to results/. Each stage is skipped when its output is
# complete (outputs are written to temporary names and renamed, so a present file is a finished one).
#   scripts/reproduce.sh [--build DIR] [--jobs N] [--work DIR]
# JOBS > 1 runs the shards of each batch stage in parallel on this machine (simulate into one folder;
# reconstruct into candidates/<dataset>.shard<k>of<N>.h5, then `cylhon merge`), waiting for every shard
# and stopping when one failed.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build
JOBS=1
WORK=${CYLHON_WORK:-cache/work}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) BUILD=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    *) echo "reproduce.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
CYLHON=$BUILD/cylhon
NPROC=$(nproc 2>/dev/null || echo 2)
DATASETS=(train test_hard test_easy scenes)
log() { echo "[reproduce $(date +%H:%M:%S)] $*"; }

stage_built() {  # a subcommand whose stage is not built exits 2 with "not built yet"
  ! "$CYLHON" "$1" --help 2>&1 | grep -q "not built yet"
}

# wait_all NAME PID...: waits for every PID (shard k = the k-th); fails naming the shards that failed.
wait_all() {
  local name=$1 k=0 failed=()
  shift
  for pid in "$@"; do
    k=$((k + 1))
    wait "$pid" || failed+=("$k/$#")
  done
  if [[ ${#failed[@]} -gt 0 ]]; then log "$name: shard(s) ${failed[*]} failed"; return 1; fi
}

# simulate_sharded DATASET RECORDING: --shard k/N for k = 1..N into one folder, N = JOBS in parallel
# (or 2 one after the other when resuming with JOBS = 1). RECORDING.incomplete marks the folder
# unfinished until every shard succeeded; sessions already written are skipped by simulate itself.
simulate_sharded() {
  local dataset=$1 recording=$2 count=$((JOBS > 1 ? JOBS : 2)) pids=() k
  touch "$recording.incomplete"
  for ((k = 1; k <= count; k++)); do
    if [[ $JOBS -gt 1 ]]; then
      "$CYLHON" simulate --config "configs/datasets/$dataset.ini" --out "$recording" --shard "$k/$count" &
      pids+=($!)
    else
      "$CYLHON" simulate --config "configs/datasets/$dataset.ini" --out "$recording" --shard "$k/$count"
    fi
  done
  [[ ${#pids[@]} -eq 0 ]] || wait_all "simulate $dataset" "${pids[@]}"
  rm -rf "$recording"/sessions/*.tmp.*  # left by a killed earlier run
  rm -f "$recording.incomplete"
}

log "cylhon $("$CYLHON" --version)"
scripts/fetch_assets.sh
mkdir -p "$WORK/recordings" "$WORK/candidates"

for stage in simulate calibrate reconstruct describe train evaluate experiment; do
  if ! stage_built "$stage"; then log "stage '$stage' is not built yet: stopping here"; exit 0; fi
done

for dataset in "${DATASETS[@]}"; do
  recording=$WORK/recordings/$dataset
  if [[ -f $recording.incomplete || ( $JOBS -gt 1 && ! -f $recording/recording.ini ) ]]; then
    log "simulate $dataset ($((JOBS > 1 ? JOBS : 2)) shards)"
    simulate_sharded "$dataset" "$recording"
  elif [[ ! -f $recording/recording.ini ]]; then
    log "simulate $dataset"
    "$CYLHON" simulate --config "configs/datasets/$dataset.ini" --out "$recording" --threads "$NPROC"
  fi
  # Calibration takes seconds and is deterministic: it reruns so a changed calibrate reaches the
  # results (the same bytes again => reconstruct below sees the same inputs and skips).
  log "calibrate $dataset"
  "$CYLHON" calibrate --recording "$recording" --out "$recording/calibration.yml"
  # reconstruct skips by itself an output whose inputs, options and code are unchanged (inputs_hash).
  candidates=$WORK/candidates/$dataset.h5
  log "reconstruct $dataset"
  if [[ $JOBS -le 1 ]]; then
    "$CYLHON" reconstruct --recording "$recording" --out "$candidates"
  else
    # One file per shard (named with N, so shards of a run with another JOBS are never mixed in);
    # each shard skips itself when up to date.
    shards=() pids=()
    for ((k = 1; k <= JOBS; k++)); do shards+=("$WORK/candidates/$dataset.shard${k}of$JOBS.h5"); done
    for ((k = 1; k <= JOBS; k++)); do
      "$CYLHON" reconstruct --recording "$recording" --shard "$k/$JOBS" --out "${shards[k-1]}" &
      pids+=($!)
    done
    wait_all "reconstruct $dataset" "${pids[@]}"
    # The experiments key their descriptor caches on the candidates' size and mtime: replace the
    # merged store only when its bytes change.
    "$CYLHON" merge --out "$candidates.merging.h5" "${shards[@]}"
    if cmp -s "$candidates.merging.h5" "$candidates"; then
      rm -f "$candidates.merging.h5"
    else
      mv "$candidates.merging.h5" "$candidates"
    fi
  fi
done

log "experiments"
"$CYLHON" experiment all --threads "$NPROC" --config configs/experiments/all.ini --set "experiment.work_dir=$WORK" \
  --out results
log "done: results/ (see results/*/table.md)"
