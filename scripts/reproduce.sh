#!/usr/bin/env bash
# The main job (`make reproduce`): from nothing to results/. Each stage is skipped when its output is
# complete (outputs are written to temporary names and renamed, so a present file is a finished one).
#   scripts/reproduce.sh [--build DIR] [--jobs N] [--work DIR] [--models DIR] [--results DIR]
#                        [--models-only] [--models-recipe train|rooms] [--dry-run] [--step NAME]
# --models-only: only the shipped detectors (models/), from what WORK already holds (the train
# candidates; with --models-recipe rooms also train_rooms' candidates and the train_rooms and
# val_rooms recordings). --models-recipe: how the detectors are trained (the block "the shipped
# detectors" below): train (the default, what ships) or rooms (hard negatives mined in furnished
# rooms; train_rooms and val_rooms join the graph); e.g. into another folder:
#   scripts/reproduce.sh --jobs 2 --models-only --models-recipe rooms --models cache/rooms_models
# --dry-run: print the step graph (the makefile the run would use) and stop.
# --step NAME: only that step (the graph's steps below; scripts/slurm/submit_reproduce.sh submits
# each as a job). --results DIR: the experiments' and studies' folder (default results).
#
# The work is a graph of steps, run by `make -j JOBS` (GNU make only schedules: every step is this
# script again with --step NAME):
#   dataset-D     simulate, calibrate and reconstruct dataset D (train test_hard test_easy scenes crowd,
#                 and train_rooms with --models-recipe rooms; test_single and val_rooms are searched
#                 whole: not reconstructed; the rooms' single cameras have no calibration target to
#                 calibrate on)
#   models        the shipped detectors, from train's candidates (--models-recipe rooms: also
#                 train_rooms', a round of hard negatives mined in train_rooms, measured on val_rooms)
#   experiment-E  `cylhon experiment E` into results/E, once the datasets it reads exist
#   sweep-S       the study configs/sweeps/S.ini into results/sweeps/S (no dataset of the above)
#   readme        results/README.md, last
# Most steps are one libsvm training after another on one core, so JOBS = 2 keeps both cores of a
# 2-core machine busy with two steps. Every step writes what it would write alone (the caches are
# shared, and an entry is renamed into place whole), so the results do not depend on JOBS or on the
# order the steps ran in. Each line a step prints is prefixed with its name; the wall and CPU time of
# every step are summed up at the end (and kept in WORK/reproduce-times.txt).
# Within a dataset step, JOBS > 1 runs reconstruct's shards in parallel
# (candidates/<dataset>.shard<k>of<N>.h5, then `cylhon merge`); simulate runs as one process on
# max(JOBS, cores) threads (in shards only to resume a folder an earlier version left sharded).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=build
JOBS=1
WORK=${CYLHON_WORK:-cache/work}
MODELS=models
RESULTS=results
MODELS_ONLY=0
MODELS_RECIPE=train
STEP=
DRY_RUN=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) BUILD=$2; shift 2 ;;
    --jobs) JOBS=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --models) MODELS=$2; shift 2 ;;
    --results) RESULTS=$2; shift 2 ;;
    --models-only) MODELS_ONLY=1; shift ;;
    --models-recipe) MODELS_RECIPE=$2; shift 2 ;;
    --step) STEP=$2; shift 2 ;;
    --dry-run) DRY_RUN=1; shift ;;
    *) echo "reproduce.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
CYLHON=$BUILD/cylhon
NPROC=$(nproc 2>/dev/null || echo 2)
case $MODELS_RECIPE in
  train) ROOMS=() ;;
  rooms) ROOMS=(train_rooms val_rooms) ;;  # the rooms the recipe trains on, mines and measures on
  *) echo "reproduce.sh: --models-recipe $MODELS_RECIPE (expected train or rooms)" >&2; exit 2 ;;
esac
DATASETS=(train test_hard test_easy scenes crowd test_single "${ROOMS[@]}")
# Detected or searched whole (detection, validation), never reconstructed into candidates.
RECORDING_ONLY=(test_single val_rooms)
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

# run_job OUT CMD...: CMD with its stdout into OUT; in the background with JOBS > 1 (its pid added
# to the caller's `pids`, for wait_all), else to its end now.
run_job() {
  local out=$1
  shift
  if [[ $JOBS -gt 1 ]]; then "$@" >"$out" & pids+=($!); else "$@" >"$out"; fi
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

# ---- one dataset (the step dataset-D): simulate, calibrate, reconstruct ----
step_dataset() {
  local dataset=$1 recording candidates shards pids k
  recording=$WORK/recordings/$dataset
  if [[ -f $recording.incomplete ]]; then
    log "simulate $dataset (resuming its $((JOBS > 1 ? JOBS : 2)) shards)"
    simulate_sharded "$dataset" "$recording"
  elif [[ ! -f $recording/recording.ini ]]; then
    # One process on every core: each shard would plan (and label) every session again, and the
    # labelling is a third of the simulation. A killed run leaves RECORDING.tmp.<pid>, removed here.
    log "simulate $dataset"
    rm -rf "$recording".tmp.*
    "$CYLHON" simulate --config "configs/datasets/$dataset.ini" --out "$recording" \
      --threads "$((JOBS > NPROC ? JOBS : NPROC))"
  fi
  # Calibration takes seconds and is deterministic: it reruns so a changed calibrate reaches the
  # results (the same bytes again => reconstruct below sees the same inputs and skips).
  if grep -q '^has_calibration_target *= *true' "$recording/recording.ini"; then
    log "calibrate $dataset"
    "$CYLHON" calibrate --recording "$recording" --out "$recording/calibration.yml"
  else  # single cameras at drawn poses: calibration_initial.yml is their calibration
    log "calibrate $dataset: no calibration target, calibration_initial.yml is used"
  fi
  # The recordings only searched whole (detection, validation) need no candidates.
  case " ${RECORDING_ONLY[*]} " in *" $dataset "*) return 0 ;; esac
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
}

# ---- the shipped detectors: models/{,first_pass/}{cpc,spc}.svm.xz + .descriptors + PROVENANCE ----
# cpc: the complete point clouds (for recordings of several Kinects); spc: the single Kinect views,
# the Kinects pooled (for one Kinect). Two recipes (--models-recipe):
#   train  (the default, what ships) the rows of train alone, libsvm's probability model.
#   rooms  as Dalal & Triggs trained their HOG detector: a first model on the rows of train and
#          train_rooms (furnished rooms with doors, windows, floor clutter, people anywhere up to 5 m,
#          single cameras at drawn poses, IR dropouts); it searches train_rooms (cylhon mine), every
#          false detection becomes negative rows, and the model retrained on all rows is the result
#          (MINING_ROUNDS rounds: Dalal & Triggs found more than one make little difference, and
#          two rounds here moved val_rooms' AP by under 0.01). Every round's model is measured on
#          val_rooms (other rooms, never trained on or mined), into PROVENANCE. The probability
#          model is fitted on 2 subject-grouped folds ([svm] probability_folds): libsvm's own costs
#          three times as much on these 36k rows. Not what ships: docs/real-rooms.md says why.
# The linear first passes are trained on the final rows. Runs beside the experiments: they need
# nothing they make (C and gamma are fixed in configs/models.ini). Skipped when MODELS/PROVENANCE
# records the same inputs (the candidates' and recordings' bytes, configs/models.ini, the recipe,
# this cylhon's version and commit); else rebuilt in WORK/shipped_models and moved into MODELS with
# PROVENANCE last, so a present PROVENANCE means a complete set.
MINING_ROUNDS=1
ship_models() {
  local staging=$WORK/shipped_models model views kernel key size version file stem round dataset
  local rooms_recording=$WORK/recordings/train_rooms val_recording=$WORK/recordings/val_rooms
  local stores=(train) rounds=0 recipe_sets=() inputs=()
  if [[ $MODELS_RECIPE == rooms ]]; then
    stores=(train train_rooms) rounds=$MINING_ROUNDS
    recipe_sets=(--set svm.probability_folds=2 --set svm.cache_mb=6000)
    inputs=("$rooms_recording/recording.ini" "$rooms_recording/labels.csv"
      "$val_recording/recording.ini" "$val_recording/labels.csv")
  fi
  for dataset in "${stores[@]}"; do inputs=("$WORK/candidates/$dataset.h5" "${inputs[@]}"); done
  # model (path under MODELS), descriptor views, kernel: the RBF detectors and their linear first
  # passes (cylhon detect --first-pass; the detection experiment's scan-linear and scan-cascade).
  local models=("cpc cpc rbf" "spc single rbf" "first_pass/cpc cpc linear" "first_pass/spc single linear")
  for file in "${inputs[@]}"; do
    if [[ ! -f $file ]]; then log "models: $file is missing"; return 1; fi
  done
  version=$("$CYLHON" --version)
  key=$({ sha256sum "${inputs[@]}" configs/models.ini | cut -d' ' -f1
    echo "$version"; [[ $MODELS_RECIPE == train ]] || echo "recipe $MODELS_RECIPE, rounds $rounds"; } |
    sha256sum | cut -d' ' -f1)
  local complete=1
  for entry in "${models[@]}"; do
    read -r model views kernel <<<"$entry"
    for file in "$model.svm.xz" "$model.svm.descriptors"; do [[ -f $MODELS/$file ]] || complete=0; done
  done
  if [[ $complete -eq 1 && -f $MODELS/PROVENANCE ]] && grep -qx "inputs = $key" "$MODELS/PROVENANCE"; then
    log "models: $MODELS up to date"
    return 0
  fi
  rm -rf "$staging"
  mkdir -p "$staging" "$MODELS/first_pass"
  local pids=()
  for views in cpc single; do
    for dataset in "${stores[@]}"; do
      log "models: describe $dataset (descriptor.views = $views)"
      run_job /dev/null "$CYLHON" describe --quiet --config configs/models.ini \
        --set "descriptor.views=$views" --candidates "$WORK/candidates/$dataset.h5" \
        --out "$staging/$views.$dataset.h5"
    done
  done
  [[ ${#pids[@]} -eq 0 ]] || wait_all "models: describe" "${pids[@]}"
  # train_views VIEWS KERNEL OUT: a model on every store of VIEWS so far (the datasets', then the
  # rows mined so far), its report into OUT.txt.
  train_views() {
    local views=$1 kernel=$2 out=$3 descriptors=() store
    for dataset in "${stores[@]}"; do descriptors+=(--descriptors "$staging/$views.$dataset.h5"); done
    for store in "$staging/$views".mined*.h5; do
      [[ -f $store ]] && descriptors+=(--descriptors "$store")
    done
    run_job "$out.txt" "$CYLHON" train --quiet --config configs/models.ini "${recipe_sets[@]}" \
      --set "descriptor.views=$views" --set "svm.kernel=$kernel" "${descriptors[@]}" --out "$out"
  }
  # One libsvm training (single-threaded) or one search per view: with JOBS > 1 the two views run
  # side by side.
  for ((round = 0; round <= rounds; round++)); do
    if [[ $round -gt 0 ]]; then
      pids=()
      for views in cpc single; do
        log "models: round $round: mine train_rooms with the round $((round - 1)) $views model"
        run_job "$staging/$views.mined$round.txt" "$CYLHON" mine --quiet --config configs/models.ini \
          --set "descriptor.views=$views" --recording "$rooms_recording" \
          --model "$staging/$views.round$((round - 1)).svm" --out "$staging/$views.mined$round.h5"
      done
      [[ ${#pids[@]} -eq 0 ]] || wait_all "models: mine" "${pids[@]}"
    fi
    pids=()
    for views in cpc single; do
      log "models: $([[ $rounds -eq 0 ]] || echo "round $round: ")train the $views model (rbf)"
      train_views "$views" rbf "$staging/$views.round$round.svm"
    done
    [[ ${#pids[@]} -eq 0 ]] || wait_all "models: train" "${pids[@]}"
    [[ $MODELS_RECIPE == rooms ]] || continue
    pids=()
    for views in cpc single; do
      log "models: round $round: the $views model on val_rooms"
      run_job "$staging/$views.round$round.validation.txt" "$CYLHON" mine --quiet \
        --config configs/models.ini --set "descriptor.views=$views" --recording "$val_recording" \
        --model "$staging/$views.round$round.svm" --validate-only
    done
    [[ ${#pids[@]} -eq 0 ]] || wait_all "models: validate" "${pids[@]}"
  done
  # The last round's models are the shipped ones; each model's report (train's stdout) is
  # STEM.svm.txt, as train_views writes it.
  local -A model_of=([cpc]=cpc [single]=spc)
  for views in cpc single; do
    for file in svm svm.descriptors svm.txt; do
      mv "$staging/$views.round$rounds.$file" "$staging/${model_of[$views]}.$file"
    done
  done
  pids=()
  for views in cpc single; do
    log "models: train first_pass/${model_of[$views]} (linear, descriptor.views = $views)"
    train_views "$views" linear "$staging/first_pass_${model_of[$views]}.svm"
  done
  [[ ${#pids[@]} -eq 0 ]] || wait_all "models: train" "${pids[@]}"
  # Single-threaded xz (its multi-threaded blocks are other bytes), the four side by side with JOBS > 1.
  pids=()
  for entry in "${models[@]}"; do
    read -r model views kernel <<<"$entry"
    stem=$staging/${model//\//_}
    run_job "$stem.svm.xz" xz -9 --threads=1 --stdout "$stem.svm"
  done
  [[ ${#pids[@]} -eq 0 ]] || wait_all "models: xz" "${pids[@]}"
  for entry in "${models[@]}"; do
    read -r model views kernel <<<"$entry"
    stem=$staging/${model//\//_}
    size=$(stat -c %s "$stem.svm.xz")
    if [[ $size -ge $((8 * 1024 * 1024)) ]]; then
      log "models: $model.svm.xz is $size bytes (the limit is 8 MB): not shipped"
      return 1
    fi
  done
  {
    echo "# What produced the detectors in this folder (scripts/reproduce.sh; models/README.md)."
    echo "inputs = $key"
    echo "cylhon = $version"
    # results/ and models/ are this run's own outputs (other steps write them meanwhile), not source.
    echo "source = $(git rev-parse HEAD 2>/dev/null || echo unknown)$(git diff --quiet HEAD -- . \
      ':(exclude)results' ':(exclude)models' 2>/dev/null || echo ' (uncommitted changes)')"
    for dataset in "${stores[@]}"; do
      echo "dataset = $dataset (configs/datasets/$dataset.ini): $WORK/candidates/$dataset.h5," \
        "sha256 $(sha256sum "$WORK/candidates/$dataset.h5" | cut -d' ' -f1)"
    done
    if [[ $MODELS_RECIPE == rooms ]]; then
      echo "recipe = rooms: mined in train_rooms (configs/datasets/train_rooms.ini), $rounds round(s);" \
        "validated on val_rooms (configs/datasets/val_rooms.ini), never trained on or mined;" \
        "${recipe_sets[*]}"
    fi
    echo "options = configs/models.ini, sha256 $(sha256sum configs/models.ini | cut -d' ' -f1);" \
      "[descriptor] and the rest: configs/default.ini's defaults"
    grep -v '^#' configs/models.ini | grep . | sed 's/^/  /'
    if [[ $MODELS_RECIPE == rooms ]]; then
      for ((round = 0; round <= rounds; round++)); do
        for views in cpc single; do
          echo "round $round, descriptor.views = $views:"
          [[ $round -eq 0 ]] || sed -n 's/^mined: /  mined in train_rooms: /p' "$staging/$views.mined$round.txt"
          sed -n 's/^validation: /  val_rooms: /p' "$staging/$views.round$round.validation.txt"
        done
      done
    fi
    for entry in "${models[@]}"; do
      read -r model views kernel <<<"$entry"
      stem=$staging/${model//\//_}
      echo "$model.svm.xz = svm.kernel = $kernel, descriptor.views = $views," \
        "$(stat -c %s "$stem.svm") bytes, $(stat -c %s "$stem.svm.xz") compressed"
      sed 's/^/  /' "$stem.svm.txt"
    done
  } >"$staging/PROVENANCE"
  rm -f "$MODELS/PROVENANCE"
  for entry in "${models[@]}"; do
    read -r model views kernel <<<"$entry"
    stem=$staging/${model//\//_}
    mv "$stem.svm.xz" "$MODELS/$model.svm.xz"
    cp "$stem.svm.descriptors" "$MODELS/$model.svm.descriptors"
  done
  mv "$staging/PROVENANCE" "$MODELS/PROVENANCE"
  log "models: $MODELS/{cpc,spc}.svm.xz and $MODELS/first_pass/{cpc,spc}.svm.xz written"
}
# ---- the steps that run experiments, studies and the results' index ----
step_experiment() {
  "$CYLHON" experiment "$1" --threads "$NPROC" --config configs/experiments/all.ini \
    --set "experiment.work_dir=$WORK" --out "$RESULTS/$1"
}
# A study's nodes are cached in cache/sweeps (the sweeps' work_dir): recordings shared by studies are
# simulated once, and a rerun computes only what changed.
step_sweep() {
  "$CYLHON" sweep --threads "$NPROC" --config "configs/sweeps/$1.ini" --out "$RESULTS/sweeps/$1"
}
step_readme() { /usr/bin/python3 scripts/results_readme.py "$RESULTS"; }

run_step() {
  case "$1" in
    dataset-*) step_dataset "${1#dataset-}" ;;
    models) ship_models ;;
    experiment-*) step_experiment "${1#experiment-}" ;;
    sweep-*) step_sweep "${1#sweep-}" ;;
    readme) step_readme ;;
    *) echo "reproduce.sh: unknown step '$1'" >&2; return 2 ;;
  esac
}

# --step NAME: one step (what the schedule below runs), timed into WORK/reproduce-times.txt.
if [[ -n $STEP ]]; then
  mkdir -p "$WORK"
  TIMEFORMAT="%R %U %S"
  started=$(date +%s)
  { time run_step "$STEP" 2>&3; } 3>&2 2>"$WORK/times.$STEP"
  read -r wall user sys <"$WORK/times.$STEP"
  rm -f "$WORK/times.$STEP"
  echo "$STEP $started $wall $user $sys" >>"$WORK/reproduce-times.txt"
  log "done in ${wall%.*} s (CPU ${user%.*} s user, ${sys%.*} s system)"
  exit 0
fi

# The graph. A step's prerequisites are what it reads. The paper experiments after table1 also wait
# for it (order only): it makes the C and γ grid search they all reuse, which two of them started
# together would each compute. The studies need none of it and run side by side: a node two of them
# share is computed by the first to lock it and found done by the other (sweep/sweep.h).
PAPER_DATA="dataset-train dataset-test_hard dataset-test_easy"
SWEEPS=()
for sweep in configs/sweeps/*.ini; do SWEEPS+=("sweep-$(basename "$sweep" .ini)"); done
EXPERIMENTS=(experiment-table1 experiment-fig11 experiment-orientation experiment-fig10
  experiment-fig9 experiment-table2 experiment-detection)
schedule() {
  local step
  echo "SHELL := /bin/bash"
  echo ".SHELLFLAGS := -o pipefail -ec"
  echo ".PHONY: all readme models ${DATASETS[*]/#/dataset-} ${EXPERIMENTS[*]} ${SWEEPS[*]}"
  if [[ $MODELS_ONLY -eq 1 ]]; then
    echo "all: models"
  else
    echo "all: readme"
    echo "readme: models ${EXPERIMENTS[*]} ${SWEEPS[*]}"
    echo "models: dataset-train${ROOMS[*]/#/ dataset-}"
    echo "experiment-table1: $PAPER_DATA"
    for step in experiment-fig11 experiment-orientation experiment-fig10 experiment-fig9; do
      echo "$step: $PAPER_DATA | experiment-table1"
    done
    echo "experiment-table2: $PAPER_DATA dataset-scenes | experiment-table1"
    echo "experiment-detection: dataset-crowd dataset-scenes dataset-test_single models"
  fi
  for step in readme models ${DATASETS[*]/#/dataset-} "${EXPERIMENTS[@]}" "${SWEEPS[@]}"; do
    [[ $MODELS_ONLY -eq 0 || $step == models ]] || continue
    printf '%s:\n\t@%q --build %q --jobs %q --work %q --models %q --models-recipe %q --results %q --step %s 2>&1 | sed -u "s/^/[%s] /"\n' \
      "$step" "$0" "$BUILD" "$JOBS" "$WORK" "$MODELS" "$MODELS_RECIPE" "$RESULTS" "$step" "$step"
  done
}
if [[ $DRY_RUN -eq 1 ]]; then schedule; exit 0; fi

log "cylhon $("$CYLHON" --version)"
scripts/fetch_assets.sh
mkdir -p "$WORK/recordings" "$WORK/candidates"
for stage in simulate calibrate reconstruct describe train evaluate experiment; do
  if ! stage_built "$stage"; then log "stage '$stage' is not built yet: stopping here"; exit 0; fi
done

rm -f "$WORK/reproduce-times.txt"
log "$((${#DATASETS[@]} + ${#EXPERIMENTS[@]} + ${#SWEEPS[@]} + 2)) steps, $JOBS at a time (make -j $JOBS)"
schedule >"$WORK/reproduce.mk"
status=0
started=$(date +%s)
make --no-print-directory -f "$WORK/reproduce.mk" -j "$JOBS" all || status=$?
# Where the time went: every step that ran, longest first, and the CPU time they took together.
if [[ -f $WORK/reproduce-times.txt ]]; then
  log "$(($(date +%s) - started)) s wall for the steps; each step's wall and CPU seconds, longest first:"
  sort -k3,3gr "$WORK/reproduce-times.txt" | awk '
    { printf "  %-24s %7.0f s wall %7.0f s CPU\n", $1, $3, $4 + $5; cpu += $4 + $5 }
    END { printf "  %-24s %7s        %7.0f s CPU\n", "all steps", "", cpu }'
fi
if [[ $status -ne 0 ]]; then log "a step failed (its lines above say which): stopping"; exit "$status"; fi
if [[ $MODELS_ONLY -eq 1 ]]; then log "done: $MODELS (--models-only)"; exit 0; fi
log "done: $RESULTS/ (see $RESULTS/README.md)"
