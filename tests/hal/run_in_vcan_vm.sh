#!/usr/bin/env bash
# Runs a test command inside the vcan VM (../shared/tools/vcan-vm): a real kernel with vcan0/vcan1.
# Exit 77 (CTest: skipped) only where the VM cannot start; a test that fails inside it fails here.
#   run_in_vcan_vm.sh VM_DIR BUILD_DIR COMMAND [ARGS...]
set -uo pipefail
vm_dir=$1 build=$2
shift 2
vm="$vm_dir/run-in-vcan-vm.sh"
if [ ! -x "$vm" ] && [ ! -f "$vm" ]; then
  echo "SKIPPED: $vm not found: SocketCAN tests need the vcan VM (../shared/tools/vcan-vm)"
  exit 77
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# The guest's clock is emulated (TCG): allow it 8 minutes.
VCAN_VM_TIMEOUT=${VCAN_VM_TIMEOUT:-480} bash "$vm" "$build" "$@" 2>&1 | tee "$log"
rc=${PIPESTATUS[0]}
if [ "$rc" -eq 125 ] && ! grep -q '^\[==========\] Running' "$log"; then
  echo "SKIPPED: the vcan VM could not start (exit 125, output above)"
  exit 77
fi
exit "$rc"
