#!/usr/bin/env bash
# ctest readme_test: the README's "Using it" block run line by line (readme_test.py says how and
# what each line must do), on a DDS domain of its own in a private /dev/shm, with the scenarios'
# maps cached in the build folder as the other scenario tests have them.
#   readme_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
source "$(dirname "$0")/lib.sh"
require_mount_namespace
claim_domain
cache=$build/test-data/cache
mkdir -p "$cache" "$LOGDIR/work"
in_private_shm 4g "$src" "$build" "$LOGDIR/work" "$cache" <<'INNER'
set -euo pipefail
export XDG_CACHE_HOME=$4
exec python3 "$1/tests/e2e/readme_test.py" "$1" "$2" "$3"
INNER
