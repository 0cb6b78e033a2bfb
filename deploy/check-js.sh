#!/usr/bin/env bash
# Fails when the dashboard's JavaScript (server/ui/*.js, tests/dashboard/*.mjs) differs from
# prettier's formatting (.prettierrc.json: 100 columns, as .clang-format) or has an eslint finding
# (eslint.config.js). Both tools come from the npm registry at the exact versions package-lock.json
# pins (npm ci into ./node_modules, skipped when this lock file is already installed there).
# Without node or npm it says so and exits 0; .ci/run installs them, so CI always checks.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  echo "check-js: skipped: no npm (node and npm are needed; .ci/run installs them)"
  exit 0
fi
stamp=node_modules/.handeye-installed-lock
if ! cmp -s package-lock.json "$stamp" 2>/dev/null; then
  npm ci --no-audit --no-fund --loglevel=error
  cp package-lock.json "$stamp"
fi
mapfile -t files < <(git ls-files 'server/ui/*.js' 'tests/dashboard/*.mjs')
status=0
node_modules/.bin/prettier --check "${files[@]}" || status=1
node_modules/.bin/eslint --max-warnings=0 "${files[@]}" || status=1
if [ "$status" -ne 0 ]; then
  echo "check-js: findings above (npm run format fixes the formatting; eslint findings need fixing by hand)" >&2
  exit 1
fi
echo "check-js: ${#files[@]} files clean (prettier, eslint)"
