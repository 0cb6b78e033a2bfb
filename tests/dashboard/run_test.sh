#!/usr/bin/env bash
# CTest wrapper of the dashboard's browser test: tests/dashboard/run_test.sh BUILD_DIR
# Exits 77 (CTest: skipped) and says why when Debian's chromium or node is missing, or when the
# test's npm dependency (playwright-core, pinned by package-lock.json) cannot be installed.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build_dir="$(cd "${1:?usage: run_test.sh BUILD_DIR}" && pwd)" || exit 1

skip() { echo "SKIPPED: $*"; exit 77; }
[ -x /usr/bin/chromium ] || skip "chromium not found (/usr/bin/chromium; apt-get install chromium)"
command -v node >/dev/null 2>&1 || skip "node not found"
command -v npm >/dev/null 2>&1 || skip "npm not found"
[ -x "$build_dir/server/handeyed" ] || { echo "FAIL: $build_dir/server/handeyed not built"; exit 1; }

cd "$here" || exit 1
# npm ci (the locked playwright-core into ./node_modules), unless this very lock file was already
# installed here: it needs the registry and takes seconds.
stamp=node_modules/.handeye-installed-lock
if ! cmp -s package-lock.json "$stamp" 2>/dev/null; then
  npm ci --no-audit --no-fund --loglevel=error || skip "npm ci could not install playwright-core"
  cp package-lock.json "$stamp"
fi
exec node dashboard_test.mjs "$build_dir"
