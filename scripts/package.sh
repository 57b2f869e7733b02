#!/usr/bin/env bash
# Builds afford and its Debian packages: build/packages/afford_<version>_amd64.deb (executables and
# the shipped data) and afford-dev_<version>_amd64.deb (headers, static libraries, CMake package).
# Install them on a robot PC with: apt-get install ./afford_*.deb (docs/install.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
(cd build && cpack -G DEB -B "$PWD/packages")
ls -l build/packages/*.deb
