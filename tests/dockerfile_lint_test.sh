#!/usr/bin/env bash
# Lints deploy/Dockerfile (issue 7 acceptance: "passes hadolint if available, or a lint you justify";
# no Docker engine runs in CI, so the image is never built there).
# Usage: dockerfile_lint_test.sh DOCKERFILE [BUILD_DIR]
#
# hadolint runs when it is installed (it is not packaged for Debian 12). These checks run always;
# each is a hadolint rule or a promise of the README, and the last two are what no generic linter
# can know:
#   - every FROM pins a Debian 12 tag (never latest/untagged: DL3006, DL3007); multi-stage, with the
#     runtime stage copying from the build stage; the build uses deploy/install-deps.sh;
#   - the runtime stage: a non-root USER (DL3002), HEALTHCHECK with curl on /healthz, EXPOSE 8080,
#     VOLUME /var/lib/handeye, ENTRYPOINT/CMD in exec form (DL3025);
#   - apt: `-y` and `--no-install-recommends` (DL3014, DL3015), update and install in one RUN,
#     no upgrade (DL3005), lists removed in the runtime stage (DL3009), no -dev packages there;
#   - no `curl|sh`-style pipes into a shell, no ADD of URLs (DL3020), no sudo (DL3004),
#     no `cd` in RUN (DL3003), a pipefail SHELL before piped RUNs (DL4006);
#   - every runtime package exists in this machine's apt index (catches a misspelt or renamed
#     package without a registry), and, given BUILD_DIR, every shared library the built handeyed
#     and handeye link (readelf NEEDED, resolved by ldd, owner by dpkg -S) belongs to a runtime
#     package or to one every Debian 12 image has (libc6, libstdc++6, libgcc-s1).
# Not pinned, on purpose (hadolint DL3008 would warn): Debian 12 security updates replace package
# versions, so exact pins break the build within weeks; the base tag pins the release instead.
set -euo pipefail

DOCKERFILE=${1:?usage: dockerfile_lint_test.sh DOCKERFILE [BUILD_DIR]}
BUILD_DIR=${2:-}

failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}
ok() { echo "ok: $*"; }

if command -v hadolint >/dev/null 2>&1; then
  if hadolint --ignore DL3008 "$DOCKERFILE"; then ok "hadolint"; else fail "hadolint"; fi
else
  echo "note: hadolint is not installed (not in Debian 12); running the built-in checks only"
fi

# One logical instruction per line: continuations joined, comments and blank lines dropped.
# Output: STAGE<TAB>INSTRUCTION<TAB>ARGUMENTS (STAGE counts FROMs from 1).
WORK=$(mktemp -d "${TMPDIR:-/tmp}/handeye-dockerlint.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
awk '
  /^[[:space:]]*#/ && cont == "" { next }
  /^[[:space:]]*$/ && cont == "" { next }
  {
    line = $0
    if (line ~ /\\[[:space:]]*$/) { sub(/\\[[:space:]]*$/, "", line); cont = cont line " "; next }
    line = cont line; cont = ""
    sub(/^[[:space:]]+/, "", line)
    split(line, w, /[[:space:]]+/)
    instr = toupper(w[1])
    if (instr == "FROM") ++stage
    rest = substr(line, length(w[1]) + 2)
    gsub(/[[:space:]]+/, " ", rest)
    printf "%d\t%s\t%s\n", stage, instr, rest
  }' "$DOCKERFILE" >"$WORK/instructions"

stages=$(awk -F'\t' '$2 == "FROM"' "$WORK/instructions" | wc -l)
last=$stages
final() { awk -F'\t' -v s="$last" -v i="$1" '$1 == s && $2 == i { print $3 }' "$WORK/instructions"; }
all() { awk -F'\t' -v i="$1" '$2 == i { print $3 }' "$WORK/instructions"; }

# FROM
if [ "$stages" -ge 2 ]; then ok "multi-stage ($stages stages)"; else fail "not a multi-stage build"; fi
while read -r image _; do
  case "$image" in
    debian:12|debian:12-slim|debian:12.*|debian:bookworm|debian:bookworm-slim|debian:bookworm-*)
      ok "FROM $image: Debian 12, pinned tag" ;;
    *) fail "FROM $image: not a pinned Debian 12 tag" ;;
  esac
done < <(all FROM)
build_stage=$(all FROM | awk 'NR == 1 && tolower($2) == "as" { print $3 }')
[ -n "$build_stage" ] || fail "the first stage has no name (FROM ... AS build)"
if final COPY | grep -q -- "--from=$build_stage"; then ok "runtime stage copies from '$build_stage'"
else fail "runtime stage does not COPY --from=$build_stage"; fi
if all RUN | grep -q 'deploy/install-deps.sh'; then ok "build uses deploy/install-deps.sh"
else fail "build does not use deploy/install-deps.sh"; fi

# Runtime stage
user=$(final USER | tail -n 1)
case "${user%%:*}" in
  "") fail "runtime stage has no USER (runs as root)" ;;
  root|0) fail "runtime stage USER is $user" ;;
  *) ok "runs as $user" ;;
esac
healthchecks=$(final HEALTHCHECK)
if [ "$(grep -c . <<<"$healthchecks")" -eq 1 ] && grep -q curl <<<"$healthchecks" &&
   grep -q '/healthz' <<<"$healthchecks"; then
  ok "HEALTHCHECK: curl on /healthz"
else
  fail "runtime stage needs exactly one HEALTHCHECK using curl on /healthz"
fi
if final EXPOSE | grep -qw 8080; then ok "EXPOSE 8080"; else fail "no EXPOSE 8080"; fi
if final VOLUME | grep -q '/var/lib/handeye'; then ok "VOLUME /var/lib/handeye"
else fail "no VOLUME /var/lib/handeye"; fi
entry=$(final ENTRYPOINT; final CMD)
if [ -n "$entry" ] && ! grep -qv '^\[' <<<"$entry"; then ok "ENTRYPOINT/CMD in exec form"
else fail "ENTRYPOINT/CMD missing or in shell form: $entry"; fi

# RUN hygiene
has_pipefail_shell=0
all SHELL | grep -q pipefail && has_pipefail_shell=1
while IFS=$'\t' read -r stage _ run; do
  if grep -q 'apt-get install' <<<"$run"; then
    grep -q -- '--no-install-recommends' <<<"$run" || fail "apt-get install without --no-install-recommends: $run"
    grep -Eq -- 'apt-get install( [^&]*)? (-y|--yes|-[a-z]*y)' <<<"$run" || fail "apt-get install without -y: $run"
    grep -q 'apt-get update' <<<"$run" || fail "apt-get install without apt-get update in the same RUN"
    if [ "$stage" -eq "$last" ]; then
      grep -q 'rm -rf /var/lib/apt/lists/\*' <<<"$run" || fail "runtime apt-get install leaves /var/lib/apt/lists"
    fi
  fi
  grep -Eq 'apt-get (dist-)?upgrade' <<<"$run" && fail "apt-get upgrade in RUN (DL3005)"
  grep -Eq '(curl|wget)[^|]*\|[[:space:]]*(sudo )?(ba|z|da)?sh' <<<"$run" && fail "pipes a download into a shell: $run"
  grep -Eq '(^|[;&|] *)sudo ' <<<"$run" && fail "sudo in RUN (DL3004)"
  grep -Eq '(^|&& *|; *)cd ' <<<"$run" && fail "cd in RUN; use WORKDIR (DL3003)"
  if grep -Eq '[^|]\|[^|]' <<<"$run" && [ "$has_pipefail_shell" -eq 0 ]; then
    fail "piped RUN without SHELL [..., \"-o\", \"pipefail\", ...] (DL4006): $run"
  fi
done < <(awk -F'\t' '$2 == "RUN"' "$WORK/instructions")
all ADD | grep -Eq 'https?://' && fail "ADD of a URL (DL3020)"
ok "RUN/ADD hygiene checked"

# Runtime packages
runtime_packages=$(final RUN | grep 'apt-get install' |
  sed -e 's/.*apt-get install//' -e 's/&&.*//' | tr ' ' '\n' | grep -v '^-' | grep -v '^$' | sort -u)
[ -n "$runtime_packages" ] || fail "no runtime packages found"
if grep -q -- '-dev$' <<<"$runtime_packages"; then
  fail "development packages in the runtime stage: $(grep -- '-dev$' <<<"$runtime_packages" | tr '\n' ' ')"
fi
# One apt-cache call (each takes seconds): "PKG:" then "  Candidate: VERSION" for every known one.
# shellcheck disable=SC2086  # word splitting intended: the package list
if command -v apt-cache >/dev/null 2>&1 &&
   apt-cache policy libc6 $runtime_packages >"$WORK/policy" 2>/dev/null &&
   awk '$1 == "libc6:" { f = 1; next } f && /Candidate:/ { ok = $2 != "(none)"; exit } END { exit !ok }' \
     "$WORK/policy"; then
  for pkg in $runtime_packages; do
    if awk -v p="$pkg:" '$1 == p { found = 1; next } found && /Candidate:/ { print $2; exit }' "$WORK/policy" |
       grep -q '^[^(]'; then
      ok "package $pkg exists"
    else
      fail "runtime package $pkg is not in the apt index"
    fi
  done
else
  echo "SKIP: no apt index here; runtime package names not checked"
fi

# NEEDED libraries of the built binaries → Debian packages
# (The image is a plain Release build: a sanitizer build links other libraries, so it is not matched.)
binaries=()
sanitize=""
if [ -n "$BUILD_DIR" ] && [ -f "$BUILD_DIR/CMakeCache.txt" ]; then
  sanitize=$(sed -n 's/^HANDEYE_SANITIZE:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")
fi
for b in "$BUILD_DIR/server/handeyed" "$BUILD_DIR/tools/handeye"; do
  [ -n "$BUILD_DIR" ] && [ -z "$sanitize" ] && [ -x "$b" ] && binaries+=("$b")
done
if [ -n "$sanitize" ]; then
  echo "SKIP: $BUILD_DIR is a sanitizer build ($sanitize); runtime libraries not matched to packages"
elif [ ${#binaries[@]} -eq 0 ] || ! command -v readelf >/dev/null 2>&1 || ! command -v dpkg >/dev/null 2>&1; then
  echo "SKIP: no built binaries, readelf or dpkg; runtime libraries not matched to packages"
else
  base_packages="libc6 libstdc++6 libgcc-s1"
  # Every library path, with the forms dpkg may know it by (merged /usr: /usr/lib/... for /lib/...;
  # alternatives: the link's target), looked up in one dpkg -S call (each call is slow).
  for b in "${binaries[@]}"; do ldd "$b" 2>/dev/null; done | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' |
    sort -u >"$WORK/paths"
  while read -r path; do
    printf '%s\n%s\n%s\n%s\n' "$path" "/usr$path" "${path#/usr}" "$(readlink -f "$path")"
  done <"$WORK/paths" | sort -u >"$WORK/candidates"
  xargs -r dpkg -S <"$WORK/candidates" 2>/dev/null | grep -v '^diversion' |
    sed -n 's/^\([^:,]*\)[^ ]*: \(.*\)$/\2 \1/p' >"$WORK/owners" || true
  owner_of() {
    local path=$1 candidate
    for candidate in "$path" "/usr$path" "${path#/usr}" "$(readlink -f "$path")"; do
      awk -v c="$candidate" '$1 == c { print $2; found = 1; exit } END { exit !found }' "$WORK/owners" && return
    done
    true
  }
  for b in "${binaries[@]}"; do
    ldd "$b" >"$WORK/ldd" 2>&1 || true
    while read -r lib; do
      path=$(awk -v l="$lib" '$1 == l { print $3 }' "$WORK/ldd")
      [ -n "$path" ] || { fail "$(basename "$b"): $lib not found by ldd"; continue; }
      owner=$(owner_of "$path")
      if [ -z "$owner" ]; then
        echo "note: $(basename "$b"): $lib ($path) belongs to no package (built locally?)"
      elif grep -qxF "$owner" <<<"$runtime_packages" || grep -qw -- "$owner" <<<"$base_packages"; then
        ok "$(basename "$b"): $lib from $owner"
      else
        fail "$(basename "$b") links $lib from $owner, which the runtime stage does not install"
      fi
    done < <(readelf -d "$b" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
  done
fi

if [ "$failures" -ne 0 ]; then
  echo "dockerfile_lint_test: $failures failure(s)" >&2
  exit 1
fi
echo "dockerfile_lint_test: all checks passed"
