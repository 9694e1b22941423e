#!/usr/bin/env bash
# Submits the whole `make reproduce` pipeline to Slurm: the datasets as job arrays, then every other
# step of scripts/reproduce.sh's graph as one job, chained with --dependency=afterok as the graph says
# (`scripts/reproduce.sh --dry-run` prints it; this script reads it from there):
#   for each dataset (the graph's dataset-D steps: train test_hard test_easy scenes crowd test_single;
#   the recordings detected whole get no reconstruct and merge, and the rigs of single cameras no
#   calibrate):
#     simulate.sbatch    --array=0-(N-1)%K   sessions of configs/datasets/<dataset>.ini -> recordings/<dataset>
#     calibrate          one job, afterok:simulate       -> recordings/<dataset>/calibration.yml
#     reconstruct.sbatch --array=0-(N-1)%K, afterok:calibrate -> candidates/<dataset>.shard<k>of<N>.h5
#     merge.sbatch       one job, afterok:reconstruct    -> candidates/<dataset>.h5
#   every other step     `scripts/reproduce.sh --step NAME`, afterok the steps it reads (and table1 for
#                        the paper experiments): models, experiment-E -> RESULTS/E, sweep-S (the studies)
#                        -> RESULTS/sweeps/S, readme (RESULTS/README.md) last
# Stages whose output is complete are not submitted again (calibration.yml marks a finished recording,
# candidates/<dataset>.h5 finished candidates), every task skips shards already written, and every
# step skips what is up to date, so after a failure rerun this script: only what is missing runs.
#   scripts/slurm/submit_reproduce.sh [--shards N] [--max-running K] [--work DIR] [--results DIR]
#       [--cylhon PATH] [--datasets "train test_hard ..."] [--no-experiment] [--dry-run] [-- SBATCH_OPTIONS...]
#   --shards N       tasks per array (default 8); --max-running K: at most K of them at once (default N)
#   --work DIR       shared work folder every node sees (default cache/work, as reproduce.sh)
#   --results DIR    the experiments' and studies' folder (default results)
#   --cylhon PATH    the cylhon executable, on a shared file system (default build/cylhon); its folder
#                    is reproduce.sh's --build
#   --datasets LIST  these datasets as arrays (default: every dataset of the graph); another dataset a
#                    step needs runs as one job (reproduce.sh --step dataset-D)
#   --no-experiment  stop after the candidate stores (no step after the datasets)
#   --dry-run        print the sbatch commands instead of submitting
#   SBATCH_OPTIONS   passed to every sbatch, e.g. -- --partition=cpu --account=proj --time=04:00:00
# Logs go to WORK/slurm-logs/. Watch with `squeue -u $USER`; the last job id printed is readme's.
set -euo pipefail
cd "$(dirname "$0")/../.."
SHARDS=8
MAX_RUNNING=
WORK=${CYLHON_WORK:-cache/work}
RESULTS=results
CYLHON=build/cylhon
DATASETS=
DRY_RUN=0
EXPERIMENT=1
SBATCH_OPTIONS=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --shards) SHARDS=$2; shift 2 ;;
    --max-running) MAX_RUNNING=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --results) RESULTS=$2; shift 2 ;;
    --cylhon) CYLHON=$2; shift 2 ;;
    --datasets) DATASETS=$2; shift 2 ;;
    --dry-run) DRY_RUN=1; shift ;;
    --no-experiment) EXPERIMENT=0; shift ;;
    --) shift; SBATCH_OPTIONS=("$@"); break ;;
    *) echo "submit_reproduce.sh: unknown argument $1 (see the header of $0)" >&2; exit 2 ;;
  esac
done
[[ $SHARDS =~ ^[1-9][0-9]*$ ]] || { echo "submit_reproduce.sh: --shards must be a positive integer" >&2; exit 2; }
MAX_RUNNING=${MAX_RUNNING:-$SHARDS}
# The graph: "step: prerequisites | order-only prerequisites" lines of reproduce.sh's makefile.
declare -A NEEDS=()
STEPS=()
while IFS= read -r line; do
  [[ $line == .PHONY:* ]] && read -r -a STEPS <<<"${line#.PHONY:}"
  [[ $line =~ ^([a-z][a-z0-9_-]*):\ (.+)$ ]] || continue
  [[ ${BASH_REMATCH[1]} == all ]] && continue
  NEEDS[${BASH_REMATCH[1]}]=${BASH_REMATCH[2]//|/}
done < <(scripts/reproduce.sh --dry-run)
if [[ -z $DATASETS ]]; then
  for step in "${STEPS[@]}"; do [[ $step == dataset-* ]] && DATASETS+="${step#dataset-} "; done
fi
mkdir -p "$WORK/recordings" "$WORK/candidates" "$WORK/slurm-logs" "$RESULTS"
WORK=$(cd "$WORK" && pwd)
RESULTS=$(cd "$RESULTS" && pwd)
[[ $DRY_RUN == 1 || -x $CYLHON ]] || { echo "submit_reproduce.sh: $CYLHON is not built (make build)" >&2; exit 2; }
CYLHON=$(cd "$(dirname "$CYLHON")" && pwd)/$(basename "$CYLHON")
export CYLHON
SLURM_DIR=$PWD/scripts/slurm
LOGS=$WORK/slurm-logs
ARRAY="0-$((SHARDS - 1))%$MAX_RUNNING"
JOB_ID=1000  # dry-run ids count up from here

# submit "DEPENDENCY_IDS" SBATCH_ARGS...: submits, sets JOB_ID.
submit() {
  local after=$1; shift
  local dependency=()
  [[ -n $after ]] && dependency=(--dependency="afterok:${after// /:}")
  local command=(sbatch --parsable --chdir="$PWD" --export=ALL,CYLHON="$CYLHON",CYLHON_SHARDS="$SHARDS" "${dependency[@]}"
                 "${SBATCH_OPTIONS[@]}" "$@")
  if [[ $DRY_RUN == 1 ]]; then
    echo "${command[*]}" >&2
    JOB_ID=$((JOB_ID + 1))
  else
    JOB_ID=$("${command[@]}" | cut -d';' -f1)
    [[ -n $JOB_ID ]] || { echo "submit_reproduce.sh: sbatch failed: ${command[*]}" >&2; exit 1; }
  fi
}
log() { echo "[submit_reproduce] $*" >&2; }

# On the login node: the asset cache must be on the shared file system.
if [[ $DRY_RUN == 1 ]]; then log "(dry run) scripts/fetch_assets.sh"; else scripts/fetch_assets.sh; fi
merges=()
declare -A JOB_OF=()  # step -> its job id ("" when complete before this submission)
# The recordings detected whole, never reconstructed (scripts/reproduce.sh's RECORDING_ONLY).
RECORDING_ONLY=" test_single val_rooms "
# Whether a dataset records the calibration sphere (rigs of single cameras do not: their
# calibration_initial.yml is used, as scripts/reproduce.sh does).
has_target() {
  ! awk '/^\[/ { section = $0 } section == "[calibration_target]" && /^enabled *= *false/ { off = 1 }
    END { exit !off }' "configs/datasets/$1.ini"
}
for dataset in $DATASETS; do
  JOB_OF[dataset-$dataset]=""
  recording=$WORK/recordings/$dataset
  candidates=$WORK/candidates/$dataset.h5
  calibrated=""
  recorded=$recording/calibration.yml
  has_target "$dataset" || recorded=$recording/recording.ini
  if [[ ! -f $recorded ]]; then
    submit "" --array="$ARRAY" --job-name="simulate-$dataset" --output="$LOGS/%x-%A_%a.out" \
      "$SLURM_DIR/simulate.sbatch" "$PWD/configs/datasets/$dataset.ini" "$recording"
    simulated=$JOB_ID
    if has_target "$dataset"; then
      submit "$simulated" --job-name="calibrate-$dataset" --output="$LOGS/%x-%j.out" \
        --wrap="exec \"$CYLHON\" calibrate --recording \"$recording\" --out \"$recording/calibration.yml\""
      calibrated=$JOB_ID
      log "$dataset: simulate array $simulated, calibrate $calibrated"
    else
      calibrated=$simulated
      log "$dataset: simulate array $simulated (no calibration target)"
    fi
  fi
  if [[ $RECORDING_ONLY == *" $dataset "* ]]; then
    JOB_OF[dataset-$dataset]=$calibrated
    [[ -z $calibrated ]] || merges+=("$calibrated")
    log "$dataset: recording only, job ${calibrated:-(complete)}"
    continue
  fi
  if [[ ! -f $candidates ]]; then
    submit "$calibrated" --array="$ARRAY" --job-name="reconstruct-$dataset" \
      --output="$LOGS/%x-%A_%a.out" "$SLURM_DIR/reconstruct.sbatch" "$recording" "$candidates"
    reconstructed=$JOB_ID
    submit "$reconstructed" --job-name="merge-$dataset" --output="$LOGS/%x-%j.out" \
      "$SLURM_DIR/merge.sbatch" "$candidates" "$SHARDS"
    merged=$JOB_ID
    merges+=("$merged")
    JOB_OF[dataset-$dataset]=$merged
    log "$dataset: reconstruct array $reconstructed, merge $merged"
  fi
done
if [[ $EXPERIMENT == 0 ]]; then
  log "no experiment job; candidate stores after jobs ${merges[*]:-(none: all complete)}"
  echo "${merges[*]:-}"
  exit 0
fi
BUILD_DIR=$(dirname "$CYLHON")
# submit_step STEP: submits what STEP needs first (depth first), then STEP after those jobs.
submit_step() {
  local step=$1 need after=()
  [[ -v JOB_OF[$step] ]] && return 0
  for need in ${NEEDS[$step]:-}; do
    submit_step "$need"
    [[ -n ${JOB_OF[$need]} ]] && after+=("${JOB_OF[$need]}")
  done
  submit "${after[*]:-}" --job-name="$step" --output="$LOGS/%x-%j.out" \
    --wrap="exec scripts/reproduce.sh --build \"$BUILD_DIR\" --work \"$WORK\" --results \"$RESULTS\" --step $step"
  JOB_OF[$step]=$JOB_ID
  log "$step: job $JOB_ID${after[*]:+ (after ${after[*]})}"
}
for step in "${STEPS[@]}"; do
  [[ $step == dataset-* || $step == all ]] && continue
  submit_step "$step"
done
log "every step submitted; logs in $LOGS; results/README.md last (job ${JOB_OF[readme]})"
echo "${JOB_OF[readme]}"
