#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy) over the project's own C++ sources, one process per core; fails on
# any finding. It configures BUILD_DIR (default build-tidy) without precompiled headers: clang
# cannot read GCC's, and clang-tidy only needs the compile commands, so nothing is built.
# Arguments: file name patterns (regular expressions) to check only those, e.g. 'solver/'; or
# --since-baseline: only the files changed since the commit in .ci/tidy-baseline, at which the
# whole tree was clean, and those including a changed header (deploy/tidy_scope.py; the whole
# tree when the baseline is not in this clone or the tidy settings or CMake files changed).
set -euo pipefail
cd "$(dirname "$0")/.."
scope=""
if [ "${1:-}" = "--since-baseline" ]; then
  baseline=$(grep -v '^#' .ci/tidy-baseline | head -n 1)
  scope=$(python3 deploy/tidy_scope.py "$baseline")
  if [ "$scope" = "ALL" ]; then
    echo "clang-tidy: the whole tree (baseline ${baseline:0:12} not usable for a partial run)"
    scope=""
  elif [ -z "$scope" ]; then
    echo "clang-tidy: no C++ source changed since the clean baseline ${baseline:0:12}"
    exit 0
  else
    echo "clang-tidy: $(wc -l <<<"$scope") files changed since the clean baseline ${baseline:0:12}"
  fi
  shift
fi
BUILD_DIR=${BUILD_DIR:-build-tidy}
cmake -S . -B "$BUILD_DIR" -DHANDEYE_PRECOMPILED_HEADERS=OFF >/dev/null
# The project's sources: what git tracks, not generated files (the embedded UI and OpenAPI) or
# the fuzz targets (clang-only flags).
mapfile -t candidates < <(git ls-files '*.cc' | grep -v '^tests/fuzz/' | grep -E "${1:-.}" |
  if [ -n "$scope" ]; then grep -xF -f <(echo "$scope"); else cat; fi)
# Only what this configuration compiles: the optional targets (the OpenCV benchmarks) are absent
# from the compile database where their library is, and clang-tidy cannot parse them there.
compiled=$(sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$BUILD_DIR/compile_commands.json")
files=()
for file in "${candidates[@]}"; do
  if grep -qxF "$PWD/$file" <<<"$compiled"; then
    files+=("$file")
  else
    echo "clang-tidy: skipping $file (not compiled in this configuration)"
  fi
done
start=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
printf '%s\n' "${files[@]}" |
  xargs -P "$(nproc)" -n 4 clang-tidy -p "$BUILD_DIR" --quiet \
    --extra-arg=-Wno-unknown-warning-option >"$log" 2>&1 || status=$?
# clang-tidy prints "N warnings generated" for suppressed ones in system headers: only findings.
grep -E 'warning:|error:' -A3 "$log" | grep -v 'warnings generated' || true
if [ "$status" -ne 0 ] || grep -qE '(warning|error):' "$log"; then
  echo "clang-tidy: findings in ${#files[@]} files ($(($(date +%s) - start)) s)" >&2
  exit 1
fi
echo "clang-tidy: ${#files[@]} files clean in $(($(date +%s) - start)) s"
