#!/usr/bin/env bash
# The unit's SystemCallFilter= and RestrictAddressFamilies= permit what cfeard really does.
# cfeard runs under strace against `cfear serve --sim` on loopback (with a candump sink and a
# pose file) until it has published a few poses, then gets SIGTERM. Every system call it made must be in the
# unit's allow list (the @sets expanded by systemd-analyze, minus the ~ deny lists), and every
# socket() address family in RestrictAddressFamilies=.
#   check-syscall-filter.sh UNIT CFEARD CFEAR WORK_DIR [SECONDS]
set -uo pipefail
unit=${1:?unit}; cfeard=${2:?cfeard}; cfear=${3:?cfear}; work=${4:?work dir}; seconds=${5:-4}
command -v strace >/dev/null || { echo "SKIP: strace not installed"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"

# --- the unit's policy ---------------------------------------------------------------------
expand() {  # expand @set|name: print the system call names it stands for
  case "$1" in
    @*) systemd-analyze syscall-filter "$1" 2>/dev/null | sed 's/#.*//' | tail -n +2 | tr -s ' \t' '\n' \
          | grep -v '^$' | while read -r x; do expand "$x"; done ;;
    *) echo "$1" ;;
  esac
}
: >"$work/allow"; : >"$work/deny"
while IFS= read -r line; do
  value=${line#SystemCallFilter=}
  if [[ $value == ~* ]]; then
    for x in ${value#\~}; do expand "$x"; done >>"$work/deny"
  else
    for x in $value; do expand "$x"; done >>"$work/allow"
  fi
done < <(grep '^SystemCallFilter=' "$unit")
sort -u -o "$work/allow" "$work/allow"; sort -u -o "$work/deny" "$work/deny"
comm -23 "$work/allow" "$work/deny" >"$work/permitted"
[ "$(wc -l <"$work/permitted")" -gt 100 ] || fail "could not expand the unit's SystemCallFilter= ($(wc -l <"$work/permitted") calls)"
families=$(sed -n 's/^RestrictAddressFamilies=//p' "$unit")
[ -n "$families" ] || fail "unit has no RestrictAddressFamilies="

# --- cfeard at work, under strace -------------------------------------------------------------
"$cfear" serve --sim --sim-duration 30 --bind 127.0.0.1 --port 0 --port-file "$work/port" \
  >"$work/serve.log" 2>&1 &
serve_pid=$!
trap 'kill "$serve_pid" 2>/dev/null; wait "$serve_pid" 2>/dev/null' EXIT
for _ in $(seq 100); do [ -s "$work/port" ] && break; sleep 0.1; done
[ -s "$work/port" ] || { cat "$work/serve.log"; fail "cfear serve did not report its port"; }
cat >"$work/cfeard.toml" <<EOF
[radar]
address = "127.0.0.1"
port = $(cat "$work/port")
[can]
sinks = ["candump:$work/can.log"]
[pose_file]
path = "$work/poses.txt"
EOF
"$cfeard" --check-config "$work/cfeard.toml" >"$work/check.log" 2>&1 || { cat "$work/check.log"; fail "test config rejected"; }
# LeakSanitizer cannot run under ptrace: in a sanitizer build it would fail cfeard's exit.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
strace -f -qq -o "$work/trace" "$cfeard" --config "$work/cfeard.toml" >"$work/cfeard.log" 2>&1 &
strace_pid=$!
# Run until cfeard has published a few poses (the whole pipeline ran), at least SECONDS, at most
# 60 s: rendering simulated scans is slow on a loaded machine.
for ((t = 0; t < 600; t++)); do
  kill -0 "$strace_pid" 2>/dev/null || break
  ((t >= seconds * 10)) && [ "$(wc -l <"$work/poses.txt" 2>/dev/null || echo 0)" -ge 3 ] && break
  sleep 0.1
done
if ! kill -0 "$strace_pid" 2>/dev/null; then
  wait "$strace_pid"; rc=$?
  tail -20 "$work/cfeard.log"; fail "cfeard exited by itself (status $rc) before SIGTERM"
fi
# SIGTERM to cfeard itself (strace's child), then wait for strace to finish writing.
cfeard_pid=$(pgrep -P "$strace_pid" | head -n1)
[ -n "$cfeard_pid" ] || { tail -20 "$work/cfeard.log"; fail "cfeard is not running under strace"; }
kill -TERM "$cfeard_pid"
wait "$strace_pid"; rc=$?
[ "$rc" -eq 0 ] || { tail -20 "$work/cfeard.log"; fail "cfeard exited $rc after SIGTERM"; }
[ -s "$work/poses.txt" ] || { tail -20 "$work/cfeard.log"; fail "cfeard wrote no poses: it did not really run the pipeline"; }
echo "cfeard ran $((t / 10)) s: $(wc -l <"$work/poses.txt") poses, $(wc -l <"$work/can.log" 2>/dev/null || echo 0) CAN frames"

# --- compare ----------------------------------------------------------------------------------
# Lines look like "1234 openat(AT_FDCWD, …) = 3" or "1234 <... read resumed>…": take the names.
sed -nE 's/^[0-9]+ +([a-z_0-9]+)\(.*/\1/p' "$work/trace" | sort -u >"$work/used"
[ "$(wc -l <"$work/used")" -gt 10 ] || fail "strace recorded almost nothing"
# execve is cfeard's own start, made by systemd before the filter applies.
grep -vx execve "$work/used" | comm -23 - "$work/permitted" >"$work/forbidden"
if [ -s "$work/forbidden" ]; then
  fail "system calls cfeard makes but the unit's SystemCallFilter= forbids: $(tr '\n' ' ' <"$work/forbidden")"
fi
echo "ok:   all $(wc -l <"$work/used") system calls cfeard made are permitted by the unit"
sed -nE 's/^[0-9]+ +socket\((AF_[A-Z0-9]+|PF_[A-Z0-9]+).*/\1/p' "$work/trace" | sed 's/^PF_/AF_/' | sort -u >"$work/families"
while read -r fam; do
  grep -qw -- "$fam" <<<"$families" || fail "cfeard opened an $fam socket, not in RestrictAddressFamilies=$families"
  echo "ok:   socket family $fam permitted"
done <"$work/families"
echo "check-syscall-filter: the unit's filters permit everything cfeard did"
