#!/usr/bin/env bash
# HTTP throughput of handeyed against a bare cpp-httplib server, measured in the same run on
# loopback with wrk (issue 4, Performance). Builds what it needs (Release), installs wrk when it is
# missing (apt-get, as root), starts both servers on free loopback ports with a temporary
# database, drives each with `wrk -t2 -c16`, prints a table and the acceptance checks, and stops
# what it started.
#
#   bench/http_bench.sh                 # 10 s per measurement
#   DURATION=5s bench/http_bench.sh     # shorter
#
# Environment: BUILD_DIR (default build/), DURATION (10s), CONNECTIONS (16), WRK_THREADS (2),
# HTTP_THREADS (8, handeyed's default --threads and the bare server's pool), DURABILITY (full),
# BENCH_TMP (where the temporary database goes; default: mktemp -d), SKIP_BUILD=1,
# HANDEYED (another handeyed binary to measure), DAEMON_ARGS (more handeyed flags, e.g.
# "--threads 16"), ONLY (a subset of the measurements below, e.g. ONLY="get304 post100").
#
# Measurements:
#   get304       GET /v1/sessions/{id} with If-None-Match = current ETag -> 304 (bare: GET -> 200)
#   getcal       GET /v1/sessions/{id}/calibration of a solved 20-stop session -> 200 with the
#                whole document every time (bare: GET -> 200)
#   healthz      GET /healthz -> 200 (no store, no document: the daemon's own per-request cost,
#                the ceiling of every other GET; bare: GET -> 200)
#   post1        single-pair POST /v1/sessions/{id}/poses, auto_solve off (bare: same POST)
#   post100      {"pairs": [100 pairs]} POST, auto_solve off (bare: same POST)
#   post1-auto   single-pair POST into a session with auto_solve on (background solves compete)
# Pairs are the 169 real stops of examples/ethz_sr300_eye_in_hand.json, in turn, without client ids
# (so none is a duplicate); every 201 is durable (synchronous=FULL by default).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BENCH_DIR="$ROOT/bench"
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
DURATION=${DURATION:-10s}
CONNECTIONS=${CONNECTIONS:-16}
WRK_THREADS=${WRK_THREADS:-2}
HTTP_THREADS=${HTTP_THREADS:-8}
DURABILITY=${DURABILITY:-full}
EXAMPLE="$ROOT/examples/ethz_sr300_eye_in_hand.json"

log() { echo "== $*" >&2; }
die() { echo "http_bench: $*" >&2; exit 1; }

# --- tools and binaries -----------------------------------------------------------------------------
command -v python3 >/dev/null || die "python3 is needed (to prepare request bodies)"
command -v curl >/dev/null || die "curl is needed"
if ! command -v wrk >/dev/null; then
  [ "$(id -u)" = 0 ] || die "wrk is missing: install it (apt-get install -y wrk) or run as root"
  log "installing wrk"
  apt-get install -y wrk >/dev/null 2>&1 || { apt-get update >/dev/null && apt-get install -y wrk >/dev/null; }
fi

if [ "${SKIP_BUILD:-0}" != 1 ]; then
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    log "configuring $BUILD_DIR (Release)"
    cmake -S "$ROOT" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$BUILD_DIR/CMakeCache.txt")
  [ "$build_type" = Release ] || echo "http_bench: warning: $BUILD_DIR is a '$build_type' build, not Release" >&2
  log "building handeyed and bare_http_server"
  cmake --build "$BUILD_DIR" --target handeyed bare_http_server -j2 >/dev/null
fi
HANDEYED=${HANDEYED:-$BUILD_DIR/server/handeyed}
BARE="$BUILD_DIR/bench/bare_http_server"
[ -x "$HANDEYED" ] && [ -x "$BARE" ] || die "missing $HANDEYED or $BARE"

# --- temporary state, servers ---------------------------------------------------------------------
TMP=${BENCH_TMP:-$(mktemp -d /tmp/handeye-http-bench.XXXXXX)}
mkdir -p "$TMP"
DAEMON_PID=""
BARE_PID=""
cleanup() {
  for pid in $DAEMON_PID $BARE_PID; do
    kill -TERM "$pid" 2>/dev/null || true
  done
  for pid in $DAEMON_PID $BARE_PID; do
    wait "$pid" 2>/dev/null || true
  done
  [ -n "${BENCH_TMP:-}" ] || rm -rf "$TMP"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
wait_for() {  # URL
  for _ in $(seq 100); do
    curl -sf -o /dev/null "$1" && return 0
    sleep 0.05
  done
  die "nothing answers at $1"
}

DAEMON_PORT=$(free_port)
BARE_PORT=$(free_port)
"$HANDEYED" --listen "127.0.0.1:$DAEMON_PORT" --db "$TMP/bench.db" --log-level warn \
  --threads "$HTTP_THREADS" --durability "$DURABILITY" ${DAEMON_ARGS:-} 2>"$TMP/handeyed.log" &
DAEMON_PID=$!
"$BARE" "$BARE_PORT" "$HTTP_THREADS" 2>"$TMP/bare.log" &
BARE_PID=$!
DAEMON="http://127.0.0.1:$DAEMON_PORT"
BARE_URL="http://127.0.0.1:$BARE_PORT"
wait_for "$DAEMON/healthz"
wait_for "$BARE_URL/"
log "handeyed on $DAEMON (pid $DAEMON_PID, database $TMP/bench.db, durability $DURABILITY), bare server on $BARE_URL (pid $BARE_PID)"

# --- request bodies -------------------------------------------------------------------------------
python3 - "$EXAMPLE" "$TMP" <<'EOF'
import json, sys
data = json.load(open(sys.argv[1]))
pairs = [{"robot": p["robot"], "camera": p["camera"]} for p in data["pairs"]]  # no client ids
dump = lambda v: json.dumps(v, separators=(",", ":"))
with open(sys.argv[2] + "/single.bodies", "w") as f:
    for p in pairs:
        f.write(dump(p) + "\n")
with open(sys.argv[2] + "/batch100.bodies", "w") as f:
    for start in range(0, len(pairs), 7):  # 100 consecutive stops, wrapping around
        f.write(dump({"pairs": [pairs[(start + k) % len(pairs)] for k in range(100)]}) + "\n")
EOF

create_session() {  # NAME AUTO_SOLVE(true|false) -> session id
  curl -sf -X POST -H 'Content-Type: application/json' \
    -d "{\"name\": \"$1\", \"configuration\": \"eye_in_hand\", \"auto_solve\": {\"enabled\": $2}}" \
    "$DAEMON/v1/sessions" | python3 -c 'import json, sys; print(json.load(sys.stdin)["id"])'
}
pose_count() {  # SESSION
  curl -sf "$DAEMON/v1/sessions/$1" | python3 -c 'import json, sys; print(json.load(sys.stdin)["pose_count"])'
}
cpu_ticks() {  # PID -> utime + stime in clock ticks
  awk '{print $14 + $15}' "/proc/$1/stat"
}

ONLY=${ONLY:-get304 getcal healthz post1 post100 post1-auto}
wanted() { [[ " $ONLY " == *" $1 "* ]]; }
RESULTS="$TMP/results"
: >"$RESULTS"
# run NAME SERVER(daemon|bare) PAIRS_PER_REQUEST URL SCRIPT [ENV...]
run() {
  local name=$1 server=$2 pairs=$3 url=$4 script=$5
  shift 5
  local pid=$DAEMON_PID
  [ "$server" = bare ] && pid=$BARE_PID
  log "$name / $server: wrk -t$WRK_THREADS -c$CONNECTIONS -d$DURATION $url"
  local before after out
  before=$(cpu_ticks "$pid")
  out=$(env BENCH_DIR="$BENCH_DIR" "$@" wrk -t"$WRK_THREADS" -c"$CONNECTIONS" -d"$DURATION" \
          --timeout 10s -s "$BENCH_DIR/$script" "$url")
  after=$(cpu_ticks "$pid")
  echo "$out" >"$TMP/wrk.$name.$server.txt"
  local line
  line=$(grep '^WRK_RESULT' <<<"$out") || die "no result from wrk for $name/$server:\n$out"
  echo "$name $server $pairs $((after - before)) ${line#WRK_RESULT }" >>"$RESULTS"
}

# (1) polling: GET with the current ETag -> 304
if wanted get304; then
POLL=$(create_session poll false)
for k in $(seq 5); do
  sed -n "${k}p" "$TMP/single.bodies" | curl -sf -o /dev/null -X POST -H 'Content-Type: application/json' \
    --data-binary @- "$DAEMON/v1/sessions/$POLL/poses"
done
ETAG=$(curl -sf -D - -o /dev/null "$DAEMON/v1/sessions/$POLL" | tr -d '\r' | sed -n 's/^[Ee][Tt][Aa][Gg]: //p')
[ "$(curl -s -o /dev/null -w '%{http_code}' -H "If-None-Match: $ETAG" "$DAEMON/v1/sessions/$POLL")" = 304 ] ||
  die "GET with If-None-Match $ETAG does not answer 304"
run get304 bare 0 "$BARE_URL/v1/sessions/$POLL" wrk_get_etag.lua BENCH_ETAG="$ETAG"
run get304 daemon 0 "$DAEMON/v1/sessions/$POLL" wrk_get_etag.lua BENCH_ETAG="$ETAG"
fi

# (1b) GET of a calibration: a session solved on 20 stops, its document in full every time
if wanted getcal; then
CAL=$(create_session calibration false)
head -n 20 "$TMP/single.bodies" | python3 -c 'import json, sys; print(json.dumps({"pairs": [json.loads(l) for l in sys.stdin]}))' |
  curl -sf -o /dev/null -X POST -H 'Content-Type: application/json' --data-binary @- "$DAEMON/v1/sessions/$CAL/poses"
curl -sf -o /dev/null -X POST "$DAEMON/v1/sessions/$CAL/solve" || die "the 20-stop session does not solve"
CAL_BYTES=$(curl -sf "$DAEMON/v1/sessions/$CAL/calibration" | wc -c)
log "GET .../calibration answers $CAL_BYTES bytes"
run getcal bare 0 "$BARE_URL/v1/sessions/$CAL/calibration" wrk_get.lua
run getcal daemon 0 "$DAEMON/v1/sessions/$CAL/calibration" wrk_get.lua
fi

# (1c) GET /healthz: what every request costs the daemon before any handler work
if wanted healthz; then
run healthz bare 0 "$BARE_URL/healthz" wrk_get.lua
run healthz daemon 0 "$DAEMON/healthz" wrk_get.lua
fi

# (2) single-pair POST, auto_solve off
STORED_POST1=0 STORED_POST100=0 STORED_AUTO=0 SOLVES_AUTO=0
if wanted post1; then
S1=$(create_session single false)
run post1 bare 1 "$BARE_URL/v1/sessions/$S1/poses" wrk_post.lua BENCH_BODIES="$TMP/single.bodies"
run post1 daemon 1 "$DAEMON/v1/sessions/$S1/poses" wrk_post.lua BENCH_BODIES="$TMP/single.bodies"
STORED_POST1=$(pose_count "$S1")
fi

# (3) 100-pair batches, auto_solve off
if wanted post100; then
S100=$(create_session batch false)
run post100 bare 100 "$BARE_URL/v1/sessions/$S100/poses" wrk_post.lua BENCH_BODIES="$TMP/batch100.bodies"
run post100 daemon 100 "$DAEMON/v1/sessions/$S100/poses" wrk_post.lua BENCH_BODIES="$TMP/batch100.bodies"
STORED_POST100=$(pose_count "$S100")
fi

# (4) single-pair POST with auto_solve on: background solves share the CPU and the write lock
if wanted post1-auto; then
SA=$(create_session single-auto true)
run post1-auto daemon 1 "$DAEMON/v1/sessions/$SA/poses" wrk_post.lua BENCH_BODIES="$TMP/single.bodies"
STORED_AUTO=$(pose_count "$SA")
SOLVES_AUTO=$(curl -sf "$DAEMON/v1/sessions/$SA" | python3 -c 'import json, sys; print(json.load(sys.stdin)["solve_count"])')
fi

# --- report ---------------------------------------------------------------------------------------
python3 - "$RESULTS" "$(getconf CLK_TCK)" "$STORED_POST1" "$STORED_POST100" "$STORED_AUTO" "$SOLVES_AUTO" \
  "$DURABILITY" "$CONNECTIONS" "$WRK_THREADS" "$HTTP_THREADS" "$DURATION" <<'EOF'
import sys
path, hz, stored1, stored100, stored_auto, solves_auto, durability, conns, wt, ht, duration = sys.argv[1:]
hz = int(hz)
rows = {}
for line in open(path):
    name, server, pairs, ticks, *kv = line.split()
    r = dict(item.split("=") for item in kv)
    r = {k: float(v) for k, v in r.items()}
    r["pairs"] = int(pairs)
    seconds = r["duration_us"] / 1e6
    r["rps"] = r["requests"] / seconds
    r["pps"] = r["rps"] * r["pairs"]
    r["cpu"] = int(ticks) / hz / seconds  # cores busy in the server process
    rows[(name, server)] = r

def ms(us):
    return f"{us / 1000:.2f}"

labels = {
    "get304": "GET /v1/sessions/{id} If-None-Match -> 304",
    "getcal": "GET /v1/sessions/{id}/calibration (20 stops)",
    "healthz": "GET /healthz",
    "post1": "POST /poses, 1 pair, auto_solve off",
    "post100": 'POST /poses {"pairs": [100]}, auto_solve off',
    "post1-auto": "POST /poses, 1 pair, auto_solve ON",
}
print()
print(f"wrk -t{wt} -c{conns} -d{duration} on loopback; {ht} HTTP threads each; durability={durability}")
print()
header = (f"{'measurement':<45} {'server':<7} {'req/s':>9} {'pairs/s':>9} {'avg ms':>7} {'p50 ms':>7} "
          f"{'p99 ms':>7} {'max ms':>8} {'srv CPU':>7} {'us/req':>6} {'errors':>6} {'vs bare':>7}")
print(header)
print("-" * len(header))
for name in ["get304", "getcal", "healthz", "post1", "post100", "post1-auto"]:
    for server in ["bare", "daemon"]:
        r = rows.get((name, server))
        if r is None:
            continue
        bare = rows.get((name, "bare"))
        ratio = f"{r['rps'] / bare['rps'] * 100:.0f} %" if bare and server == "daemon" else ""
        if name == "post1-auto" and server == "daemon" and ("post1", "bare") in rows:
            ratio = f"{r['rps'] / rows[('post1', 'bare')]['rps'] * 100:.0f} %"
        pps = f"{r['pps']:.0f}" if r["pairs"] else "-"
        errors = int(r["bad_status"] + r["socket_errors"] + r["timeouts"])
        print(f"{labels[name]:<45} {server:<7} {r['rps']:>9.0f} {pps:>9} {ms(r['mean_us']):>7} "
              f"{ms(r['p50_us']):>7} {ms(r['p99_us']):>7} {ms(r['max_us']):>8} {r['cpu']:>6.2f}c "
              f"{r['cpu'] * 1e6 / r['rps']:>6.0f} {errors:>6} {ratio:>7}")
print()
print("srv CPU: cores the server process kept busy (of the machine's shared cores); us/req: server CPU")
print("time per request (steadier than req/s on a shared machine); errors: non-2xx/3xx statuses + socket")
print("errors + timeouts as wrk counted them. Load average at the end: " + open("/proc/loadavg").read().split()[0])
stored = []
for name, count, per in [("post1", stored1, 1), ("post100", stored100, 100), ("post1-auto", stored_auto, 1)]:
    if (name, "daemon") in rows:
        stored.append(f"{name} {count} of {rows[(name, 'daemon')]['requests'] * per:.0f} pairs")
if stored:
    print("stored (GET pose_count): " + ", ".join(stored) +
          (f" ({solves_auto} background solves stored in post1-auto)" if ("post1-auto", "daemon") in rows else ""))
    print("(wrk counts requests answered by the end; the store may hold a few more that were in flight)")
    print()
if ("post1-auto", "daemon") in rows:
    print("note: with auto_solve on, every accepted POST schedules a coalesced background solve of the whole,")
    print("growing session; the solver worker competes for the CPU and the write lock with ingestion.")
    print()
checks = []
if ("get304", "daemon") in rows:
    g, gb = rows[("get304", "daemon")], rows[("get304", "bare")]
    checks.append(("304 at >= 60 % of the bare server's req/s", g["rps"] / gb["rps"] >= 0.60,
                   f"{g['rps'] / gb['rps'] * 100:.0f} %"))
if ("getcal", "daemon") in rows:
    c, cb = rows[("getcal", "daemon")], rows[("getcal", "bare")]
    checks.append(("GET of a calibration at >= 60 % of the bare server's req/s", c["rps"] / cb["rps"] >= 0.60,
                   f"{c['rps'] / cb['rps'] * 100:.0f} %"))
if ("post1", "daemon") in rows:
    p1 = rows[("post1", "daemon")]
    checks.append(("single-pair POST >= 3,000 pairs/s durable, 16 connections", p1["pps"] >= 3000,
                   f"{p1['pps']:.0f} pairs/s"))
if ("post100", "daemon") in rows:
    p100 = rows[("post100", "daemon")]
    checks.append(("100-pair batches >= 50,000 pairs/s", p100["pps"] >= 50000, f"{p100['pps']:.0f} pairs/s"))
for text, ok, value in checks:
    print(f"[{'PASS' if ok else 'FAIL'}] {text}: {value}")
EOF
if [ -s "$TMP/handeyed.log" ]; then
  echo
  echo "handeyed log (warnings and errors):"
  tail -n 20 "$TMP/handeyed.log"
fi
