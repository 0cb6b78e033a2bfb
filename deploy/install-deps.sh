#!/usr/bin/env bash
# Installs the Debian 12 packages handeye needs to build, test and run.
# Idempotent: installs only what is missing. Runs as root, or through sudo.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev
  libcpp-httplib-dev libssl-dev
  nlohmann-json3-dev
  libsqlite3-dev libsqlitecpp-dev
  libpqxx-dev postgresql zlib1g-dev
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libceres-dev
  coinor-libclp-dev
  libcli11-dev
  curl jq
  python3 python3-yaml
)
# Extra packages (e.g. EXTRA_PACKAGES="chromium wrk") for CI or benchmarks.
read -r -a EXTRA <<<"${EXTRA_PACKAGES:-}"
PACKAGES+=("${EXTRA[@]}")

missing=()
for pkg in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
