#!/usr/bin/env bash
# The main job (`make reproduce`): from nothing to results/. Each stage is skipped when its output is
# complete (outputs are written to temporary names and renamed, so a present file is a finished one).
#   scripts/reproduce.sh [--build DIR] [--jobs N] [--work DIR]
# JOBS > 1 runs the shards of each batch stage in parallel on this machine.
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
DATASETS=(train test_hard test_easy scenes)
log() { echo "[reproduce $(date +%H:%M:%S)] $*"; }

stage_built() {  # a subcommand whose stage is not built exits 2 with "not built yet"
  ! "$CYLHON" "$1" --help 2>&1 | grep -q "not built yet"
}

# run_sharded OUT_PATTERN CMD...: runs CMD with --shard k/JOBS for k = 1..JOBS in parallel (JOBS > 1).
run_sharded() {
  local pids=() k
  if [[ $JOBS -le 1 ]]; then "$@"; return; fi
  for ((k = 1; k <= JOBS; k++)); do "$@" --shard "$k/$JOBS" & pids+=($!); done
  for pid in "${pids[@]}"; do wait "$pid"; done
}

log "cylhon $("$CYLHON" --version)"
scripts/fetch_assets.sh
mkdir -p "$WORK/recordings" "$WORK/candidates"

for stage in simulate calibrate reconstruct describe train evaluate experiment; do
  if ! stage_built "$stage"; then log "stage '$stage' is not built yet: stopping here"; exit 0; fi
done

for dataset in "${DATASETS[@]}"; do
  recording=$WORK/recordings/$dataset
  if [[ ! -f $recording/recording.ini ]]; then
    log "simulate $dataset"
    "$CYLHON" simulate --config "configs/datasets/$dataset.ini" --out "$recording"
  fi
  if [[ ! -f $recording/calibration.yml ]]; then
    log "calibrate $dataset"
    "$CYLHON" calibrate --recording "$recording" --out "$recording/calibration.yml"
  fi
  candidates=$WORK/candidates/$dataset.h5
  if [[ ! -f $candidates ]]; then
    log "reconstruct $dataset"
    if [[ $JOBS -le 1 ]]; then
      "$CYLHON" reconstruct --recording "$recording" --out "$candidates"
    else
      shards=()
      for ((k = 1; k <= JOBS; k++)); do shards+=("$WORK/candidates/$dataset.shard$k.h5"); done
      for ((k = 1; k <= JOBS; k++)); do
        [[ -f ${shards[k-1]} ]] || "$CYLHON" reconstruct --recording "$recording" --shard "$k/$JOBS" \
          --out "${shards[k-1]}" &
      done
      wait
      "$CYLHON" merge --out "$candidates" "${shards[@]}"
    fi
  fi
done

log "experiments"
"$CYLHON" experiment all --config configs/experiments/all.ini --set "experiment.work_dir=$WORK" \
  --out results
log "done: results/ (see results/*/table.md)"
