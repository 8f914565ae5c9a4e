#!/usr/bin/env bash
# Shows that each check in check-unit.sh can fail: it feeds deliberately broken copies of the
# unit to check-unit.sh and expects a failure for each, and a pass for the real unit.
#   check-unit-guards.sh CHECK_UNIT_SH UNIT BINARY
set -uo pipefail
check=${1:?check-unit.sh}; unit=${2:?unit}; binary=${3:?binary}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
failures=0

expect() {  # expect pass|fail <description> <check-unit.sh args…>
  local want=$1 what=$2; shift 2
  if bash "$check" "$@" >"$work/log" 2>&1; then got=pass; else got=fail; fi
  if [ "$got" = "$want" ]; then
    echo "ok:   $what ($got)"
  else
    echo "FAIL: $what: expected $want, got $got"; sed 's/^/      /' "$work/log"
    failures=$((failures + 1))
  fi
}

variant() {  # variant <dir> <sed script>: a copy of the unit, same file name, edited
  mkdir -p "$work/$1"; sed "$2" "$unit" > "$work/$1/cfeard.service"; echo "$work/$1/cfeard.service"
}

expect pass "the real unit verifies" verify "$unit" "$binary"
expect pass "the real unit scores <= 2.0" security "$unit" 2.0

expect fail "unknown key (systemd only warns)" verify "$(variant typo 's/^WatchdogSec=/WatchdogSecs=/')" "$binary"
expect fail "unparsable value (systemd only warns)" verify "$(variant value 's/^Restart=on-failure/Restart=sometimes/')" "$binary"
expect fail "ExecStart binary missing" verify "$unit" "$work/no-such-cfeard"

# Without its hardening block the same service scores far above 2.0.
expect fail "unhardened unit scores > 2.0" security "$(variant soft '/^# --- Privileges/,/^RestrictRealtime=/d')" 2.0
# The comparison is tight: the real unit fails a limit 0.1 below its own score.
score=$(systemd-analyze security --offline=true "$unit" 2>/dev/null \
        | sed -n 's/.*Overall exposure level for .*: \([0-9.]*\).*/\1/p')
below=$(awk -v s="$score" 'BEGIN { printf "%.1f", s - 0.1 }')
expect fail "real unit ($score) against limit $below" security "$unit" "$below"

((failures == 0)) || { echo "check-unit-guards: $failures guard(s) did not trip"; exit 1; }
echo "check-unit-guards: every guard tripped"
