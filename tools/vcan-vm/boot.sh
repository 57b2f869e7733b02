# Sourced by run-in-vcan-vm.sh: one boot of the guest with its watchdog.

# vm_boot_and_run's status when the guest did not start the command in time (the caller retries).
readonly VM_NOT_STARTED=200
# Lines of the guest's output and of its kernel console shown with a failure.
readonly VM_REPORT_LINES=30

vm_ctl= vm_qemu_pid= vm_tail_pid=
vm_stop() {
  [ -z "$vm_qemu_pid" ] || kill -KILL "$vm_qemu_pid" 2>/dev/null || :
  [ -z "$vm_qemu_pid" ] || wait "$vm_qemu_pid" 2>/dev/null || :
  [ -z "$vm_tail_pid" ] || kill "$vm_tail_pid" 2>/dev/null || :
  [ -z "$vm_ctl" ] || rm -rf "$vm_ctl"
  vm_ctl= vm_qemu_pid= vm_tail_pid=
}
trap vm_stop EXIT
trap 'exit 130' INT TERM HUP

vm_report() {  # vm_report WHAT: a failure with the guest's last output and its console
  echo "vcan-vm: FAILED: $1" >&2
  if [ -s "$vm_ctl/out.log" ]; then
    echo "vcan-vm: the command's last output:" >&2
    tail -n "$VM_REPORT_LINES" "$vm_ctl/out.log" | sed 's/^/  | /' >&2
  fi
  local oops
  oops=$(grep -m1 -E 'Kernel panic|BUG:|Oops:' "$vm_ctl/console.log" 2>/dev/null) &&
    echo "vcan-vm: the guest's kernel: $oops" >&2
  echo "vcan-vm: the guest's console (last $VM_REPORT_LINES lines):" >&2
  tail -n "$VM_REPORT_LINES" "$vm_ctl/console.log" 2>/dev/null | sed 's/^/  > /' >&2 || :
  [ ! -s "$vm_ctl/qemu.log" ] || sed 's/^/  qemu: /' "$vm_ctl/qemu.log" >&2
  [ -z "${VCAN_VM_CONSOLE:-}" ] || cp "$vm_ctl/console.log" "$VCAN_VM_CONSOLE" 2>/dev/null || :
}

vm_write_ctl() {  # vm_write_ctl HOSTDIR SHARE... -- COMMAND...: the guest's instructions
  local dir=$1 fault=${VCAN_VM_FAULT:-}
  shift
  printf '%s\n' "$dir" > "$vm_ctl/dir"
  : > "$vm_ctl/shares"
  while [ "$1" != -- ]; do printf '%s\n' "$1" >> "$vm_ctl/shares"; shift; done
  shift
  printf '%s\n' "$fault" > "$vm_ctl/fault"
  printf '%s\n' "${VCAN_VM_NET_CIDR:-}" > "$vm_ctl/net"
  {
    # The host's settings the command needs in the guest too: the sanitizers' options (without
    # them a sanitized build reports the libraries' own known faults there), the tests' time scale.
    local v
    for v in ${VCAN_VM_PASS_ENV:-ASAN_OPTIONS UBSAN_OPTIONS AFFORD_TEST_TIME_SCALE}; do
      [ -z "${!v+set}" ] || printf 'export %s=%q\n' "$v" "${!v}"
    done
    printf 'cd %q || { echo "vcan-vm: no folder %q in the guest"; exit 126; }\n' "$dir" "$dir"
    echo 'echo started > /run/vcan-vm/started'
    [ "$fault" != panic ] || echo 'echo "vcan-vm: fault injected: kernel panic"; echo c > /proc/sysrq-trigger'
    printf 'exec'
    printf ' %q' "$@"
    echo
  } > "$vm_ctl/cmd"
}

vm_qemu_start() {  # vm_qemu_start IMAGE_DIR HOSTDIR
  local image=$1 dir=$2 accel=tcg,thread=multi cpu=max
  # Real KVM only where the CPU shows VT-x/AMD-V: a paravirtual /dev/kvm without them cannot run a
  # stock kernel (it stalls in early boot), so such hosts use TCG, the emulated CPUs.
  if [ -w /dev/kvm ] && grep -qwE 'vmx|svm' /proc/cpuinfo; then accel=kvm cpu=host; fi
  local p9=security_model=none net=()
  # --net: a virtio NIC on the caller's tap device (no QEMU scripts: the caller configured it).
  [ -z "${VCAN_VM_NET_TAP:-}" ] || net=(-netdev "tap,id=net0,ifname=$VCAN_VM_NET_TAP,script=no,downscript=no"
                                      -device virtio-net-pci,netdev=net0)
  qemu-system-x86_64 -M pc -accel "${VCAN_VM_ACCEL:-$accel}" -cpu "$cpu" \
    -smp "${VCAN_VM_SMP:-2}" -m "${VCAN_VM_MEM:-1024}" -nodefaults -no-user-config -display none \
    -no-reboot -serial "file:$vm_ctl/console.log" -kernel "$image/vmlinux" \
    -initrd "$image/initramfs.cpio" -append "console=ttyS0 quiet panic=-1 ${VCAN_VM_APPEND:-}" \
    -device virtio-serial-pci -chardev "file,id=out,path=$vm_ctl/out.log" \
    -device virtserialport,chardev=out,name=out \
    -fsdev "local,id=hostroot,path=/,$p9,readonly=on,multidevs=remap" \
    -device virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot \
    -fsdev "local,id=work,path=$dir,$p9" -device virtio-9p-pci,fsdev=work,mount_tag=work \
    -fsdev "local,id=ctl,path=$vm_ctl,$p9" -device virtio-9p-pci,fsdev=ctl,mount_tag=ctl "${net[@]}" \
    < /dev/null > "$vm_ctl/qemu.log" 2>&1 &
  vm_qemu_pid=$!
  : > "$vm_ctl/out.log"
  tail -n +1 -s 0.2 -f --pid="$vm_qemu_pid" "$vm_ctl/out.log" &
  vm_tail_pid=$!
}

vm_alive() { kill -0 "$vm_qemu_pid" 2>/dev/null; }

# vm_wait_for FILE SECONDS: 0 once FILE exists, 1 when the guest ended first, 2 on timeout.
vm_wait_for() {
  local deadline=$((SECONDS + $2))
  while [ ! -e "$vm_ctl/$1" ]; do
    vm_alive || { [ -e "$vm_ctl/$1" ] && return 0; return 1; }
    [ "$SECONDS" -lt "$deadline" ] || return 2
    sleep 0.2
  done
}

vm_watch_boot() {  # vm_watch_boot SECONDS: 0 once the command started, else VM_NOT_STARTED
  local started=$SECONDS rc=0
  vm_wait_for booted "$1" || rc=$?
  if [ "$rc" -eq 0 ]; then vm_wait_for started $(($1 - (SECONDS - started))) || rc=$?; fi
  [ "$rc" -ne 0 ] || { echo "vcan-vm: guest booted, command started after $((SECONDS - started)) s" >&2; return 0; }
  local stage="did not report its boot"
  [ ! -e "$vm_ctl/booted" ] || stage="booted but did not start the command"
  [ ! -s "$vm_ctl/guest-error" ] || stage="booted but could not set up: $(cat "$vm_ctl/guest-error")"
  if [ "$rc" -eq 2 ]; then vm_report "the guest $stage within $1 s (boot watchdog)"
  else vm_report "the guest $stage; QEMU ended"; fi
  return "$VM_NOT_STARTED"
}

vm_watch_run() {  # vm_watch_run SECONDS: the command's status, or 125 on a hang or a crash
  local rc=0
  vm_wait_for rc "$1" || rc=$?
  if [ "$rc" -eq 2 ]; then
    vm_report "the command ran past VCAN_VM_TIMEOUT=$1 s inside the guest (hang): stopped"
    return 125
  fi
  wait "$vm_qemu_pid" 2>/dev/null || :
  wait "$vm_tail_pid" 2>/dev/null || :
  vm_qemu_pid= vm_tail_pid=
  if [ ! -s "$vm_ctl/rc" ]; then
    vm_report "the guest ended without the command's exit status (a crash inside the guest)"
    return 125
  fi
  return "$(cat "$vm_ctl/rc")"
}

# vm_boot_and_run IMAGE BOOT_TIMEOUT RUN_TIMEOUT HOSTDIR [SHARE...] -- COMMAND...
vm_boot_and_run() {
  local image=$1 boot_timeout=$2 run_timeout=$3 rc=0
  shift 3
  vm_ctl=$(mktemp -d)
  vm_write_ctl "$@"
  vm_qemu_start "$image" "$1"
  vm_watch_boot "$boot_timeout" || rc=$?
  [ "$rc" -ne 0 ] || vm_watch_run "$run_timeout" || rc=$?
  vm_stop
  return "$rc"
}
