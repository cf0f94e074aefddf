#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build-fuzz/ and runs each for
# SECONDS (default 60), one after another, on one core each. Seeds: copies of ../shared/fixtures
# (never written to) and files the project's own writers make (zsm_fuzz_make_seeds); the grown
# corpora stay in build-fuzz/corpus/<target>/ between runs, crashes go to
# build-fuzz/findings/<target>/ and each target's log to build-fuzz/fuzz-<target>.log.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (clang and libFuzzer come with scripts/setup.sh)
# ZSM_FUZZ_FLAGS adds libFuzzer flags, e.g. '-fork=1 -ignore_crashes=1' to go on past a crash
# (HDF5 1.10.8 itself crashes on some damaged files: the pats_image target finds those too).
# Exits 1 when any target found something (a crash, a leak, a sanitizer report, a timeout or an
# allocation past the memory limit); the summary line of that target says FOUND.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
SECONDS_EACH=${1:-60}
shift || true
BUILD_DIR=${ZSM_FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${ZSM_JOBS:-$(nproc)}
FIXTURES=${ZSM_FIXTURES_DIR:-$ROOT/../shared/fixtures}
ALL=(openpose_json word_timings_json word_timings_csv intervals_csv pairs_csv npy checkpoint pats_image)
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

# allocator_may_return_null: a malloc of an absurd size returns NULL, as glibc's does, instead of
#   aborting: HDF5 asks for such sizes on damaged files and handles the NULL. Our code's `new`
#   throws std::bad_alloc then, which escapes the targets (they catch zsm::Error only): still a
#   finding, as is any malloc over -rss_limit_mb.
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export LSAN_OPTIONS="suppressions=$ROOT/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$ROOT/tests/sanitizers/ubsan.supp:print_stacktrace=1:halt_on_error=1"
status=0
printf '%-18s %6s %10s %8s %7s %6s  %s\n' target seconds execs exec/s corpus cov result
for t in "${TARGETS[@]}"; do
  corpus=$B/corpus/$t findings=$B/findings/$t log=$B/fuzz-$t.log
  mkdir -p "$corpus" "$findings"
  # -max_len: the seeds' size and then some (the largest HDF5 seed is ~25 KB). -rss_limit_mb also
  # caps a single allocation (libFuzzer's -malloc_limit_mb defaults to it): a parser that
  # allocates what a header claims before checking the file holds it is a finding.
  start=$(date +%s)
  before=$(find "$findings" -type f | wc -l)
  "$B/fuzz/zsm_fuzz_$t" -max_total_time="$SECONDS_EACH" -max_len=32768 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$findings/" ${ZSM_FUZZ_FLAGS:-} "$corpus" "$seeds/$t" >"$log" 2>&1 || true
  took=$(( $(date +%s) - start ))
  # A finding is a new file in findings/ (in -fork mode libFuzzer exits 0 after ignored crashes).
  found=$(( $(find "$findings" -type f | wc -l) - before ))
  result=clean
  if [ "$found" -gt 0 ]; then
    result="FOUND $found: $(ls -t "$findings" | head -1) (log: $log)"
    status=1
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  if [ -z "$execs" ]; then  # -fork mode: its last status line, "#N: cov: ... exec/s R ..."
    execs=$(grep -oE '^#[0-9]+:' "$log" | tail -1 | tr -d '#:')
    [ -n "$execs" ] && rate=$(( execs / (took > 0 ? took : 1) ))
  fi
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 | cut -d' ' -f2)
  printf '%-18s %6s %10s %8s %7s %6s  %s\n' "$t" "$took" "${execs:--}" "${rate:--}" \
    "$(find "$corpus" -type f | wc -l)" "${cov:--}" "$result"
done
exit $status
