#!/usr/bin/env bash
# Configures and builds handeye. BUILD_DIR (default build), BUILD_TYPE (default Release),
# HANDEYE_SANITIZE (e.g. address,undefined), WERROR (ON/OFF, default ON) and BUILD_BENCH (ON/OFF,
# default ON: the benchmarks in bench/) select the variant; HANDEYE_FUZZ=ON (clang) adds the
# libFuzzer targets and their coverage instrumentation; BUILD_TARGETS (e.g. concurrency_tests)
# builds only those targets.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
  -DHANDEYE_WERROR="${WERROR:-ON}" -DHANDEYE_SANITIZE="${HANDEYE_SANITIZE:-}" \
  -DHANDEYE_BUILD_BENCH="${BUILD_BENCH:-ON}" -DHANDEYE_FUZZ="${HANDEYE_FUZZ:-OFF}" >/dev/null
# shellcheck disable=SC2086  # BUILD_TARGETS is a list
cmake --build "$BUILD_DIR" -j"$(nproc)" ${BUILD_TARGETS:+--target $BUILD_TARGETS}
