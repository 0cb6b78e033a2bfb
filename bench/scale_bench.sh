#!/usr/bin/env bash
# `handeye solve` at scale (issue 18): wall and CPU time and peak RSS (/usr/bin/time -v) of the refined
# solve and of the closed form (--no-refine) on simulated realistic-cell datasets
# (bench/scale_dataset) of 300 and 3,000 stops, both configurations, and the ratio
# time(3,000) / time(300) of the CPU time (user + system: on a shared, loaded machine the wall
# time mostly measures the other processes). Needs build/tools/handeye and build/bench/scale_dataset
# (Release).
#
#   bench/scale_bench.sh                  # 300 and 3000 stops
#   STOPS="300 1000 3000" bench/scale_bench.sh
#
# Environment: BUILD_DIR (default build/), STOPS, BENCH_TMP (where the datasets go; default:
# mktemp -d, removed at the end), METHOD (idq), NICE (prefix, e.g. "nice -n 19").
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
STOPS=${STOPS:-300 3000}
METHOD=${METHOD:-idq}
NICE=${NICE:-}
HANDEYE="$BUILD_DIR/tools/handeye"
GENERATE="$BUILD_DIR/bench/scale_dataset"
for binary in "$HANDEYE" "$GENERATE"; do
  [[ -x $binary ]] || { echo "missing $binary: build the handeye and scale_dataset targets" >&2; exit 2; }
done
if [[ -n ${BENCH_TMP:-} ]]; then TMP=$BENCH_TMP; mkdir -p "$TMP"; else TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT; fi

# One solve: "wall_seconds cpu_seconds max_rss_mb motion_count".
measure() {
  local file=$1; shift
  local log="$TMP/time.log" out="$TMP/out.json"
  $NICE /usr/bin/time -v "$HANDEYE" solve "$file" --method "$METHOD" --compact "$@" > "$out" 2> "$log"
  local wall cpu rss motions
  cpu=$(awk -F': ' '/User time|System time/ {s += $2} END {print s}' "$log")
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, p, ":"); s = 0; for (k = 1; k <= n; ++k) s = s * 60 + p[k]; print s}' "$log")
  rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$log")
  motions=$(grep -o '"motion_count":[0-9]*' "$out" | head -1 | cut -d: -f2)
  echo "$wall $cpu $rss $motions"
}

printf '%-12s %6s %-12s %8s %8s %8s %8s\n' configuration stops solve wall_s cpu_s peak_MB motions
declare -A SECONDS_OF
for configuration in eye_in_hand eye_to_hand; do
  for stops in $STOPS; do
    file="$TMP/${configuration}_${stops}.json"
    "$GENERATE" "$stops" "$configuration" 7 > "$file"
    # consecutive: the closed form on the N - 1 consecutive motions, the cheapest O(N) pairing (and
    # what the CLI did beyond 320 stops before issue 18), as a baseline in the same run.
    for mode in refined closed_form consecutive; do
      flags=()
      [[ $mode == closed_form ]] && flags=(--no-refine)
      [[ $mode == consecutive ]] && flags=(--no-refine --pairing consecutive)
      read -r wall cpu rss motions < <(measure "$file" "${flags[@]}")
      SECONDS_OF[$configuration,$stops,$mode]=$cpu
      printf '%-12s %6s %-12s %8.2f %8.2f %8s %8s\n' "$configuration" "$stops" "$mode" "$wall" "$cpu" "$rss" "$motions"
    done
  done
done
first=${STOPS%% *}
last=${STOPS##* }
if [[ $first != "$last" ]]; then
  for configuration in eye_in_hand eye_to_hand; do
    for mode in refined closed_form; do
      awk -v a="${SECONDS_OF[$configuration,$last,$mode]}" -v b="${SECONDS_OF[$configuration,$first,$mode]}" \
        -v c="$configuration" -v m="$mode" -v l="$last" -v f="$first" \
        'BEGIN {printf "%s %s: cpu time(%s) / cpu time(%s) = %.1f\n", c, m, l, f, a / b}'
    done
  done
fi
