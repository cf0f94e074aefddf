#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build-fuzz/ and runs each for
# SECONDS (default 60) on one core. Seeds: copies of ../shared/fixtures (never written to) and
# files the project's own writers make (zsm_fuzz_make_seeds); the grown corpora stay in
# build-fuzz/corpus/<target>/ between runs, crashes go to build-fuzz/findings/<target>/.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (run scripts/setup-fuzz.sh once first)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
SECONDS_EACH=${1:-60}
shift || true
BUILD_DIR=${ZSM_FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${ZSM_JOBS:-$(nproc)}
FIXTURES=${ZSM_FIXTURES_DIR:-$ROOT/../shared/fixtures}
ALL=(openpose_json word_timings_json word_timings_csv intervals_csv npy checkpoint pats_image)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")

cmake -S . -B "$BUILD_DIR" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZSM_FUZZ=ON -DZSM_SANITIZE=address,undefined \
  -DZSM_BUILD_TESTS=OFF -DZSM_BUILD_BENCHMARKS=OFF ${ZSM_CMAKE_ARGS:-} >/dev/null
build=(--target zsm_fuzz_make_seeds)
for t in "${TARGETS[@]}"; do build+=(--target "zsm_fuzz_$t"); done
cmake --build "$BUILD_DIR" -j"$JOBS" "${build[@]}"

B=$ROOT/$BUILD_DIR
seeds=$B/seeds
rm -rf "$seeds" && mkdir -p "$seeds"
"$B/fuzz/zsm_fuzz_make_seeds" "$seeds"
mkdir -p "$seeds/openpose_json" "$seeds/word_timings_json"
cp "$FIXTURES"/openpose/*_keypoints.json "$seeds/openpose_json/" 2>/dev/null || echo "fuzz: no OpenPose fixtures in $FIXTURES"
cp "$FIXTURES"/audio/*.json "$seeds/word_timings_json/" 2>/dev/null || echo "fuzz: no pocketsphinx fixtures in $FIXTURES"

export ASAN_OPTIONS="detect_leaks=1"
export LSAN_OPTIONS="suppressions=$ROOT/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$ROOT/tests/sanitizers/ubsan.supp:print_stacktrace=1:halt_on_error=1"
status=0
for t in "${TARGETS[@]}"; do
  corpus=$B/corpus/$t findings=$B/findings/$t
  mkdir -p "$corpus" "$findings"
  echo "== $t: ${SECONDS_EACH}s"
  # -max_len: the seeds' size and then some (the HDF5 seed is ~10 KB).
  if ! "$B/fuzz/zsm_fuzz_$t" -max_total_time="$SECONDS_EACH" -max_len=32768 -timeout=10 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" "$seeds/$t" >"$B/fuzz-$t.log" 2>&1; then
    echo "fuzz: $t FOUND a problem: $(ls "$findings" | head -3) (log: $B/fuzz-$t.log)"
    status=1
  fi
  grep -E "^stat::number_of_executed_units|^stat::average_exec_per_sec|^#[0-9]+ *DONE" "$B/fuzz-$t.log" | tr '\n' ' '
  echo
done
exit $status
