#!/usr/bin/env bash
# The README's tour runs as written: every shell block of README.md that follows a line
# `<!-- readme-tour -->` is run, line by line, from a temporary folder laid out as a fresh clone
# after the two set-up commands (configs/, data/, models/, scripts/ of this repository, build/ the
# build folder given, an empty cache/). On tiny data: a `simulate` is given
# configs/datasets/tiny.ini (the tests' dataset) in place of its dataset config, and
# `dataset.generated_assets=true` when the binary has no Sweet Home 3D asset cache. The commands too
# slow for a test run in a dry-run form or are listed as skipped, with the reason:
#   make reproduce                   skipped (the whole pipeline); `scripts/reproduce.sh --dry-run`
#                                    runs instead and must print the step graph
#   make -f GRAPH ... STEP           run as `make -n` (prints the steps it would run)
#   cylhon sweep (without --plan)    skipped (simulates and trains at every point); --plan runs
#   scripts/slurm/submit_*.sh        run with --dry-run (prints the sbatch commands)
#   squeue, sbatch, scancel          skipped (need a Slurm cluster)
# A command fails the run when it exits non-zero, or when it names `--out PATH` or `--preview DIR`
# and leaves no such file or folder. Also checked: the README states `make test` as the test
# command, the one .ci/run calls.
#
#   scripts/readme_commands.sh [BUILD_DIR]    (default: build; the ctest ReadmeCommands.Tour, label
#                                              readme, passes its build folder)
#   env: README_COMMANDS_KEEP=1 keeps the temporary folder (its path is printed)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:-$repo/build}" 2>/dev/null && pwd)" ||
  { echo "readme_commands: no build folder ${1:-$repo/build}" >&2; exit 1; }
[[ -x $build/cylhon ]] || { echo "readme_commands: $build/cylhon is not built (make)" >&2; exit 1; }
readme=$repo/README.md

# ---- the README's test command is .ci/run's ----
status=0
if ! grep -q '^make test$' "$repo/.ci/run"; then
  echo "FAIL  .ci/run does not call \`make test\`"; status=1
elif ! grep -q 'The test command is `make test`' "$readme"; then
  echo "FAIL  README.md does not state \`make test\` as the test command"; status=1
else
  echo "ok    the test command: README.md and .ci/run both say \`make test\`"
fi

# ---- the tour's commands: the lines of every fenced block after <!-- readme-tour --> ----
mapfile -t commands < <(awk '
  /^<!-- readme-tour -->$/ { armed = 1; next }
  armed && /^```/ { if (inside) { inside = 0; armed = 0 } else { inside = 1 }; next }
  inside && NF && $1 !~ /^#/ { print }' "$readme")
if ((${#commands[@]} == 0)); then
  echo "FAIL  README.md has no <!-- readme-tour --> block"; exit 1
fi

# ---- a fresh clone after the set-up commands, in a temporary folder ----
work=$(mktemp -d "${TMPDIR:-/tmp}/readme_commands.XXXXXX")
if [[ ${README_COMMANDS_KEEP:-0} == 1 ]]; then
  echo "readme_commands: keeping $work"
else
  trap 'rm -rf "$work"' EXIT
fi
for folder in configs data models scripts; do ln -s "$repo/$folder" "$work/$folder"; done
ln -s "$build" "$work/build"
mkdir -p "$work/cache"  # scripts/fetch_assets.sh of the set-up makes it (cache/assets)

# The asset cache the binary reads ($CYLHON_ASSET_CACHE, else <its source folder>/cache/assets).
source_dir=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
assets=${CYLHON_ASSET_CACHE:-${source_dir:-$repo}/cache/assets}
tiny_set=()
if [[ ! -f $assets/.fetch_assets.done ]]; then
  tiny_set=(--set dataset.generated_assets=true)
  echo "note  no asset cache at $assets: simulate uses generated stand-in meshes"
fi

ran=0 dry=0 skipped=0 failed=0
log=$work/command.log
# run LABEL COMMAND: runs COMMAND (a shell line) in the temporary folder and checks its outputs
# (none for --plan, which writes nothing).
run() {
  local label=$1 command=$2 started=$SECONDS path missing="" outputs=""
  if (cd "$work" && bash -o pipefail -c "$command") >"$log" 2>&1; then
    [[ " $command " == *" --plan "* ]] ||
      outputs=$(grep -oE -- '--(out|preview) [^ ]+' <<<"$command" | cut -d' ' -f2 || true)
    for path in $outputs; do
      [[ -e $work/$path ]] || missing+=" $path"
    done
    if [[ -z $missing ]]; then
      printf '%-5s %s (%d s)\n' "$label" "$command" $((SECONDS - started))
      return 0
    fi
    echo "FAIL  $command: exit 0 but no$missing"
  else
    echo "FAIL  $command (exit status $?); its last lines:"
  fi
  tail -n 15 "$log" | sed 's/^/      | /'
  failed=$((failed + 1))
  return 1
}

for command in "${commands[@]}"; do
  case "$command" in
    "make reproduce"*)
      echo "skip  $command: the whole pipeline (about 45 min on 2 cores, docs/speed.md)"
      skipped=$((skipped + 1))
      if run dry "scripts/reproduce.sh --dry-run > cache/reproduce-dry-run.mk"; then
        grep -q '^all: readme$' "$work/cache/reproduce-dry-run.mk" ||
          { echo "FAIL  scripts/reproduce.sh --dry-run printed no step graph"; failed=$((failed + 1)); }
      fi
      ;;
    "make -f "*)
      # make's own dry run: the steps it would run, each a scripts/reproduce.sh --step line
      if run dry "${command/make -f /make -n -f }"; then
        if grep -q -- '--step ' "$log"; then
          dry=$((dry + 1))
          sed 's/^/      | /' "$log" | cut -c1-160
        else
          echo "FAIL  ${command/make -f /make -n -f } named no step"; failed=$((failed + 1))
        fi
      fi
      ;;
    "build/cylhon sweep "*)
      if [[ " $command " == *" --plan "* ]]; then
        run ok "$command" && ran=$((ran + 1))
      else
        echo "skip  $command: simulates, trains and evaluates every point (minutes; --plan ran)"
        skipped=$((skipped + 1))
      fi
      ;;
    "scripts/slurm/submit_"*)
      if [[ " $command " == *" -- "* ]]; then dry_command="${command/ -- / --dry-run -- }"
      else dry_command="$command --dry-run"; fi
      run dry "$dry_command" && dry=$((dry + 1))
      ;;
    "squeue"* | "sbatch"* | "scancel"*)
      echo "skip  $command: needs a Slurm cluster"
      skipped=$((skipped + 1))
      ;;
    "build/cylhon simulate "*)
      tiny=$(sed -E 's#--config configs/datasets/[A-Za-z0-9_]+\.ini#--config configs/datasets/tiny.ini#' \
        <<<"$command")
      [[ ${#tiny_set[@]} -eq 0 ]] || tiny+=" ${tiny_set[*]}"
      run tiny "$tiny" && ran=$((ran + 1))
      ;;
    *)
      run ok "$command" && ran=$((ran + 1))
      ;;
  esac
done

echo "readme_commands: ${#commands[@]} tour commands: $ran run, $dry in a dry-run form," \
  "$skipped skipped, $failed failed"
((failed == 0 && status == 0))
