# Sourced by run-in-vcan-vm.sh: the guest image (an uncompressed kernel and a busybox initramfs
# with the CAN, vcan, 9p and virtio modules), built once from Debian's packages and cached.
#
# Why these pieces:
# - linux-image-amd64, not the cloud kernel: Debian's cloud kernel has no CAN modules.
# - The packages are downloaded and unpacked, never installed: installing a kernel pulls in
#   initramfs-tools, udev and systemd and writes /boot.
# - The ELF vmlinux inside the bzImage is unpacked here and booted directly (PVH entry): under
#   emulated CPUs the in-guest decompression costs seconds on every boot.

# The modules the guest loads, with their dependencies resolved by modprobe at build time.
readonly VM_MODULES="can can-raw can-bcm can-gw vcan vxcan 9p 9pnet_virtio virtio_console virtio_pci virtio_net"

vm_cache_root() {
  echo "${VCAN_VM_CACHE:-${XDG_CACHE_HOME:-${HOME:-/root}/.cache}/afford/vcan-vm}"
}

# vm_image SRC_DIR: prints the folder holding vmlinux and initramfs.cpio, building it first if the
# cache has none for this version of the image scripts. Build output goes to stderr.
vm_image() {
  local src=$1 cache key dir
  cache=$(vm_cache_root)
  key=$(cat "$src/image.sh" "$src/guest-init.sh" | sha256sum | cut -c1-12)
  dir=$cache/$key
  mkdir -p "$cache"
  # One build at a time (two tests may start together); the second finds the first's result.
  (
    flock 9
    [ -s "$dir/initramfs.cpio" ] || vm_build_image "$src" "$dir" >&2
  ) 9>"$cache/.lock" || return 1
  echo "$dir"
}

vm_need_tools() {
  local missing=()
  command -v depmod >/dev/null || missing+=(kmod)
  command -v cpio >/dev/null || missing+=(cpio)
  command -v xz >/dev/null || missing+=(xz-utils)
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "vcan-vm: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

vm_kernel_version() {
  if [ -n "${VCAN_VM_KVER:-}" ]; then echo "$VCAN_VM_KVER"; return; fi
  apt-cache show linux-image-amd64 >/dev/null 2>&1 || apt-get update -qq
  apt-cache depends linux-image-amd64 | sed -n 's/.*Depends: linux-image-\([0-9].*-amd64\)$/\1/p' | head -n 1
}

# vm_unpack_vmlinux BZIMAGE OUT: the xz stream inside a bzImage is the ELF kernel.
vm_unpack_vmlinux() {
  local offset
  offset=$(LC_ALL=C grep -obUaP '\xfd7zXZ\x00' "$1" | head -n 1 | cut -d: -f1)
  [ -n "$offset" ] || { echo "vcan-vm: no xz stream in $1"; return 1; }
  tail -c +$((offset + 1)) "$1" | xz -dcq --single-stream > "$2" 2>/dev/null || [ -s "$2" ]
}

# vm_build_initramfs KERNEL_ROOT KVER SRC_DIR OUT_CPIO BUSYBOX
vm_build_initramfs() {
  local kroot=$1 kver=$2 src=$3 out=$4 busybox=$5 root applet
  root=$(mktemp -d)
  mkdir -p "$root"/{bin,lib/modules,proc,sys,dev,mnt/root,mnt/host,mnt/stage,ctl}
  cp "$busybox" "$root/bin/busybox"
  for applet in $("$root/bin/busybox" --list); do
    [ "$applet" = busybox ] || ln -s busybox "$root/bin/$applet"
  done
  # modprobe prints "insmod PATH" for each module and its dependencies, in load order.
  # shellcheck disable=SC2086
  modprobe -d "$kroot" -S "$kver" --show-depends -a $VM_MODULES |
    awk '$1 == "insmod" && !seen[$2]++ {print $2}' | while read -r module; do
      cp "$module" "$root/lib/modules/"
      basename "$module"
    done > "$root/modules"
  cp "$src/guest-init.sh" "$root/init"
  chmod +x "$root/init"
  (cd "$root" && find . | cpio -o -H newc --quiet) > "$out"
  rm -rf "$root"
}

vm_build_image() {
  local src=$1 dir=$2 work rc=0
  echo "vcan-vm: preparing the guest image (once) in $dir"
  vm_need_tools || return 1
  work=$(mktemp -d)
  vm_build_image_in "$src" "$work" || rc=$?
  if [ "$rc" -eq 0 ]; then
    # Older images (other script versions) go: each is ~70 MB.
    rm -rf "$(dirname "$dir")"/*/
    mv "$work/image" "$dir"
  fi
  rm -rf "$work"
  return "$rc"
}

vm_build_image_in() {
  local src=$1 work=$2 kver
  kver=$(vm_kernel_version)
  [ -n "$kver" ] || { echo "vcan-vm: apt-cache knows no linux-image-amd64"; return 1; }
  (cd "$work" && apt-get download -qq -o APT::Sandbox::User=root "linux-image-$kver" busybox-static) ||
    { echo "vcan-vm: apt-get download linux-image-$kver busybox-static failed"; return 1; }
  dpkg-deb -x "$work"/linux-image-*.deb "$work/kernel"
  dpkg-deb -x "$work"/busybox-static_*.deb "$work/busybox"
  depmod -b "$work/kernel" "$kver"
  mkdir -p "$work/image"
  vm_unpack_vmlinux "$work/kernel/boot/vmlinuz-$kver" "$work/image/vmlinux" || return 1
  vm_build_initramfs "$work/kernel" "$kver" "$src" "$work/image/initramfs.cpio" "$work/busybox/bin/busybox"
  echo "$kver" > "$work/image/kernel-version"
  echo "vcan-vm: guest image ready: Linux $kver"
}
