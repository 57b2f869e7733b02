#!/usr/bin/env bash
# afford scenario install: the systemd unit of a shipped scenario and of each host of a two-host
# one passes `systemd-analyze verify` without a word; a scenario of several hosts needs --host; an
# unknown host and an unwritable folder are clear errors (78, 73).
#   scenario_install_test.sh BIN_DIR SCENARIOS_DIR
set -uo pipefail
bin=$1 scenarios=$2
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
command -v systemd-analyze >/dev/null || { echo "SKIPPED: no systemd-analyze (apt-get install systemd)"; exit 77; }

verify() {  # verify UNIT: systemd-analyze verify passes and says nothing
  local out
  out=$(systemd-analyze verify "$1" 2>&1) || fail "systemd-analyze verify $1: $out"
  [ -z "$out" ] || fail "systemd-analyze verify $1 warns: $out"
}

out=$(AFFORD_DOMAIN=42 "$bin/afford" scenario install "$scenarios/staircase.yaml" -o "$tmp/units") ||
  fail "install staircase: $out"
unit=$tmp/units/afford-staircase.service
[ -f "$unit" ] || fail "no $unit: $out"
verify "$unit"
grep -qx "ExecStart=$bin/afford scenario start $scenarios/staircase.yaml --host localhost --run-dir %L/afford" "$unit" ||
  fail "ExecStart: $(grep ExecStart "$unit")"
grep -qx "Environment=AFFORD_DOMAIN=42" "$unit" || fail "the installer's AFFORD_DOMAIN is not in the unit"
grep -qx "Restart=on-failure" "$unit" && grep -qx "StandardOutput=journal" "$unit" || fail "restart policy or journal"
out=$("$bin/afford" scenario install "$scenarios/staircase.yaml" -o "$tmp/units") || fail "reinstall: $out"
echo "$out" | grep -q "^replaced $unit" || fail "a second install does not say it replaced the unit: $out"

cat > "$tmp/two-pcs.yaml" <<'YAML'
scenario: two-pcs
description: a talker on one PC, a listener on the other
dds: {domain: 7}
hosts:
  pc1: {address: 10.231.78.1}
  pc2: {address: 10.231.78.2}
components:
  - {name: talker, executable: afford-example-talker, host: pc1}
  - {name: listener, executable: afford-example-listener, host: pc2}
YAML
set +e
err=$("$bin/afford" scenario install "$tmp/two-pcs.yaml" -o "$tmp/units" 2>&1); rc=$?
set -e
[ $rc -eq 78 ] && echo "$err" | grep -q "names 2 hosts: give --host" || fail "two hosts without --host: exit $rc: $err"
for h in pc1 pc2; do
  "$bin/afford" scenario install "$tmp/two-pcs.yaml" --host $h -o "$tmp/units" >/dev/null || fail "install --host $h"
  verify "$tmp/units/afford-two-pcs-$h.service"
  grep -q -- "--host $h " "$tmp/units/afford-two-pcs-$h.service" || fail "--host $h not in its unit"
  ! grep -q "AFFORD_DOMAIN" "$tmp/units/afford-two-pcs-$h.service" || fail "the scenario's own domain is overridden"
done
set +e
err=$("$bin/afford" scenario install "$tmp/two-pcs.yaml" --host pc3 -o "$tmp/units" 2>&1); rc=$?
[ $rc -eq 78 ] && echo "$err" | grep -q "no host 'pc3'" || fail "unknown host: exit $rc: $err"
err=$("$bin/afford" scenario install "$scenarios/table.yaml" -o /proc/afford 2>&1); rc=$?
[ $rc -eq 73 ] && echo "$err" | grep -q "/proc/afford" || fail "unwritable folder: exit $rc: $err"
echo "1 passed, 0 failed"
