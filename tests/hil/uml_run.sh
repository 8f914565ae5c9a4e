#!/bin/sh
# uml_run.sh WORKDIR GUEST_SCRIPT [TIMEOUT_S]
# Boots Debian's user-mode Linux kernel (a real Linux 6.1 with CAN modules) with the host's root
# filesystem (hostfs) and a generated init script that loads can, can-raw, can-dev, vcan (and
# sch_tbf for queue tests), brings up lo and vcan0, runs GUEST_SCRIPT as `sh GUEST_SCRIPT
# WORKDIR` (output in WORKDIR/guest.log), writes its exit status to WORKDIR/guest.rc and powers
# off. Exits with the guest script's status; 77 (skipped) with the reason when UML cannot start
# here; 1 when the guest did not finish within TIMEOUT_S. Works with stdin closed (CI).
set -u
work=$1
script=$2
timeout_s=${3:-90}
kernel=${CFEAR_UML_KERNEL:-/usr/bin/linux.uml}
mem=${CFEAR_UML_MEM:-512M}

skip() { echo "SKIPPED: $*" >&2; exit 77; }

[ -x "$kernel" ] || skip "no user-mode Linux kernel at $kernel (apt-get install user-mode-linux)"
modroot=$(ls -d /usr/lib/uml/modules/*/kernel 2>/dev/null | head -n 1)
[ -n "$modroot" ] || skip "no UML kernel modules under /usr/lib/uml/modules"
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  [ -f "$modroot/$m" ] || skip "UML module $m is missing"
done
for tool in ip tc insmod candump cansend timeout; do
  command -v "$tool" >/dev/null 2>&1 || skip "$tool is not installed (iproute2, kmod, can-utils, coreutils)"
done

mkdir -p "$work" || exit 1
work=$(cd "$work" && pwd)
case "$script" in /*) ;; *) script=$(pwd)/$script ;; esac
rm -f "$work/booted" "$work/guest.rc" "$work/guest.log" "$work/console.log"

# PID 1 inside the guest; what it prints goes to the guest console (console.log).
{
  echo '#!/bin/sh'
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
  echo 'export HOME=/root'
  echo 'mount -t proc proc /proc'
  echo 'mount -t sysfs sysfs /sys'
  echo "echo booted > '$work/booted'"
  for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko \
           net/sched/sch_tbf.ko; do
    echo "insmod '$modroot/$m' || echo 'insmod $m failed'"
  done
  echo 'ip link set up lo'
  echo 'ip link add dev vcan0 type vcan && ip link set up vcan0'
  echo "cd '$work'"
  echo "sh '$script' '$work' > '$work/guest.log' 2>&1"
  echo "echo \$? > '$work/guest.rc.tmp'"
  echo "mv '$work/guest.rc.tmp' '$work/guest.rc'"
  echo 'sync'
  echo 'poweroff -f'
} > "$work/init.sh"
chmod +x "$work/init.sh"

timeout -k 5 "$timeout_s" "$kernel" mem="$mem" rootfstype=hostfs rootflags=/ rw \
  init="$work/init.sh" con=null con0=null,fd:1 </dev/null >"$work/console.log" 2>&1

if [ ! -f "$work/booted" ]; then
  skip "user-mode Linux did not boot: $(tail -n 5 "$work/console.log" | tr '\n' ' ')"
fi
if [ ! -f "$work/guest.rc" ]; then
  echo "FAILED: the guest script did not finish within ${timeout_s} s; end of its log:" >&2
  tail -n 30 "$work/guest.log" >&2
  exit 1
fi
exit "$(cat "$work/guest.rc")"
