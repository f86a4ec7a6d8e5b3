#!/usr/bin/env bash
# The suite's sanitizer stage (issue 21 §12), run by HOTRACK_CHECK=1 scripts/test.sh after the
# Release suite (off by default, so CI does not run it: docs/building.md gives the times):
#   asan: clang, AddressSanitizer + UndefinedBehaviorSanitizer (-O1 -g, errors fatal; the library
#         with libFuzzer's coverage too, so that the fuzz targets reuse its objects): every
#         reader's fuzz target (tests/fuzz, tests/forest/fuzz) for a short seeded run, and the
#         tests of what reads outside data or refuses bad input (TESTS_ASAN below);
#   tsan: gcc, ThreadSanitizer: the tests of the threaded parts (TESTS_TSAN: trackers in
#         parallel, the proposal worker, the forest's two-thread runner).
# Each builds the library once more, instrumented, and only the listed tests, so that the whole
# of scripts/test.sh stays well under 20 minutes on two cores (docs/testing.md has the times).
#   scripts/check.sh [asan|tsan]...    (default: both)      CHECK_DIR overrides build-check/
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
check_dir=${CHECK_DIR:-"$root/build-check"}
jobs=$(nproc)

# ctest names (module/test); the targets are module_test.
TESTS_ASAN=(
  core/status_test core/frame_test core/camera_test core/pose_test
  io/sequence_test io/groundtruth_test io/png_header_test
  model/hand_model_io_test model/object_model_io_test
  forest/forest_io_test forest/forest_classifier_test
  segmentation/depth_range_test segmentation/hand_region_test
  gmm/input_pipeline_test energy/energy_inputs_test
  tracker/tracker_robustness_test tracker/soak_test
)
TESTS_TSAN=(tracker/tracker_threads_test forest/forest_inference_test)
# forest_inference_test's cases that run the two-thread runner (the others repeat the
# Release suite's numerics, slowly, under ThreadSanitizer).
TSAN_FILTER_forest_inference_test='*OneAndTwoThreads*'

targets_of() { local t; for t in "$@"; do printf '%s ' "${t/\//_}"; done; }
regex_of() { local IFS='|'; printf '^(%s)$' "$*"; }

run_asan() {
  local dir="$check_dir/asan"
  cmake -S "$root" -B "$dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1 -g -fsanitize=fuzzer-no-link" \
    -DHOTRACK_SANITIZE=ON -DHOTRACK_FUZZ=ON -DHOTRACK_FUZZ_INSTRUMENTED_LIBRARY=ON \
    -DHOTRACK_PYTHON=OFF -DHOTRACK_BUILD_BENCHMARKS=OFF -DHOTRACK_BUILD_EXAMPLES=OFF \
    -DHOTRACK_ABI_DEBUG_INFO=OFF >/dev/null
  local fuzz
  fuzz=$(cmake --build "$dir" --target help | sed -n 's/^\.\.\. \([a-z_0-9]*_fuzz\)$/\1/p' | tr '\n' ' ')
  # shellcheck disable=SC2046
  cmake --build "$dir" -j"$jobs" --target $(targets_of "${TESTS_ASAN[@]}") $fuzz
  # The soak's short version: 150 frames, every kind of bad input at least once.
  HOTRACK_SOAK_FRAMES=150 ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$dir" --output-on-failure -j"$jobs" \
      -R "$(regex_of "${TESTS_ASAN[@]}")|^fuzz/|_fuzz_smoke$"
}

run_tsan() {
  local dir="$check_dir/tsan"
  cmake -S "$root" -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1 -g" \
    -DHOTRACK_SANITIZE_THREAD=ON -DHOTRACK_PYTHON=OFF -DHOTRACK_BUILD_BENCHMARKS=OFF \
    -DHOTRACK_BUILD_EXAMPLES=OFF -DHOTRACK_BUILD_TOOLS=OFF -DHOTRACK_ABI_DEBUG_INFO=OFF >/dev/null
  # shellcheck disable=SC2046
  cmake --build "$dir" -j"$jobs" --target $(targets_of "${TESTS_TSAN[@]}")
  local t name filter var
  for t in "${TESTS_TSAN[@]}"; do
    name=${t#*/}
    var="TSAN_FILTER_$name"
    filter=${!var:-*}
    echo "tsan: $t (--gtest_filter=$filter)"
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
      "$dir/tests/$(targets_of "$t" | tr -d ' ')" --gtest_brief=1 --gtest_filter="$filter"
  done
}

stages=("$@")
[ ${#stages[@]} -eq 0 ] && stages=(asan tsan)
for s in "${stages[@]}"; do
  case "$s" in
    asan) run_asan ;;
    tsan) run_tsan ;;
    *) echo "check.sh: unknown stage '$s' (asan, tsan)" >&2; exit 2 ;;
  esac
done
