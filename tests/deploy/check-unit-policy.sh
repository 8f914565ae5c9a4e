#!/usr/bin/env bash
# The unit's contract with the daemon and with the operator:
#  - the settings the daemon relies on (Type=notify, the watchdog, restart policy, exit 78, a
#    dedicated user, the hardening from the reference) are present with the right values;
#  - every hardening item systemd-analyze reports as NOT applied (✗) is explained in a comment,
#    and so are the real-time settings left out (RestrictRealtime, LimitRTPRIO, LimitMEMLOCK,
#    CAP_SYS_NICE, CAP_IPC_LOCK).
#   check-unit-policy.sh UNIT
set -uo pipefail
unit=${1:?unit}
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

settings=$(grep -v '^[[:space:]]*#' "$unit")
comments=$(grep '^[[:space:]]*#' "$unit")

for want in Type=notify Restart=on-failure RestartPreventExitStatus=78 User=cfeard Group=cfeard \
            NotifyAccess=main NoNewPrivileges=yes ProtectSystem=strict ProtectHome=yes PrivateTmp=yes \
            CapabilityBoundingSet= ProtectKernelTunables=yes ProtectKernelModules=yes \
            ProtectKernelLogs=yes ProtectProc=invisible LockPersonality=yes \
            MemoryDenyWriteExecute=yes SystemCallArchitectures=native DevicePolicy=closed \
            'DeviceAllow=char-gpiochip rw' \
            'RestrictAddressFamilies=AF_CAN AF_INET AF_INET6 AF_UNIX AF_NETLINK'; do
  grep -qxF "$want" <<<"$settings" || fail "missing setting: $want"
done
grep -qE '^WatchdogSec=[1-9][0-9]*s?$' <<<"$settings" || fail "WatchdogSec= must be a positive number of seconds"
grep -qE '^ExecStart=/usr/bin/cfeard ' <<<"$settings" || fail "ExecStart= must run /usr/bin/cfeard"

# Hardening not applied, per systemd-analyze: each directive name must appear in a comment.
while read -r item; do
  directive=${item%%=*}
  if ! grep -qF "$directive" <<<"$comments"; then
    fail "not applied and not explained in a comment: $item"
  else
    echo "explained: $item"
  fi
done < <(systemd-analyze security --offline=true "$unit" 2>/dev/null | sed -n 's/^✗ \([^ ]*\) .*/\1/p')

for rt in RestrictRealtime LimitRTPRIO LimitMEMLOCK CAP_SYS_NICE CAP_IPC_LOCK CAP_NET_ADMIN; do
  grep -qF "$rt" <<<"$comments" || fail "real-time/capability note missing: $rt"
done

((failures == 0)) || { echo "check-unit-policy: $failures problem(s)"; exit 1; }
echo "check-unit-policy: $unit meets the policy"
