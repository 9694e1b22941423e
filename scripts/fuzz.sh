#!/usr/bin/env bash
# libFuzzer targets (tests/fuzz/*_fuzz.cpp) built with Debian's clang and
# -fsanitize=fuzzer,address,undefined in their own folder (no CMake: the few sources each target
# needs are compiled directly), then each run SECONDS seconds on a copy of its seed corpus
# tests/fuzz/corpus/<target>/. Crash inputs land in <build>/crashes/<target>/.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     (default 60 s, every target)
#   env: FUZZ_BUILD (default build-fuzzers), CLANGXX (default clang++-14 or clang++), FUZZ_JOBS
#
# Needs the Debian packages clang-14 and libclang-rt-14-dev (scripts/install_deps.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
shift || true
build="${FUZZ_BUILD:-$root/build-fuzzers}"
cxx="${CLANGXX:-$(command -v clang++-14 || command -v clang++ || true)}"
if [[ -z "$cxx" ]]; then
  echo "fuzz.sh: clang++ not found (apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 1
fi

# Sources each target needs besides its own file.
declare -A sources=(
  [oni_container]="src/io/oni_container.cpp"
  [decode_16z]="src/io/oni_container.cpp"
  [pcd_header]="src/io/pcd.cpp src/core/atomic_file.cpp"
  [config]="src/core/config.cpp"
  [calibration]="src/io/calibration_file.cpp src/core/atomic_file.cpp src/core/rigid3.cpp src/core/camera.cpp"
)
declare -A libs=(
  [oni_container]=""
  [decode_16z]=""
  [pcd_header]="-lpcl_io -lpcl_common"
  [config]=""
  [calibration]="$(pkg-config --libs opencv4)"
)
targets=("$@")
[[ ${#targets[@]} -eq 0 ]] && targets=(oni_container decode_16z pcd_header config calibration)

sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cxxflags="-std=c++17 -O1 -g $sanitize -I$root/src -I$root/tests/fuzz -I/usr/include/eigen3 \
  -I/usr/include/pcl-1.13 $(pkg-config --cflags opencv4) -Wno-deprecated-declarations"
mkdir -p "$build/obj"

declare -A compiled=()
compile() {  # compile SOURCE OBJECT EXTRA_FLAGS (skipped when the object is newer than every input)
  local src="$1" obj="$2" extra="$3"
  [[ -n "${compiled[$obj]+x}" ]] && return 0
  compiled[$obj]=1
  if [[ ! "$obj" -nt "$root/$src" ]] || [[ -n "$(find "$root/src" "$root/tests/fuzz" -name '*.h' -newer "$obj" -print -quit)" ]]; then
    echo "fuzz.sh: compiling $src" >&2
    # shellcheck disable=SC2086
    "$cxx" $cxxflags $extra -c "$root/$src" -o "$obj"
  fi
}

for target in "${targets[@]}"; do
  [[ -n "${sources[$target]+x}" ]] || { echo "fuzz.sh: unknown target $target" >&2; exit 2; }
  objects=()
  for src in ${sources[$target]}; do
    obj="$build/obj/$(echo "$src" | tr '/' '_').o"
    compile "$src" "$obj" "-fsanitize=fuzzer-no-link"
    objects+=("$obj")
  done
  main_obj="$build/obj/${target}_fuzz.o"
  compile "tests/fuzz/${target}_fuzz.cpp" "$main_obj" "-fsanitize=fuzzer-no-link"
  # shellcheck disable=SC2086
  "$cxx" $sanitize -fsanitize=fuzzer "$main_obj" "${objects[@]}" ${libs[$target]} \
    -o "$build/${target}_fuzz"
done

status=0
printf '%-15s %12s %8s %s\n' target executions crashes corpus >&2
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  crashes="$build/crashes/$target"
  mkdir -p "$corpus" "$crashes"
  cp -n "$root/tests/fuzz/corpus/$target/"* "$corpus/" 2>/dev/null || true
  log="$build/$target.log"
  # -fork keeps going after a crash (each crash saved); ASan's leak check off: OpenCV/PCL statics.
  set +e
  ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/${target}_fuzz" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$crashes/" -print_final_stats=1 "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{s+=$2} END {print s+0}')
  [[ "$execs" == 0 ]] && execs=$(grep -oE '#[0-9]+' "$log" | tail -1 | tr -d '#')
  found=$(find "$crashes" -type f \( -name 'crash-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'leak-*' \) | wc -l)
  printf '%-15s %12s %8s %s\n' "$target" "${execs:-0}" "$found" "$(ls "$corpus" | wc -l) inputs" >&2
  if [[ $rc -ne 0 || $found -ne 0 ]]; then
    status=1
    echo "fuzz.sh: $target: exit $rc; log $log; inputs in $crashes" >&2
  fi
done
exit $status
