#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install what is missing, build, and start the daemon
# on 127.0.0.1:8080 with its SQLite database in ./data/handeye.db (Ctrl-C stops it cleanly).
# Extra arguments go to handeyed (./deploy/run.sh --listen 0.0.0.0:8080 --config cell.json);
# `./deploy/run.sh handeye ARGS...` runs the command-line tool instead
# (./deploy/run.sh handeye solve examples/ethz_sr300_eye_in_hand.json).
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
./deploy/build.sh
BUILD_DIR=${BUILD_DIR:-build}
if [ "${1:-}" = "handeye" ]; then
  shift
  exec "$BUILD_DIR/tools/handeye" "$@"
fi
mkdir -p data
exec "$BUILD_DIR/server/handeyed" --listen "${HANDEYE_LISTEN:-127.0.0.1:8080}" \
  --db "${HANDEYE_DB:-./data/handeye.db}" "$@"
