#!/usr/bin/env bash
# Runs a test command inside the project's vcan VM (tools/vcan-vm): a real kernel with vcan0/vcan1.
# The source tree is shared into the guest (read-only) so that scenarios, scenes and robot models
# are there even for a clone under /tmp. Exit 77 (CTest: skipped) only where no VM can be had at all
# (no QEMU, no kernel package); a boot that fails twice, a hang or a crash in the guest fails (125).
#   run_in_vcan_vm.sh SOURCE_DIR BUILD_DIR COMMAND [ARGS...]
set -uo pipefail
src=$1 build=$2
shift 2
# The guest's clock is emulated (TCG): a whole test gets 8 minutes, its boot 90 s (boots took
# 5-12 s with the host's two cores loaded; the watchdog retries once).
export VCAN_VM_TIMEOUT=${VCAN_VM_TIMEOUT:-480}
exec bash "$src/tools/vcan-vm/run-in-vcan-vm.sh" --share "$src" "$build" "$@"
