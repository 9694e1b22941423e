#!/usr/bin/env bash
# `cylhon sweep` on a real one-node Slurm cluster (tests/integration/slurm_cluster.sh): submits
# CONFIG with scripts/slurm/submit_sweep.sh as a 2-task array plus the final run chained with
# afterok, waits, and checks the final job wrote OUT/metrics.csv equal to REFERENCE_METRICS (a
# single `cylhon sweep` run of the same sweep in another node cache) byte for byte, and that the
# array tasks wrote no results. Exit 0 pass, 1 fail, 77 skipped (no Slurm here) with the reason.
#   tests/integration/slurm_sweep_test.sh CYLHON CONFIG OUT REFERENCE_METRICS
# Run by tests/integration/sweep_test.cpp (ctest), which writes CONFIG and the reference.
set -uo pipefail
USAGE="usage: slurm_sweep_test.sh CYLHON CONFIG OUT REFERENCE_METRICS"
CYLHON=${1:?$USAGE}
CONFIG=${2:?$USAGE}
OUT=${3:?$USAGE}
REFERENCE=${4:?$USAGE}
SOURCE=$(cd "$(dirname "$0")/../.." && pwd)
TIMEOUT_S=${CYLHON_SLURM_TEST_TIMEOUT:-240}
TEST_NAME=slurm_sweep_test
source "$SOURCE/tests/integration/slurm_cluster.sh"
[[ -x $CYLHON ]] || fail "$CYLHON is not an executable"

jobs=$("$SOURCE/scripts/slurm/submit_sweep.sh" "$CONFIG" "$OUT" --shards 2 --cylhon "$CYLHON" \
  --logs "$T/logs") || { logs; fail "submit_sweep.sh failed"; }
array=$(echo "$jobs" | sed -n 1p)
final=$(echo "$jobs" | sed -n 2p)
JOBS+=("$array" "$final")
say "submitted sweep array $array (2 tasks) and final run $final (afterok:$array)"
wait_jobs "$array,$final"
say "sweep array: $(job_state "$array"); final: $(job_state "$final")"
[[ $(job_state "$array") == "COMPLETED " ]] || { logs; fail "the sweep array did not complete"; }
[[ $(job_state "$final") == "COMPLETED " ]] || { logs; fail "the final sweep run did not complete"; }
grep -q "sweep shard 1/2: its points are in" "$T"/logs/sweep-"${array}"_0.out ||
  { cat "$T"/logs/sweep-"${array}"_0.out; fail "array task 0 did not run as shard 1/2"; }
grep -q "stage runs: simulate 0, calibrate 0, reconstruct 0, describe 0, train 0, evaluate 0;" \
  "$T"/logs/sweep-final-"$final".out ||
  { cat "$T"/logs/sweep-final-"$final".out; fail "the final run computed nodes the array should have"; }
[[ -f $OUT/metrics.csv ]] || { logs; fail "$OUT/metrics.csv was not written"; }
cmp "$OUT/metrics.csv" "$REFERENCE" || fail "metrics.csv from Slurm differs from a single run's"
say "the final job's metrics.csv equals a single run's byte for byte ($(wc -l <"$OUT/metrics.csv") lines)"
echo "PASS"
