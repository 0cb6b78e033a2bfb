#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install what is missing, build (warnings are errors)
# and run the whole test suite with CTest (arguments go to ctest). HANDEYE_SANITIZE=address,undefined
# runs it under the sanitizers in a build folder of its own, without the benchmarks (nothing runs
# them there) and with the `slow` tests in their shortened form; the concurrency tests under
# ThreadSanitizer: HANDEYE_SANITIZE=thread BUILD_DIR=build-tsan BUILD_TARGETS=concurrency_tests
# ./deploy/test.sh -L concurrency. `./deploy/test.sh -LE slow` leaves the slow tests out.
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
if [ -n "${HANDEYE_SANITIZE:-}" ]; then
  # Clang where it is installed (CI installs it): it compiles the sanitized tree in about 60 % of
  # GCC's time and is the compiler of the fuzzers, so the warnings of both compilers are errors.
  if [ -z "${CXX:-}" ] && command -v clang++ >/dev/null 2>&1; then export CXX=clang++; fi
  export BUILD_DIR=${BUILD_DIR:-build-sanitize} BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo}
  export BUILD_BENCH=${BUILD_BENCH:-OFF}
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/lsan.supp}  # libpqxx's own leak
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
fi
./deploy/build.sh
ctest --test-dir "${BUILD_DIR:-build}" --output-on-failure -j"$(nproc)" "$@"
# The figures the reliability tests print (rounds, pairs, latency percentiles), from CTest's log.
grep -h '^figure: ' "${BUILD_DIR:-build}/Testing/Temporary/LastTest.log" 2>/dev/null | awk '!seen[$0]++' || true
