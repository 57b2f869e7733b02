#!/usr/bin/env bash
# ctest vcan_vm_watchdog_test: the vcan VM (tools/vcan-vm) fails loudly instead of hanging or
# skipping: the command's status passes through, a folder under /tmp is visible in the guest when
# shared, and with injected faults a guest that never starts the command fails within the boot
# watchdog's bound (two boots), a hung command fails at VCAN_VM_TIMEOUT with its last output, and a
# kernel panic fails with the console. Exit 77 only when no VM can be had at all.
#   vcan_vm_watchdog_test.sh SOURCE_DIR
set -uo pipefail
vm="$1/tools/vcan-vm/run-in-vcan-vm.sh"
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d /tmp/afford-vm-test.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
echo "seen in the guest" > "$tmp/marker"

run() {  # run NAME ENV... -- COMMAND...: the tool's exit status in $rc, output in $tmp/NAME, seconds in $took
  local name=$1 env=()
  shift
  while [ "$1" != -- ]; do env+=("$1"); shift; done
  shift
  local t0=$SECONDS
  env "${env[@]+"${env[@]}"}" bash "$vm" --share "$tmp" "$tmp" "$@" > "$tmp/$name" 2>&1
  rc=$? took=$((SECONDS - t0))
  echo "--- $name: exit $rc after $took s"
  sed 's/^/  /' "$tmp/$name" | tail -n 12
}

run plain -- bash -c 'cat '"$tmp"'/marker; ip -br link show vcan0; exit 3'
[ "$rc" -ne 77 ] || { echo "SKIPPED: $(grep -m1 SKIPPED "$tmp/plain")"; exit 77; }
[ "$rc" -eq 3 ] || fail "the command's exit status 3 came back as $rc"
grep -q "seen in the guest" "$tmp/plain" || fail "a shared folder under /tmp is not visible in the guest"
grep -q "vcan0.*UP" "$tmp/plain" || fail "vcan0 is not up in the guest"

# A guest that never starts the command: two boots of the watchdog's bound, then a failure (125).
boot=30
run never VCAN_VM_FAULT=never-start VCAN_VM_BOOT_TIMEOUT=$boot -- true
[ "$rc" -eq 125 ] || fail "a command that never starts: exit $rc, expected 125 (failure, not skipped)"
grep -q "did not start the command within $boot s (boot watchdog)" "$tmp/never" || fail "no watchdog report"
grep -q "retrying the boot once" "$tmp/never" || fail "the boot was not retried"
# Two watchdog periods plus QEMU's start and stop each (a few seconds; 20 s of slack for a loaded host).
[ "$took" -le $((2 * boot + 40)) ] || fail "the watchdog took $took s, bound $((2 * boot + 40)) s"

run hang VCAN_VM_TIMEOUT=20 -- bash -c 'echo about to hang; sleep 600'
[ "$rc" -eq 125 ] || fail "a hung command: exit $rc, expected 125"
grep -q "ran past VCAN_VM_TIMEOUT=20 s" "$tmp/hang" || fail "no hang report"
grep -q "| about to hang" "$tmp/hang" || fail "the hang report lacks the command's last output"

run panic VCAN_VM_FAULT=panic -- true
[ "$rc" -eq 125 ] || fail "a kernel panic: exit $rc, expected 125"
grep -q "without the command's exit status (a crash" "$tmp/panic" || fail "no crash report"
grep -q "the guest.s kernel: .*Kernel panic" "$tmp/panic" || fail "the crash report lacks the console"
echo "1 passed, 0 failed"
