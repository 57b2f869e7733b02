#!/usr/bin/env bash
# run-in-vcan-vm.sh [--share DIR]... [--net TAP CIDR] HOSTDIR COMMAND [ARGS...]
# run-in-vcan-vm.sh --prepare      (only makes the cached guest image: for callers that then boot
#                                   it where apt-get has no network, e.g. in a network namespace)
#
# Runs COMMAND under a real Linux kernel with SocketCAN (vcan0, vcan1 up), for hosts whose kernel
# has no AF_CAN: boots a throwaway QEMU VM with Debian 12's stock kernel (downloaded once with
# apt-get and cached), uses the host's / read-only as the guest's root, mounts HOSTDIR read-write at
# its own path and runs COMMAND there as root. Exit status: COMMAND's; 125 when the VM failed (no
# boot twice, the command hung past VCAN_VM_TIMEOUT, the guest crashed); 77 only when no VM can be
# had at all (no QEMU, no kernel package). docs/testing.md tells the whole story.
#
# The guest's /tmp, /run and /dev/shm are empty tmpfs; HOSTDIR and every --share DIR (read-only)
# are visible at their own paths even when they lie under /tmp (a clone in a temporary folder).
#
# The guest has no network unless --net TAP CIDR gives it one: a virtio NIC on the host's tap device
# TAP (made by the caller, e.g. inside a network namespace of its own, so that nothing the guest
# sends can leave that namespace), eth0 in the guest with the address CIDR (e.g. 10.0.0.2/24). The
# guest is then a second PC on that link (tests/statecharts/swing_door_vm_test.sh).
set -euo pipefail
usage() { echo "usage: $0 [--share DIR]... [--net TAP CIDR] HOSTDIR COMMAND [ARGS...]" >&2; exit 2; }
shares=()
VCAN_VM_NET_TAP= VCAN_VM_NET_CIDR= prepare_only=
while [ $# -gt 0 ]; do
  case "$1" in
    --share)
      [ $# -ge 2 ] && [ -d "$2" ] || usage
      shares+=("$(realpath "$2")")
      shift 2 ;;
    --net)
      [ $# -ge 3 ] || usage
      [ -e "/sys/class/net/$2" ] || { echo "vcan-vm: --net: no network device '$2' here" >&2; exit 2; }
      [[ "$3" =~ ^[0-9.]+/[0-9]+$ ]] || { echo "vcan-vm: --net: '$3' is not an IPv4 CIDR" >&2; exit 2; }
      VCAN_VM_NET_TAP=$2 VCAN_VM_NET_CIDR=$3
      shift 3 ;;
    --prepare) prepare_only=1; shift ;;
    *) break ;;
  esac
done
hostdir=
if [ -z "$prepare_only" ]; then
  [ $# -ge 2 ] && [ -d "$1" ] || usage
  hostdir=$(realpath "$1")
  shift
fi
case "$hostdir ${shares[*]} ${TMPDIR:-}" in
  *,*) echo "vcan-vm: no commas in HOSTDIR, --share or TMPDIR (QEMU option strings)" >&2; exit 2 ;;
esac

here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=tools/vcan-vm/image.sh
source "$here/image.sh"
# shellcheck source=tools/vcan-vm/boot.sh
source "$here/boot.sh"

skip() { echo "SKIPPED: no vcan VM can be had here: $*"; exit 77; }

command -v qemu-system-x86_64 >/dev/null || skip "qemu-system-x86_64 is not installed (apt-get install qemu-system-x86)"
image_dir=$(vm_image "$here") || skip "the guest kernel could not be prepared (output above)"
if [ -n "$prepare_only" ]; then echo "vcan-vm: guest image in $image_dir"; exit 0; fi

boot_timeout=${VCAN_VM_BOOT_TIMEOUT:-90}
run_timeout=${VCAN_VM_TIMEOUT:-1800}
for attempt in 1 2; do
  set +e
  vm_boot_and_run "$image_dir" "$boot_timeout" "$run_timeout" "$hostdir" "${shares[@]+"${shares[@]}"}" -- "$@"
  rc=$?
  set -e
  [ "$rc" -eq "$VM_NOT_STARTED" ] || exit "$rc"
  if [ "$attempt" -eq 1 ]; then
    echo "vcan-vm: retrying the boot once" >&2
  fi
done
echo "vcan-vm: FAILED: the guest did not start the command in two boots of ${boot_timeout} s each" >&2
exit 125
