#!/usr/bin/env bash
# Every [Section] Key= in the example .network files is a key this machine's systemd-networkd
# knows (its parser's key table is compiled into the binary as "Section.Key"), and the CAN
# example sets what docs/can-bringup.md promises: BitRate= and RestartSec=.
#   check-networkd-example.sh FILE.network…
set -uo pipefail
networkd=/lib/systemd/systemd-networkd
[ -x "$networkd" ] || { echo "SKIP: $networkd not installed"; exit 77; }
known=$(strings "$networkd" | grep -E '^[A-Z][A-Za-z]+\.[A-Z][A-Za-z0-9]+$' | sort -u)
failures=0
for f in "$@"; do
  name=$(basename "$f")
  section=""
  while IFS= read -r line; do
    line=${line%%#*}; line=$(xargs <<<"$line")
    [ -z "$line" ] && continue
    if [[ $line =~ ^\[([A-Za-z]+)\]$ ]]; then section=${BASH_REMATCH[1]}; continue; fi
    key=${line%%=*}
    if grep -qxF "$section.$key" <<<"$known"; then
      echo "ok:   $name: [$section] $key="
    else
      echo "FAIL: $name: [$section] $key= is not a systemd-networkd key"; failures=$((failures + 1))
    fi
  done <"$f"
  for need in BitRate RestartSec; do
    grep -qE "^$need=" "$f" || { echo "FAIL: $name does not set $need="; failures=$((failures + 1)); }
  done
done
((failures == 0))
