#!/usr/bin/env bash
# A real Slurm run of the describe stage: starts munged + slurmctld + slurmd for one node on localhost
# (everything in a private temp folder: key, sockets, state, spool, logs, ports chosen free), submits
# scripts/slurm/describe.sbatch as a 2-task array (--array=0-1%2) and scripts/slurm/merge.sbatch
# chained with --dependency=afterok, waits, and checks the merged store equals a single
# `cylhon describe` run byte for byte (cmp). Then a task cancelled mid-run: an array on
# CANCEL_CANDIDATES.h5 (large enough that a task runs for seconds) has task 1 scancel'ed while
# cylhon works (Slurm sends SIGTERM, then SIGKILL after KillWait), which must leave no shard and
# no temporary file and say what was finished; resubmitting that task and merging gives the
# single run's bytes. The daemons are stopped on exit whatever happens.
#   tests/integration/slurm_test.sh CYLHON CANDIDATES.h5 WORK_DIR CANCEL_CANDIDATES.h5
# CYLHON_SLURM_TEST_HOOK="commands": run them on the running cluster at the end (manual checks).
# Exit 0 pass, 1 fail, 77 skipped (the daemons cannot start here: not installed, not root, ...) with
# the reason on stdout. Run by tests/integration/slurm_test.cpp (ctest), which makes CANDIDATES.h5.
set -uo pipefail
USAGE="usage: slurm_test.sh CYLHON CANDIDATES.h5 WORK_DIR CANCEL_CANDIDATES.h5"
CYLHON=${1:?$USAGE}
CANDIDATES=${2:?$USAGE}
WORK=${3:?$USAGE}
CANCEL_CANDIDATES=${4:?$USAGE}
SOURCE=$(cd "$(dirname "$0")/../.." && pwd)
TIMEOUT_S=${CYLHON_SLURM_TEST_TIMEOUT:-90}

TEST_NAME=slurm_test
source "$SOURCE/tests/integration/slurm_cluster.sh"
[[ -x $CYLHON ]] || fail "$CYLHON is not an executable"
mkdir -p "$WORK" || fail "cannot create $WORK"
CYLHON=$(cd "$(dirname "$CYLHON")" && pwd)/$(basename "$CYLHON")
CANDIDATES=$(cd "$(dirname "$CANDIDATES")" && pwd)/$(basename "$CANDIDATES")
CANCEL_CANDIDATES=$(cd "$(dirname "$CANCEL_CANDIDATES")" && pwd)/$(basename "$CANCEL_CANDIDATES")
WORK=$(cd "$WORK" && pwd)


# The pipeline as a user submits it: the describe array, then the merge chained with afterok.
OUT=$WORK/descriptors.h5
rm -f "$OUT" "${OUT%.h5}".shard*of2.h5 "$WORK/single.h5"
export CYLHON
array=$(sbatch --parsable --array=0-1%2 --chdir="$WORK" --output="$T/logs/describe-%A_%a.out" \
  "$SOURCE/scripts/slurm/describe.sbatch" "$CANDIDATES" "$OUT") || { logs; fail "sbatch of the describe array failed"; }
JOBS+=("$array")
merge=$(sbatch --parsable --dependency="afterok:$array" --chdir="$WORK" --output="$T/logs/merge-%j.out" \
  "$SOURCE/scripts/slurm/merge.sbatch" "$OUT" 2) || { logs; fail "sbatch of the merge job failed"; }
JOBS+=("$merge")
say "submitted describe array $array (2 tasks, at most 2 at once) and merge job $merge (afterok:$array)"

wait_jobs "$array,$merge"
say "describe array: $(job_state "$array"); merge: $(job_state "$merge")"
[[ $(job_state "$array") == "COMPLETED " ]] || { logs; fail "the describe array did not complete"; }
[[ $(job_state "$merge") == "COMPLETED " ]] || { logs; fail "the merge job did not complete"; }
for k in 1 2; do [[ -f ${OUT%.h5}.shard${k}of2.h5 ]] || fail "shard $k/2 output missing"; done
[[ -f $OUT ]] || { logs; fail "$OUT was not written"; }
cat "$T"/logs/merge-*.out

"$CYLHON" describe --candidates "$CANDIDATES" --out "$WORK/single.h5" >/dev/null 2>"$WORK/single.log" ||
  { cat "$WORK/single.log"; fail "the single describe run failed"; }
cmp "$OUT" "$WORK/single.h5" || fail "the merged store differs from a single run's"
say "merged store from Slurm equals the single run byte for byte ($(stat -c %s "$OUT") bytes)"

# Resubmitting the finished pipeline redoes nothing: every task sees its output and skips.
rerun=$(sbatch --parsable --array=0-1 --chdir="$WORK" --output="$T/logs/rerun-%A_%a.out" --wait \
  "$SOURCE/scripts/slurm/describe.sbatch" "$CANDIDATES" "$OUT") || { logs; fail "resubmitted array failed"; }
grep -q "exists, skipped" "$T"/logs/rerun-*_0.out || { cat "$T"/logs/rerun-*; fail "a resubmitted task redid its shard"; }
say "resubmitted array $rerun skipped the finished shards"
# A task cancelled mid-run. The single run first: the reference bytes, and how long a task takes.
OUT=$WORK/cancelled.h5
started=$(date +%s%N)
"$CYLHON" describe --candidates "$CANCEL_CANDIDATES" --out "$WORK/cancel_single.h5" >/dev/null 2>"$WORK/cancel_single.log" ||
  { cat "$WORK/cancel_single.log"; fail "the single describe run of $CANCEL_CANDIDATES failed"; }
single_ms=$((($(date +%s%N) - started) / 1000000))
array=$(sbatch --parsable --array=0-1%2 --chdir="$WORK" --output="$T/logs/cancel-%A_%a.out" \
  "$SOURCE/scripts/slurm/describe.sbatch" "$CANCEL_CANDIDATES" "$OUT") || { logs; fail "sbatch of the second describe array failed"; }
JOBS+=("$array")
# Task 1 is cancelled once its cylhon process runs with its SIGTERM handler installed (not the
# batch shell before the exec, not cylhon before main), a tenth of the single run's time later: in
# its reading or describing (a shard is half the single run's work, and the start-up is over).
task_log=$T/logs/cancel-${array}_1.out
task_out=${OUT%.h5}.shard2of2.h5
catching_pid() {  # the pid of the task's cylhon once it catches SIGTERM (SigCgt bit 15), else ""
  local cmdline pid sigcgt
  for cmdline in $(grep -lzxF -- "$task_out" /proc/[0-9]*/cmdline 2>/dev/null); do
    pid=${cmdline#/proc/}
    pid=${pid%/cmdline}
    [[ $(tr '\0' '\n' <"$cmdline" 2>/dev/null | head -n 2) == "$CYLHON"$'\n'describe ]] || continue
    sigcgt=$(sed -n 's/^SigCgt:\s*//p' "/proc/$pid/status" 2>/dev/null)
    [[ -n $sigcgt ]] && (((0x$sigcgt >> 14) & 1)) && { echo "$pid"; return; }
  done
}
deadline=$((SECONDS + TIMEOUT_S))
until [[ -n $(catching_pid) ]]; do
  ((SECONDS < deadline)) || { squeue; logs; fail "task ${array}_1 did not start cylhon in $TIMEOUT_S s"; }
  [[ -z $(squeue -h -j "${array}_1" -o %i 2>/dev/null) ]] && { cat "$task_log"; fail "task ${array}_1 ended before it could be cancelled"; }
  sleep 0.02
done
sleep "$(awk -v ms="$single_ms" 'BEGIN { printf "%.2f", ms / 10000 }')"
scancel "${array}_1" || fail "scancel ${array}_1 failed"
wait_jobs "$array"
[[ $(job_state "${array}_0") == "COMPLETED " ]] || { logs; fail "task ${array}_0 did not complete"; }
[[ $(job_state "${array}_1") == "CANCELLED " ]] ||
  { cat "$task_log"; fail "task ${array}_1 was not cancelled mid-run (state $(job_state "${array}_1"); single run ${single_ms} ms)"; }
[[ ! -e ${OUT%.h5}.shard2of2.h5 ]] || fail "the cancelled task left its shard under the final name"
leftovers=$(find "$WORK" -name "$(basename "${OUT%.h5}").*.tmp.*")
[[ -z $leftovers ]] || fail "the cancelled task left temporary files: $leftovers"
grep -q "cylhon describe: terminated by SIGTERM; finished: " "$task_log" ||
  { cat "$task_log"; fail "the cancelled task did not say what was finished"; }
say "scancel ${array}_1 mid-run (single run ${single_ms} ms): cancelled, no shard and no temporary file left; it said: $(grep -o 'terminated by SIGTERM.*' "$task_log")"
# Resubmitted alone (CYLHON_SHARDS: the array's size is now 1), then the merge chained on it.
again=$(sbatch --parsable --array=1 --export=ALL,CYLHON_SHARDS=2 --chdir="$WORK" --output="$T/logs/again-%A_%a.out" \
  "$SOURCE/scripts/slurm/describe.sbatch" "$CANCEL_CANDIDATES" "$OUT") || { logs; fail "resubmitting task 1 failed"; }
JOBS+=("$again")
merge=$(sbatch --parsable --dependency="afterok:$again" --chdir="$WORK" --output="$T/logs/merge-cancelled-%j.out" \
  "$SOURCE/scripts/slurm/merge.sbatch" "$OUT" 2) || { logs; fail "sbatch of the merge after the resubmission failed"; }
JOBS+=("$merge")
wait_jobs "$again,$merge"
[[ $(job_state "$again") == "COMPLETED " ]] || { logs; fail "the resubmitted task did not complete"; }
[[ $(job_state "$merge") == "COMPLETED " ]] || { logs; fail "the merge after the resubmission did not complete"; }
cmp "$OUT" "$WORK/cancel_single.h5" || fail "the merged store after scancel + resubmit differs from a single run's"
say "resubmitted task ($again) + merge ($merge): merged store equals the single run byte for byte ($(stat -c %s "$OUT") bytes)"
# For manual runs: a command to run on this cluster before it stops (SLURM_CONF is exported).
if [[ -n ${CYLHON_SLURM_TEST_HOOK:-} ]]; then bash -c "$CYLHON_SLURM_TEST_HOOK" || fail "hook failed"; fi
echo "PASS"
