#!/usr/bin/env bash
# ctest test_data_manifest_test: tests/data/manifest.tsv is well formed and names every real-data
# file a test asks for; scripts/fetch-test-data.sh refuses a wrong or missing file by name and leaves
# nothing half-written; with AFFORD_TEST_DATA set, that folder matches the manifest.
#   test_data_manifest_test.sh SOURCE_DIR
set -uo pipefail
src=$1
fetch="$src/scripts/fetch-test-data.sh"
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

python3 - "$src" <<'PY' || exit 1
import pathlib, re, sys
src = pathlib.Path(sys.argv[1])
rows = [l.rstrip("\n").split("\t") for l in open(src / "tests/data/manifest.tsv") if l.strip() and not l.startswith("#")]
files = set()
for r in rows:
    assert len(r) == 7, f"manifest: {r[0]}: {len(r)} columns, expected 7"
    f, repo, commit, path, licence, sha, size = r
    assert re.fullmatch(r"[0-9a-f]{40}", commit), f"manifest: {f}: commit {commit!r}"
    assert re.fullmatch(r"[0-9a-f]{64}", sha), f"manifest: {f}: sha256 {sha!r}"
    assert re.fullmatch(r"[\w.-]+/[\w.-]+", repo) and licence and int(size) > 0, f"manifest: {f}"
    assert f not in files, f"manifest: {f} twice"
    files.add(f)
# Every file a test or benchmark asks for by name is in the manifest.
asked = set()
for p in list((src / "tests").rglob("*")) + list((src / "bench").rglob("*")):
    if p.suffix in (".cpp", ".sh") and p.is_file():
        text = p.read_text(errors="replace")
        asked |= set(re.findall(r'"((?:pointclouds|robots)/[\w.]+)"', text))
        asked |= set(re.findall(r'test_data ((?:pointclouds|robots)/[\w.]+)', text))
        asked |= {"pointclouds/" + n for n in re.findall(r'SCAN_OR_SKIP\(\w+, "([\w.]+)"', text)}
missing = sorted(asked - files)
assert not missing, f"asked for by tests but not in the manifest: {missing}"
assert len(asked) >= 10, f"the scan found only {sorted(asked)}"
print(f"manifest: {len(files)} files, {len(asked)} asked for by the tests")
PY

# An empty folder: every file named as missing, exit 1.
out=$(bash "$fetch" --verify "$tmp/empty" 2>&1) && fail "--verify of an empty folder passed"
echo "$out" | grep -q "robots/jvrc1.urdf: missing" || fail "--verify does not name the missing file: $out"

# A source with one file whose bytes differ: refused by name, nothing left in the destination.
mkdir -p "$tmp/bad/robots"
echo "<robot/>" > "$tmp/bad/robots/jvrc1.urdf"
out=$(bash "$fetch" --from "$tmp/bad" "$tmp/dest" 2>&1) && fail "--from a wrong copy passed"
echo "$out" | grep -q "robots/jvrc1.urdf: SHA-256 does not match the manifest" || fail "no checksum error: $out"
[ -z "$(find "$tmp/dest" -type f)" ] || fail "files left behind: $(find "$tmp/dest" -type f)"

if [ -n "${AFFORD_TEST_DATA:-}" ]; then
  bash "$fetch" --verify "$AFFORD_TEST_DATA" || fail "AFFORD_TEST_DATA=$AFFORD_TEST_DATA does not match the manifest"
  bash "$fetch" --from "$AFFORD_TEST_DATA" "$tmp/copy" > /dev/null || fail "--from the test data failed"
  printf 'x' >> "$tmp/copy/robots/g1_29dof_rev_1_0.urdf"
  out=$(bash "$fetch" --verify "$tmp/copy" 2>&1) && fail "--verify of a changed file passed"
  echo "$out" | grep -q "robots/g1_29dof_rev_1_0.urdf: SHA-256 does not match" || fail "changed file not named: $out"
else
  echo "SKIPPED (no test data): test_data_manifest_test needs the whole data set: AFFORD_TEST_DATA is not set; get it with: bash scripts/fetch-test-data.sh"
fi
echo "1 passed, 0 failed"
