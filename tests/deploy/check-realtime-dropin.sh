#!/usr/bin/env bash
# The real-time drop-in (docs/examples/cfeard-realtime.conf) applied to the unit: still verifies
# cleanly, still scores <= 2.0, and really lifts RestrictRealtime and sets both limits.
# systemd merges a drop-in by reading it after the unit, so appending it gives the same result
# for offline checks (no systemd instance is needed to load the .d directory).
#   check-realtime-dropin.sh CHECK_UNIT_SH UNIT DROPIN BINARY
set -uo pipefail
check=${1:?}; unit=${2:?}; dropin=${3:?}; binary=${4:?}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cat "$unit" "$dropin" >"$work/cfeard.service"
bash "$check" verify "$work/cfeard.service" "$binary" || exit 1
bash "$check" security "$work/cfeard.service" 2.0 || exit 1
report=$(systemd-analyze security --offline=true "$work/cfeard.service" 2>/dev/null)
grep -q '^✗ RestrictRealtime=' <<<"$report" || { echo "FAIL: drop-in did not lift RestrictRealtime"; exit 1; }
for want in 'LimitRTPRIO=[1-9]' 'LimitMEMLOCK=infinity' 'RestrictRealtime=no'; do
  grep -qE "^$want" "$dropin" || { echo "FAIL: drop-in lacks $want"; exit 1; }
done
echo "check-realtime-dropin: unit + drop-in verify clean and score <= 2.0"
