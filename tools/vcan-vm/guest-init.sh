#!/bin/sh
# PID 1 of the vcan VM (busybox sh, inside the initramfs). Loads CAN and vcan, mounts the host's /
# read-only as the root to chroot into, and runs the host's command. It talks to the host through
# the 9p "ctl" folder: it writes ctl/booted once it runs and the command writes ctl/started before it
# execs (the host's boot watchdog waits for both), ctl/rc holds the command's exit status.
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for module in $(cat /modules); do
  insmod "/lib/modules/$module" || echo "vcan-vm: insmod $module failed"
done
ip link set lo up
for i in 0 1; do ip link add dev "vcan$i" type vcan && ip link set "vcan$i" up; done

p9=trans=virtio,version=9p2000.L,msize=262144
mount -t 9p -o "$p9" ctl /ctl || { echo "vcan-vm: the control folder did not mount"; poweroff -f; }
echo booted > /ctl/booted

fail() {
  echo "vcan-vm: $*"
  echo "$*" > /ctl/guest-error
  sync
  poweroff -f
}

# --net: eth0 (the virtio NIC on the host's tap) with the host's address for the guest.
cidr=$(cat /ctl/net 2>/dev/null)
if [ -n "$cidr" ]; then
  ip link set eth0 up && ip addr add "$cidr" dev eth0 || fail "--net: eth0 did not take $cidr"
fi

R=/mnt/root
mount -t 9p -o "$p9,ro,cache=loose" hostroot "$R" || fail "the host's / did not mount"
# A second view of the host's / without the tmpfs mounted over its /tmp below: the shared folders
# are bound from it, so that a clone under /tmp stays visible in the guest.
mount --bind "$R" /mnt/host || fail "bind of the host's / failed"
for fs in "proc proc /proc" "sysfs sys /sys" "devtmpfs dev /dev" "tmpfs tmp /tmp" "tmpfs run /run"; do
  set -- $fs
  mount -t "$1" "$2" "$R$3" || fail "mount of $3 failed"
done
mkdir -p "$R/dev/shm" "$R/run/vcan-vm"
mount -t tmpfs shm "$R/dev/shm" || fail "mount of /dev/shm failed"
mount --bind /ctl "$R/run/vcan-vm" || fail "bind of the control folder failed"
while read -r share; do
  [ -n "$share" ] || continue
  mkdir -p "$R$share" && mount --bind "/mnt/host$share" "$R$share" || fail "--share $share: bind failed"
done < /ctl/shares
work=$(cat /ctl/dir)
mkdir -p "$R$work" && mount -t 9p -o "$p9" work "$R$work" || fail "HOSTDIR $work did not mount"

# Fault injection for the watchdog's own test (tests/hal/vcan_vm_watchdog_test.sh).
fault=$(cat /ctl/fault 2>/dev/null)
if [ "$fault" = never-start ]; then
  echo "vcan-vm: fault injected: the command is never started"
  while :; do sleep 60; done
fi

# The command's output port (virtio serial, named "out" by the host).
out=
for i in $(seq 100); do
  out=$(grep -l '^out$' /sys/class/virtio-ports/*/name 2>/dev/null) && break
  sleep 0.05
done
[ -n "$out" ] || fail "no output port"
out=/dev/$(basename "$(dirname "$out")")

chroot "$R" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 VCAN_VM=1 \
  PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  /bin/bash /run/vcan-vm/cmd < /dev/null > "$out" 2>&1
echo $? > /ctl/rc
sync
poweroff -f
