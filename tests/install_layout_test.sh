#!/usr/bin/env bash
# `cmake --install` lays out a tree that the systemd units' paths match (issue 7 acceptance).
# Usage: install_layout_test.sh BUILD_DIR [CMAKE]
#   1. --prefix P: P/bin/handeyed, P/bin/handeye, P/lib/systemd/system/handeyed.service whose
#      ExecStart names P/bin/handeyed and --config P/etc/handeye/handeyed.json, both present;
#      the backup unit's binary too; the sysusers entry, example config, docs.
#   2. DESTDIR=D --prefix /usr (a package build): D/usr/bin/..., config in D/etc/handeye (the
#      GNUInstallDirs rule for /usr), and the units name /usr/bin/handeyed, /etc/handeye/....
#   3. The unit carries the hardening the README promises; --db is in its StateDirectory.
#   4. The installed handeyed accepts both installed config files (every key of the example is one
#      ApplyConfigFile knows), and starts on the example (with a local --listen) and stops on SIGTERM.
#   5. A reinstall keeps an edited handeyed.json.
#   6. systemd-sysusers (into a scratch root) creates the user from the installed sysusers entry.
#   7. `systemd-analyze verify` on the installed units, when it can run here (skipped with a
#      message otherwise).
set -euo pipefail

BUILD_DIR=${1:?usage: install_layout_test.sh BUILD_DIR [CMAKE]}
CMAKE=${2:-cmake}

WORK=$(mktemp -d "${TMPDIR:-/tmp}/handeye-install-test.XXXXXX")
DAEMON_PID=""
cleanup() {
  if [ -n "$DAEMON_PID" ]; then kill "$DAEMON_PID" 2>/dev/null || true; fi
  rm -rf "$WORK"
}
trap cleanup EXIT

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
ok() { echo "ok: $*"; }
need_file() {  # need_file PATH WHAT
  if [ -f "$1" ]; then ok "$2: $1"; else fail "$2 missing: $1"; fi
}
need_exec() {
  if [ -x "$1" ] && [ -f "$1" ]; then ok "$2: $1"; else fail "$2 missing or not executable: $1"; fi
}

# The value of KEY= in a unit file (the last one, as systemd takes for single-valued keys).
unit_value() { sed -n "s/^$2=//p" "$1" | tail -n 1; }
# The word after FLAG in an ExecStart line.
flag_value() { awk -v flag="$2" '{ for (i = 1; i < NF; ++i) if ($i == flag) { print $(i + 1); exit } }' <<<"$1"; }

# check_tree ROOT PREFIX CONFDIR: ROOT is the DESTDIR ("" for none), PREFIX the install prefix as
# the units see it, CONFDIR where the config must be (as the units see it).
check_tree() {
  local root=$1 prefix=$2 confdir=$3
  local unit="$root$prefix/lib/systemd/system/handeyed.service"
  need_exec "$root$prefix/bin/handeyed" "daemon"
  need_exec "$root$prefix/bin/handeye" "command-line tool"
  need_file "$unit" "systemd unit"
  need_file "$root$prefix/lib/systemd/system/handeye-backup.service" "backup unit"
  need_file "$root$prefix/lib/systemd/system/handeye-backup.timer" "backup timer"
  need_file "$root$prefix/lib/sysusers.d/handeye.conf" "sysusers entry"
  need_file "$root$confdir/handeyed.example.json" "example config"
  need_file "$root$confdir/handeyed.json" "default config"
  need_file "$root$prefix/share/doc/handeye/README.md" "README"
  need_file "$root$prefix/share/doc/handeye/LICENSE" "LICENSE"
  [ -f "$unit" ] || return 0

  local exec_start binary config db
  exec_start=$(unit_value "$unit" ExecStart)
  binary=${exec_start%% *}
  config=$(flag_value "$exec_start" --config)
  db=$(flag_value "$exec_start" --db)
  [ "$binary" = "$prefix/bin/handeyed" ] || fail "ExecStart binary is '$binary', expected $prefix/bin/handeyed"
  need_exec "$root$binary" "ExecStart binary in the tree"
  [ "$config" = "$confdir/handeyed.json" ] || fail "ExecStart --config is '$config', expected $confdir/handeyed.json"
  need_file "$root$config" "ExecStart --config in the tree"
  [ "$db" = "/var/lib/handeye/handeye.db" ] || fail "ExecStart --db is '$db'"
  local state_dir
  state_dir=$(unit_value "$unit" StateDirectory)
  [ "$(dirname "$db")" = "/var/lib/$state_dir" ] || fail "--db $db is not in StateDirectory=$state_dir"
  if grep -q '@[A-Z_]*@' "$root$prefix"/lib/systemd/system/*; then
    fail "unconfigured @VAR@ left in the installed units"
  fi
  local backup_exec backup_binary
  backup_exec=$(unit_value "$root$prefix/lib/systemd/system/handeye-backup.service" ExecStart)
  backup_binary=$(grep -o "[^ ']*/bin/handeye " <<<"$backup_exec" | tr -d ' ' || true)
  [ "$backup_binary" = "$prefix/bin/handeye" ] || fail "backup unit runs '$backup_binary', expected $prefix/bin/handeye"
  grep -q "backup $db " <<<"$backup_exec" || fail "backup unit does not back up $db: $backup_exec"
  [ "$(unit_value "$root$prefix/lib/systemd/system/handeye-backup.service" User)" = "$(unit_value "$unit" User)" ] ||
    fail "the backup unit must run as the daemon's user"
  grep -q '^u handeye ' "$root$prefix/lib/sysusers.d/handeye.conf" || fail "sysusers entry does not create handeye"
  [ "$(unit_value "$unit" User)" = "handeye" ] || fail "User= is not handeye"
}

echo "== cmake --install --prefix"
PREFIX="$WORK/prefix"
"$CMAKE" --install "$BUILD_DIR" --prefix "$PREFIX" >"$WORK/install.log" || {
  cat "$WORK/install.log" >&2
  fail "cmake --install --prefix $PREFIX"
  exit 1
}
check_tree "" "$PREFIX" "$PREFIX/etc/handeye"

echo "== DESTDIR=... cmake --install --prefix /usr"
DEST="$WORK/dest"
DESTDIR="$DEST" "$CMAKE" --install "$BUILD_DIR" --prefix /usr >"$WORK/install-usr.log" || {
  cat "$WORK/install-usr.log" >&2
  fail "DESTDIR=$DEST cmake --install --prefix /usr"
  exit 1
}
check_tree "$DEST" "/usr" "/etc/handeye"

echo "== hardening"
UNIT="$PREFIX/lib/systemd/system/handeyed.service"
for directive in "StateDirectory=handeye" "ProtectSystem=strict" "ProtectHome=yes" "PrivateTmp=yes" \
                 "NoNewPrivileges=yes" "CapabilityBoundingSet=" \
                 "RestrictAddressFamilies=AF_INET AF_INET6 AF_UNIX" \
                 "SystemCallFilter=@system-service" "Restart=on-failure" "User=handeye"; do
  if grep -qxF "$directive" "$UNIT"; then ok "$directive"; else fail "handeyed.service lacks '$directive'"; fi
done
grep -q '^WantedBy=multi-user.target$' "$UNIT" || fail "handeyed.service is not wanted by multi-user.target"

echo "== the installed daemon reads the installed configs"
EXAMPLE="$PREFIX/etc/handeye/handeyed.example.json"
for key in listen db log_format log_level threads solver_threads body_limit_bytes read_timeout_s \
           write_timeout_s keep_alive_max durability insecure tls_cert tls_key tokens; do
  grep -q "\"$key\":" "$EXAMPLE" || fail "example config lacks the key '$key'"
done
for config in "$EXAMPLE" "$PREFIX/etc/handeye/handeyed.json"; do
  # The config file is applied before the flags are parsed; --help then exits 0.
  if "$PREFIX/bin/handeyed" --config "$config" --help >/dev/null 2>"$WORK/help.err"; then
    ok "handeyed accepts $(basename "$config")"
  else
    fail "handeyed rejects $(basename "$config"): $(cat "$WORK/help.err")"
  fi
done
# Start on the example as it stands (tokens, json logs, ...) with a loopback port of the kernel's
# choosing and a database in the work folder; wait for "listening", then SIGTERM.
"$PREFIX/bin/handeyed" --config "$EXAMPLE" --listen 127.0.0.1:0 --db "$WORK/state/handeye.db" \
  >"$WORK/daemon.log" 2>&1 &
DAEMON_PID=$!
for _ in $(seq 1 100); do
  grep -q "listening" "$WORK/daemon.log" && break
  kill -0 "$DAEMON_PID" 2>/dev/null || break
  sleep 0.1
done
if grep -q "listening" "$WORK/daemon.log"; then
  ok "handeyed starts on the example config"
  kill -TERM "$DAEMON_PID"
  if wait "$DAEMON_PID"; then ok "handeyed stops cleanly on SIGTERM"; else fail "handeyed exit status $? on SIGTERM"; fi
else
  kill "$DAEMON_PID" 2>/dev/null || true
  wait "$DAEMON_PID" 2>/dev/null || true
  fail "handeyed did not start on the example config: $(cat "$WORK/daemon.log")"
fi
DAEMON_PID=""

echo "== a reinstall keeps the operator's handeyed.json"
echo '{"listen": "127.0.0.1:9090"}' >"$PREFIX/etc/handeye/handeyed.json"
"$CMAKE" --install "$BUILD_DIR" --prefix "$PREFIX" >"$WORK/reinstall.log"
if grep -q 9090 "$PREFIX/etc/handeye/handeyed.json"; then ok "handeyed.json kept"; else fail "reinstall overwrote handeyed.json"; fi

echo "== systemd-sysusers creates the user"
if command -v systemd-sysusers >/dev/null 2>&1; then
  mkdir -p "$WORK/sysroot/etc"
  if systemd-sysusers --root="$WORK/sysroot" "$PREFIX/lib/sysusers.d/handeye.conf" >/dev/null 2>&1 &&
     grep -q '^handeye:x:[0-9]*:[0-9]*:.*:/var/lib/handeye:/usr/sbin/nologin$' "$WORK/sysroot/etc/passwd"; then
    ok "sysusers entry creates handeye (home /var/lib/handeye, no login shell)"
  else
    fail "systemd-sysusers did not create handeye from lib/sysusers.d/handeye.conf"
  fi
else
  echo "SKIP: systemd-sysusers not installed; the sysusers entry not tried"
fi

echo "== systemd-analyze verify"
if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "SKIP: systemd-analyze not installed (the systemd package); unit syntax not verified"
else
  # Calibrate on a trivial unit first: in a container without systemd as PID 1 verify may not work
  # at all, and then its complaints say nothing about our units.
  mkdir -p "$WORK/probe"
  printf '[Unit]\nDescription=probe\n[Service]\nType=oneshot\nExecStart=/bin/true\n' \
    >"$WORK/probe/handeye-probe.service"
  if ! systemd-analyze verify "$WORK/probe/handeye-probe.service" >"$WORK/probe.log" 2>&1 ||
     [ -s "$WORK/probe.log" ]; then
    echo "SKIP: systemd-analyze verify does not work here (a trivial unit fails too):"
    sed 's/^/  /' "$WORK/probe.log"
  else
    UNITS=("$PREFIX"/lib/systemd/system/handeyed.service
           "$PREFIX"/lib/systemd/system/handeye-backup.service
           "$PREFIX"/lib/systemd/system/handeye-backup.timer)
    systemd-analyze verify "${UNITS[@]}" >"$WORK/verify.log" 2>&1 || true
    # Only lines about our units count; the host's own units may draw warnings of their own.
    if grep -E 'handeye' "$WORK/verify.log" >"$WORK/verify-ours.log"; then
      fail "systemd-analyze verify:"
      sed 's/^/  /' "$WORK/verify-ours.log" >&2
    else
      ok "systemd-analyze verify: no complaint about the handeye units"
    fi
    # For the record (not a pass/fail criterion): systemd's own exposure score of the hardening.
    if systemd-analyze security --offline=true "$UNIT" >"$WORK/security.log" 2>&1; then
      grep 'Overall exposure level' "$WORK/security.log" || true
    fi
  fi
fi

if [ "$failures" -ne 0 ]; then
  echo "install_layout_test: $failures failure(s)" >&2
  exit 1
fi
echo "install_layout_test: all checks passed"
