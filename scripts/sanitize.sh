#!/usr/bin/env bash
# Builds the test suites that do not link libtorch with AddressSanitizer and UndefinedBehavior-
# Sanitizer (-DZSM_SANITIZE=address,undefined) in build-sanitize/ and runs them with ctest.
# The torch-linked suites (nodes, pipeline, model, e2e) are not built: libtorch is not
# instrumented and its start-up alone would dominate the time. Suppressions: tests/sanitizers/.
# Extra args go to ctest (e.g. -R Stft).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD_DIR=${ZSM_SANITIZE_BUILD_DIR:-build-sanitize}
JOBS=${ZSM_JOBS:-$(nproc)}
# The test areas whose libraries do not link zsm_model (tests/CMakeLists.txt).
AREAS=(core media storage ingest_worker pose text synth render eval study)

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZSM_SANITIZE=address,undefined \
  -DZSM_BUILD_BENCHMARKS=OFF ${ZSM_CMAKE_ARGS:-} >/dev/null
targets=()
for a in "${AREAS[@]}"; do targets+=(--target "zsm_${a}_tests"); done
cmake --build "$BUILD_DIR" -j"$JOBS" "${targets[@]}"

SUPP=$ROOT/tests/sanitizers
# detect_leaks: LeakSanitizer on (the default on x86-64 Linux, said for clarity).
# handle_segv is NOT turned off here: tests/programs/fake_worker_main.cpp, which raises SIGSEGV on
#   purpose so the process-pool tests see a worker die of the signal, turns off ASan's SEGV
#   handler for itself alone (__asan_default_options); every other program keeps it.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$SUPP/lsan.supp:print_suppressions=0"
# halt_on_error: the build has -fno-sanitize-recover=all, so a UBSan report aborts the test.
export UBSAN_OPTIONS="suppressions=$SUPP/ubsan.supp:print_stacktrace=1:halt_on_error=1"

cd "$BUILD_DIR"
labels=$(IFS='|'; echo "^(${AREAS[*]})\$")
ctest --output-on-failure -j"${ZSM_TEST_JOBS:-2}" --timeout 1800 -L "$labels" "$@"
