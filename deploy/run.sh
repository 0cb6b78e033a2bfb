#!/usr/bin/env bash
# One command from a fresh Debian 12 machine: install what is missing, build, and run handeye.
# Until the daemon lands, this solves the bundled example data set (real data, ETH ASL robot arm
# with an Intel SR300 on the flange) and prints the calibration document. Arguments after the
# script replace the example: ./deploy/run.sh solve my_dataset.json --method cdq
set -euo pipefail
cd "$(dirname "$0")/.."
./deploy/install-deps.sh
./deploy/build.sh
if [ $# -eq 0 ]; then
  set -- solve examples/ethz_sr300_eye_in_hand.json
fi
exec "${BUILD_DIR:-build}/tools/handeye" "$@"
