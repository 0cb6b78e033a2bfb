#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UndefinedBehaviorSanitizer) and runs
# each for FUZZ_SECONDS (default 60) from its corpus in tests/fuzz/corpus. A crash fails the run
# and leaves the reproducer (crash-*) in the build folder. A BUILD_DIR already configured with
# HANDEYE_FUZZ=ON (CI's sanitized test build) is reused as it is: only the three targets are built.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${BUILD_DIR:-build-fuzz}
SECONDS_PER_TARGET=${FUZZ_SECONDS:-60}
if ! grep -qx 'HANDEYE_FUZZ:BOOL=ON' "$BUILD_DIR/CMakeCache.txt" 2>/dev/null; then
  CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHANDEYE_FUZZ=ON -DHANDEYE_SANITIZE=address,undefined -DHANDEYE_WERROR=ON \
    -DHANDEYE_BUILD_TESTS=OFF -DHANDEYE_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$BUILD_DIR" -j"$(nproc)" --target dataset_fuzzer pose_fuzzer router_fuzzer
for target in dataset pose router; do
  corpus=$(mktemp -d)  # new inputs go here; the committed seeds stay as they are
  echo "== fuzzing ${target}_fuzzer for ${SECONDS_PER_TARGET} s"
  log="$(cd "$BUILD_DIR" && pwd)/${target}_fuzzer.log"  # the whole output, for the failure's stack and reason
  (cd "$BUILD_DIR" && ASAN_OPTIONS=detect_leaks=0 "./tests/fuzz/${target}_fuzzer" \
    -max_total_time="$SECONDS_PER_TARGET" -max_len=8192 -timeout=10 -print_final_stats=1 \
    "$corpus" "$OLDPWD/tests/fuzz/corpus/$target" >"$log" 2>&1 || true)
  grep -aE "^(INFO: Seed|#[0-9]+ +DONE|Done|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)" "$log" || true
  failures=$(compgen -G "$BUILD_DIR/crash-*"; compgen -G "$BUILD_DIR/timeout-*"; compgen -G "$BUILD_DIR/oom-*") || true
  if [ -n "$failures" ]; then
    echo "fuzzing found a failure: $failures; the end of $log:"
    grep -av "^#[0-9]" "$log" | tail -n 120
    exit 1
  fi
  rm -rf "$corpus"
done
echo "fuzzing: 3 targets, ${SECONDS_PER_TARGET} s each, no crash"
