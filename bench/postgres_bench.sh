#!/usr/bin/env bash
# Durable writes through handeyed on PostgreSQL beside SQLite, in the same run (issue 17): single-pair
# POSTs and 100-pair batches per second, with wrk -t2 -c16 on loopback. Starts a PostgreSQL server of
# its own in a temporary directory (default settings: fsync on, synchronous_commit on; as `nobody`
# when run as root, since PostgreSQL refuses root), one handeyed on a SQLite file and one on that
# PostgreSQL database, both --durability full (every 201 is on disk), auto_solve off; prints a table
# and stops what it started. Needs build/server/handeyed (Release), wrk and PostgreSQL's binaries.
#
# Two spreads of the writers: all 16 connections into one session (writes to one session are
# serialised, on PostgreSQL by its row lock held to the durable commit; SQLite's group commit shares
# one fsync among them), and spread over SESSIONS (16) sessions, one per robot as in a cell.
#
#   bench/postgres_bench.sh                 # 10 s per measurement
#   DURATION=5s bench/postgres_bench.sh
#
# Environment: BUILD_DIR (default build/), DURATION (10s), CONNECTIONS (16), WRK_THREADS (2),
# HTTP_THREADS (16), SESSIONS (16), PG_BINDIR (default: the newest /usr/lib/postgresql/*/bin), BENCH_TMP.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BENCH_DIR="$ROOT/bench"
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
DURATION=${DURATION:-10s}
CONNECTIONS=${CONNECTIONS:-16}
WRK_THREADS=${WRK_THREADS:-2}
HTTP_THREADS=${HTTP_THREADS:-16}
SESSIONS=${SESSIONS:-16}
EXAMPLE="$ROOT/examples/ethz_sr300_eye_in_hand.json"
HANDEYED="$BUILD_DIR/server/handeyed"

log() { echo "== $*" >&2; }
die() { echo "postgres_bench: $*" >&2; exit 1; }
[ -x "$HANDEYED" ] || die "missing $HANDEYED: build the handeyed target (Release)"
command -v wrk >/dev/null || die "wrk is missing (apt-get install wrk)"
command -v python3 >/dev/null || die "python3 is needed (request bodies, the report)"
PG_BINDIR=${PG_BINDIR:-$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)}
[ -x "$PG_BINDIR/initdb" ] || die "no PostgreSQL binaries (set PG_BINDIR; Debian: apt-get install postgresql)"

TMP=${BENCH_TMP:-$(mktemp -d /tmp/handeye-pg-bench.XXXXXX)}
mkdir -p "$TMP"
AS_OWNER=()
if [ "$(id -u)" = 0 ]; then
  chown nobody:nogroup "$TMP"
  AS_OWNER=(setpriv --reuid=nobody --regid=nogroup --clear-groups)
fi
PIDS=""
PG_STARTED=0
cleanup() {
  for pid in $PIDS; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in $PIDS; do wait "$pid" 2>/dev/null || true; done
  [ "$PG_STARTED" = 1 ] && "${AS_OWNER[@]}" "$PG_BINDIR/pg_ctl" -D "$TMP/pgdata" -m fast -w stop >/dev/null 2>&1
  [ -n "${BENCH_TMP:-}" ] || rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
wait_for() {  # URL
  for _ in $(seq 200); do
    curl -sf -o /dev/null "$1" && return 0
    sleep 0.05
  done
  die "nothing answers at $1"
}

# --- PostgreSQL, durable (its defaults) -------------------------------------------------------------
PG_PORT=$(free_port)
log "PostgreSQL ($PG_BINDIR) in $TMP/pgdata on 127.0.0.1:$PG_PORT"
"${AS_OWNER[@]}" "$PG_BINDIR/initdb" -D "$TMP/pgdata" -U handeye --auth=trust -E UTF8 --no-locale \
  >"$TMP/initdb.log" 2>&1 || die "initdb failed: $(tail -3 "$TMP/initdb.log")"
"${AS_OWNER[@]}" "$PG_BINDIR/pg_ctl" -D "$TMP/pgdata" -l "$TMP/postgres.log" -w \
  -o "-p $PG_PORT -k $TMP -c listen_addresses=127.0.0.1" start >/dev/null || die "pg_ctl start failed"
PG_STARTED=1
"$PG_BINDIR/createdb" -h 127.0.0.1 -p "$PG_PORT" -U handeye bench
PG_URI="postgresql://handeye@127.0.0.1:$PG_PORT/bench"

# --- the two daemons --------------------------------------------------------------------------------
declare -A URL
for engine in sqlite postgres; do
  port=$(free_port)
  db="$TMP/bench.db"
  [ "$engine" = postgres ] && db=$PG_URI
  "$HANDEYED" --listen "127.0.0.1:$port" --db "$db" --log-level warn --threads "$HTTP_THREADS" \
    --durability full --max-pairs-per-session 100000000 2>"$TMP/handeyed-$engine.log" &
  PIDS="$PIDS $!"
  URL[$engine]="http://127.0.0.1:$port"
  wait_for "${URL[$engine]}/healthz"
done

python3 - "$EXAMPLE" "$TMP" <<'PY'
import json, sys
data = json.load(open(sys.argv[1]))
pairs = [{"robot": p["robot"], "camera": p["camera"]} for p in data["pairs"]]  # no client ids
dump = lambda v: json.dumps(v, separators=(",", ":"))
with open(sys.argv[2] + "/single.bodies", "w") as f:
    for p in pairs:
        f.write(dump(p) + "\n")
with open(sys.argv[2] + "/batch100.bodies", "w") as f:
    for start in range(0, len(pairs), 7):
        f.write(dump({"pairs": [pairs[(start + k) % len(pairs)] for k in range(100)]}) + "\n")
PY

create_session() {  # BASE_URL NAME -> session id
  curl -sf -X POST -H 'Content-Type: application/json' \
    -d "{\"name\": \"$2\", \"configuration\": \"eye_in_hand\", \"auto_solve\": {\"enabled\": false}}" \
    "$1/v1/sessions" | python3 -c 'import json, sys; print(json.load(sys.stdin)["id"])'
}
RESULTS="$TMP/results"
: >"$RESULTS"
for measurement in post1 post100; do
  for spread in 1 "$SESSIONS"; do
    for engine in sqlite postgres; do
      base=${URL[$engine]}
      ids=()
      for _ in $(seq "$spread"); do ids+=("$(create_session "$base" "$measurement")"); done
      bodies="$TMP/single.bodies" pairs=1
      [ "$measurement" = post100 ] && bodies="$TMP/batch100.bodies" pairs=100
      log "$measurement into $spread session(s) / $engine: wrk -t$WRK_THREADS -c$CONNECTIONS -d$DURATION"
      out=$(BENCH_DIR="$BENCH_DIR" BENCH_BODIES="$bodies" BENCH_SESSIONS=$(IFS=,; echo "${ids[*]}") \
              wrk -t"$WRK_THREADS" -c"$CONNECTIONS" -d"$DURATION" --timeout 10s \
              -s "$BENCH_DIR/wrk_post_sessions.lua" "$base")
      line=$(grep '^WRK_RESULT' <<<"$out") || die "no result from wrk: $out"
      stored=0
      for id in "${ids[@]}"; do
        n=$(curl -sf "$base/v1/sessions/$id" | python3 -c 'import json, sys; print(json.load(sys.stdin)["pose_count"])')
        stored=$((stored + n))
      done
      echo "$measurement $spread $engine $pairs $stored ${line#WRK_RESULT }" >>"$RESULTS"
    done
  done
done

python3 - "$RESULTS" "$CONNECTIONS" "$DURATION" <<'PY'
import sys
path, conns, duration = sys.argv[1:]
print(f"\ndurable writes through handeyed, wrk -c{conns} -d{duration}, loopback (requests/s, pairs/s, latency ms)")
print(f"{'measurement':<12} {'sessions':>8} {'engine':<9} {'req/s':>8} {'pairs/s':>9} {'p50':>7} {'p99':>7} {'errors':>7} {'stored':>8}")
for line in open(path):
    name, spread, engine, pairs, stored, *kv = line.split()
    r = {k: float(v) for k, v in (item.split("=") for item in kv)}
    rate = r["requests"] / (r["duration_us"] / 1e6)
    errors = int(r["bad_status"] + r["socket_errors"] + r["timeouts"])
    print(f"{name:<12} {spread:>8} {engine:<9} {rate:>8.0f} {rate * int(pairs):>9.0f} {r['p50_us'] / 1e3:>7.2f} "
          f"{r['p99_us'] / 1e3:>7.2f} {errors:>7} {stored:>8}")
PY
