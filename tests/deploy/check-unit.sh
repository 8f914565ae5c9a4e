#!/usr/bin/env bash
# Checks a systemd unit the way the packaging requires, without systemd running as PID 1.
#
#   check-unit.sh verify   UNIT BINARY   `systemd-analyze verify` exits 0 and prints NOTHING on
#                                        stderr (unknown keys are only warnings there, so any
#                                        output counts as a failure)
#   check-unit.sh security UNIT MAX      `systemd-analyze security --offline=true` exposure is at
#                                        most MAX (e.g. 2.0)
#
# verify fails when ExecStart's binary does not exist. The unit names the installed path
# /usr/bin/cfeard, which a build machine does not have, so verify runs on a copy whose ExecStart
# points at BINARY (the freshly built or scratch-installed cfeard) and in which NOTHING else
# changes; the script checks that the copy differs from UNIT in that one line only.
set -uo pipefail

die() { echo "check-unit: FAIL: $*" >&2; exit 1; }

mode=${1:?mode}; unit=${2:?unit}
[ -f "$unit" ] || die "no unit file $unit"
command -v systemd-analyze >/dev/null || die "systemd-analyze not installed (package systemd)"
name=$(basename "$unit")
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT

case "$mode" in
verify)
  binary=${3:?binary}
  [ -x "$binary" ] || die "binary $binary is missing or not executable"
  sed "s#^ExecStart=/usr/bin/cfeard #ExecStart=$binary #" "$unit" > "$work/$name"
  changed=$(diff "$unit" "$work/$name" | grep -c '^[<>]')
  if grep -q '^ExecStart=/usr/bin/cfeard ' "$unit"; then
    [ "$changed" -eq 2 ] || die "rewriting ExecStart changed $changed lines, expected exactly 1 (2 diff lines)"
  fi
  systemd-analyze verify "$work/$name" >"$work/out" 2>"$work/err"
  rc=$?
  cat "$work/out"
  if [ -s "$work/err" ]; then
    sed "s#^#  stderr: #" "$work/err" >&2
    die "systemd-analyze verify wrote to stderr (rc=$rc)"
  fi
  [ "$rc" -eq 0 ] || die "systemd-analyze verify exited $rc"
  echo "check-unit: verify clean: $unit (ExecStart -> $binary)"
  ;;
security)
  max=${3:?max exposure, e.g. 2.0}
  cp "$unit" "$work/$name"
  report=$(systemd-analyze security --offline=true "$work/$name" 2>&1)
  score=$(sed -n 's/.*Overall exposure level for .*: \([0-9.]*\).*/\1/p' <<<"$report")
  [ -n "$score" ] || { echo "$report" >&2; die "no exposure score in the report"; }
  grep '✗' <<<"$report"
  # Exposure is printed with one decimal; compare in tenths (systemd's --threshold unit too).
  score10=$(awk -v s="$score" 'BEGIN { printf "%d", s * 10 + 0.5 }')
  max10=$(awk -v s="$max" 'BEGIN { printf "%d", s * 10 + 0.5 }')
  systemd-analyze security --offline=true --threshold="$max10" "$work/$name" >/dev/null 2>&1
  rc=$?
  echo "check-unit: exposure $score (limit $max), systemd-analyze --threshold=$max10 exit $rc"
  ((score10 <= max10)) || die "exposure $score exceeds $max"
  [ "$rc" -eq 0 ] || die "systemd-analyze security --threshold=$max10 exited $rc"
  ;;
*)
  die "unknown mode $mode"
  ;;
esac
