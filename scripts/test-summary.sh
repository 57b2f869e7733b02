#!/usr/bin/env bash
# After ctest: what was skipped and why, from the log of the last run (BUILD/Testing/Temporary/
# LastTest.log). Test cases that need the real test data print "SKIPPED (no test data): ..." (tests/
# support); a whole test that cannot run here exits 77 with a "SKIPPED: ..." line. Ends with one
# line "tests: N passed, N failed, N skipped" from ctest's own output (BUILD/ctest-output.log).
#   test-summary.sh BUILD_DIR
set -euo pipefail
log=$1/Testing/Temporary/LastTest.log
[ -f "$log" ] || exit 0
python3 - "$log" "$1/ctest-output.log" <<'PY'
import re, sys
test, no_data, whole = None, {}, {}
for line in open(sys.argv[1], errors="replace"):
    m = re.match(r"\d+/\d+ Test: (\S+)", line)
    if m:
        test = m.group(1)
        continue
    m = re.match(r"SKIPPED \(no test data\): (\S+) needs (.+?): (.*?); get it", line)
    if m:
        no_data.setdefault(test, []).append((m.group(1), m.group(2), m.group(3)))
        continue
    m = re.match(r"SKIPPED: (.*)", line)
    if m and test:
        whole.setdefault(test, m.group(1).strip())
cases = sum(len(v) for v in no_data.values())
if cases:
    why = sorted({w for v in no_data.values() for _, _, w in v})
    print(f"== skipped: {cases} test cases in {len(no_data)} tests need the real test data "
          f"({'; '.join(why)})")
    for t, v in sorted(no_data.items()):
        print(f"   {t}: " + ", ".join(sorted({c for c, _, _ in v})))
    print("   get the data: bash scripts/fetch-test-data.sh, then export AFFORD_TEST_DATA=<the folder it prints>")
for t, why in sorted(whole.items()):
    print(f"== skipped: {t}: {why}")
if not cases and not whole:
    print("== skipped: nothing")
try:
    out = open(sys.argv[2], errors="replace").read()
except OSError:
    sys.exit(0)
m = re.search(r"\d+% tests passed, (\d+) tests? failed out of (\d+)", out)
if m:
    failed, total = int(m.group(1)), int(m.group(2))
    not_run = out.split("The following tests did not run:")[1:]
    skipped = len(re.findall(r"^\s+\d+ - ", not_run[0].split("\n\n")[0], re.M)) if not_run else 0
    print(f"tests: {total - failed - skipped} passed, {failed} failed, {skipped} skipped")
PY
