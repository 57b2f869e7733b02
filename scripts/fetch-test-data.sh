#!/usr/bin/env bash
# Gets the real third-party test data (tests/data/manifest.tsv: depth-sensor scans and humanoid
# URDFs, each from its public source at a pinned commit) into a folder and checks every SHA-256.
# The tests read the folder from AFFORD_TEST_DATA; without it they skip what needs the data.
#
#   bash scripts/fetch-test-data.sh [DIR]              # download what is missing or wrong
#   bash scripts/fetch-test-data.sh --from SRC [DIR]   # copy from a local folder instead (offline)
#   bash scripts/fetch-test-data.sh --verify [DIR]     # only check; exit 1 naming what is wrong
#
# DIR defaults to $AFFORD_TEST_DATA, else ~/.cache/afford/test-data. Nothing is changed for a file
# whose checksum is right; a download that fails or does not match leaves no file behind.
set -euo pipefail
cd "$(dirname "$0")/.."
manifest=tests/data/manifest.tsv
mode=fetch from=
while [ $# -gt 0 ]; do
  case $1 in
    --verify) mode=verify; shift ;;
    --from) [ $# -ge 2 ] || { echo "fetch-test-data: --from needs a folder" >&2; exit 64; }
            mode=copy from=$2; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fetch-test-data: unknown option $1 (see --help)" >&2; exit 64 ;;
    *) break ;;
  esac
done
dest=$(realpath -m "${1:-${AFFORD_TEST_DATA:-${XDG_CACHE_HOME:-$HOME/.cache}/afford/test-data}}")
# Seconds one download may take (the largest file is 3.5 MB).
readonly DOWNLOAD_TIMEOUT_S=120

sha_ok() { [ -f "$1" ] && [ "$(sha256sum "$1" | cut -d' ' -f1)" = "$2" ]; }

download() {  # download URL OUT
  if command -v curl >/dev/null; then
    curl -fsSL --max-time "$DOWNLOAD_TIMEOUT_S" --retry 2 -o "$2" "$1"
  else
    python3 - "$1" "$2" "$DOWNLOAD_TIMEOUT_S" <<'PY'
import sys, urllib.request
with urllib.request.urlopen(sys.argv[1], timeout=float(sys.argv[3])) as r, open(sys.argv[2], "wb") as f:
    f.write(r.read())
PY
  fi
}

obtain() {  # obtain FILE REPO COMMIT PATH SHA: puts FILE into $dest, checked; 1 on failure
  local file=$1 repo=$2 commit=$3 path=$4 sha=$5 part
  mkdir -p "$(dirname "$dest/$file")"
  part=$(mktemp "$dest/.part.XXXXXX")
  if [ "$mode" = copy ]; then
    cp "$from/$file" "$part" 2>/dev/null || { rm -f "$part"; echo "missing in $from"; return 1; }
  else
    download "https://raw.githubusercontent.com/$repo/$commit/$path" "$part" 2>/dev/null ||
      { rm -f "$part"; echo "download from $repo@${commit:0:12} failed"; return 1; }
  fi
  sha_ok "$part" "$sha" || { rm -f "$part"; echo "SHA-256 does not match the manifest"; return 1; }
  chmod 644 "$part"
  mv "$part" "$dest/$file"
}

[ "$mode" = verify ] || mkdir -p "$dest"
ok=0 bad=()
while IFS=$'\t' read -r file repo commit path licence sha bytes; do
  case $file in '#'*|'') continue ;; esac
  if sha_ok "$dest/$file" "$sha"; then ok=$((ok + 1)); continue; fi
  if [ "$mode" = verify ]; then
    if [ -f "$dest/$file" ]; then why="SHA-256 does not match the manifest"; else why="missing"; fi
    bad+=("$file: $why")
    continue
  fi
  echo "fetch-test-data: $file ($bytes bytes, $licence) from $repo"
  if why=$(obtain "$file" "$repo" "$commit" "$path" "$sha"); then ok=$((ok + 1)); else bad+=("$file: $why"); fi
done < "$manifest"

total=$((ok + ${#bad[@]}))
if [ ${#bad[@]} -gt 0 ]; then
  echo "fetch-test-data: $dest: ${#bad[@]} of $total files are not right:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "fetch-test-data: $dest: all $total files match tests/data/manifest.tsv"
echo "export AFFORD_TEST_DATA=$dest"
