#!/usr/bin/env bash
# Installs every Debian 12 package afford needs to build, test and run (idempotent: installs only
# what is missing; run as root). Later issues add their packages to PACKAGES.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config git python3
  # DDS: Fast DDS 2.9 and its code generator (a Java tool); the tools for `fastdds shm clean` etc.
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # Libraries the runtime uses: YAML parameters, CLI, JSON output, formatting (docs/dependencies.md)
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev libeigen3-dev libzstd-dev
  # Recording (MCAP): zlib for the CRC-32 the format uses (zstd above compresses its chunks)
  zlib1g-dev
  # PNG output of map slices (stb_image_write)
  libstb-dev
  # Tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # The format check of the sources (ctest: format_check)
  clang-format
  # Robot models: URDF parsing (urdfdom); KDL only as the test oracle of the kinematics
  liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev liborocos-kdl-dev libkdl-parser-dev
  # Test oracle only: another vendor's DDS to prove that users' own DDS apps can subscribe
  cyclonedds-dev cyclonedds-tools
  # Tests that build their own hosts and mounts: network namespaces, private /dev/shm
  iproute2 util-linux procps
  # Packaging: CPack's .deb dependencies (dpkg-shlibdeps); `systemd-analyze verify` of the units
  # that `afford scenario install` writes
  dpkg-dev systemd
  # scripts/plot_fill.sh: the fill-level plot of reachability maps (Fig. 5)
  gnuplot-nox
  # Perception: PCL (point cloud files, voxel grid, outlier removal, range images; the benchmark's
  # baselines), Boost.Geometry (convex hulls)
  libpcl-dev libboost-dev
  # afford-viewer's page in a real browser: `afford snapshot` and the browser test (headless)
  chromium
  # Whole-body IK: Ipopt (with MUMPS)
  coinor-libipopt-dev
  # HAL: CAN tools; the QEMU VM of tools/vcan-vm that runs the SocketCAN tests where the kernel
  # has no AF_CAN
  can-utils qemu-system-x86 kmod cpio xz-utils
  # Statecharts: SCXML files are read with tinyxml2
  libtinyxml2-dev
  # The viewer: HTTP and WebSocket with Boost.Beast (in libboost-dev); its tests fetch its page
  curl
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The viewer's JavaScript comes from the npm registry (below): Debian's Node.js and npm, unless a
# Node.js with npm is there already (another vendor's nodejs package conflicts with Debian's npm).
command -v npm >/dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages are installed"
elif [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages: ${missing[*]}; run this script as root" >&2
  exit 1
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer's JavaScript, pinned by its package-lock.json, into components/viewer/web/node_modules
# (served from there; nothing is loaded from the internet at run time).
web=$(cd "$(dirname "$0")/.." && pwd)/components/viewer/web
if ! cmp -s "$web/package-lock.json" "$web/node_modules/.afford-installed-lock.json"; then
  echo "install-deps: npm ci in components/viewer/web"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error &&
    cp package-lock.json node_modules/.afford-installed-lock.json) ||
    echo "install-deps: npm ci failed (no npm registry here?): the viewer's Node.js tests will be skipped" >&2
fi
# The page's bundle (also rebuilt by the build when its sources change: components/viewer).
if [ -x "$web/node_modules/.bin/esbuild" ]; then
  (cd "$web" && npm run --silent build) || echo "install-deps: the viewer's page did not build" >&2
fi
