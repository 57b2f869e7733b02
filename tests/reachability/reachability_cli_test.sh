#!/usr/bin/env bash
# afford reachability generate|info|query|merge|fuse on a small grid; resume; bad files exit 78.
set -euo pipefail
bin=$1 models=$2
d=$(mktemp -d /tmp/afford-reach-cli.XXXXXX)
trap 'rm -rf "$d"' EXIT
R=$models/armar4_like/armar4_like.yaml
fail() { echo "FAIL: $*"; exit 1; }
grid=(--min -0.4 -1.0 0.4 --max 0.8 0.4 1.6 --cell 0.1 --dir-per-face 3 --twist-bins 6)
"$bin/afford" reachability generate --robot "$R" -o "$d/a.afrm" --samples 20000 -j 2 -q "${grid[@]}" --fill-log "$d/fill.csv"
[ "$(head -1 "$d/fill.csv")" = "elapsed_s,samples,filled,samples_per_s" ] || fail "fill log header"
info=$("$bin/afford" reachability info "$d/a.afrm" --json)
python3 - "$info" <<'PY'
import json, sys
j = json.loads(sys.argv[1])
assert j["robot"] == "armar4_like" and j["end_effector"] == "right_hand" and j["kind"] == "stability", j
assert j["samples"] == 20000 and j["filled"] > 0 and j["cells"] == 12 * 14 * 12 * 324, j
PY
# Refuses to overwrite; resumes to 40000 and equals a 40000-sample map made in one go.
set +e; "$bin/afford" reachability generate --robot "$R" -o "$d/a.afrm" --samples 100 -q "${grid[@]}" 2>"$d/err"; rc=$?; set -e
[ $rc -eq 78 ] && grep -q -- "--resume" "$d/err" || fail "overwrite: rc $rc $(cat "$d/err")"
"$bin/afford" reachability generate --robot "$R" -o "$d/a.afrm" --samples 40000 -q "${grid[@]}" --resume
"$bin/afford" reachability generate --robot "$R" -o "$d/b.afrm" --samples 40000 -j 1 -q "${grid[@]}"
fa=$("$bin/afford" reachability info "$d/a.afrm" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["filled"])')
fb=$("$bin/afford" reachability info "$d/b.afrm" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["filled"])')
[ "$fa" = "$fb" ] || fail "resumed map differs: $fa vs $fb filled cells"
# Eq. 5 query and a single pose; merge and fuse run.
"$bin/afford" reachability query "$d/a.afrm" --point 0.3,-0.3,1.0 --axis z --direction 0,0,-1 --json | python3 -c 'import json,sys; j=json.load(sys.stdin); assert 0 <= j["quality"] <= 1 and j["orientations_searched"] > 0'
"$bin/afford" reachability query "$d/a.afrm" --pose 0.3,-0.3,1.0,0,0,0,1 >/dev/null
# a and b hold the same samples (seed 1, 0..40000): merging them would count each twice.
set +e; "$bin/afford" reachability merge "$d/a.afrm" "$d/b.afrm" -o "$d/m.afrm" 2>"$d/err"; rc=$?; set -e
[ $rc -eq 78 ] && grep -q "overlap" "$d/err" && [ ! -e "$d/m.afrm" ] || fail "overlapping merge: rc $rc $(cat "$d/err")"
# Two processes (two PCs) draw disjoint parts; merged, they are b bit for bit.
"$bin/afford" reachability generate --robot "$R" -o "$d/p1.afrm" --samples 40000 --part 1/2 -q "${grid[@]}"
"$bin/afford" reachability generate --robot "$R" -o "$d/p2.afrm" --samples 40000 --part 2/2 -j 2 -q "${grid[@]}"
"$bin/afford" reachability info "$d/p2.afrm" | grep -q "indices \[20000, 40000)" || fail "part 2's range"
"$bin/afford" reachability merge "$d/p2.afrm" "$d/p1.afrm" -o "$d/m.afrm" 2>/dev/null
cmp "$d/m.afrm" "$d/b.afrm" || fail "merged parts differ from the whole map"
set +e; "$bin/afford" reachability generate --robot "$R" -o "$d/p3.afrm" --samples 40000 --part 3/2 -q "${grid[@]}" 2>"$d/err"; rc=$?; set -e
[ $rc -eq 64 ] && grep -q "K/N" "$d/err" || fail "--part 3/2: rc $rc $(cat "$d/err")"
"$bin/afford" reachability fuse --op product "$d/a.afrm" "$d/b.afrm" -o "$d/f.afrm"
"$bin/afford" reachability info "$d/f.afrm" | grep -q "fused-product" || fail "fused kind"
# --minutes alone runs to its time (it stopped at the default 10 M samples); the end line says which
# limit ended the run; with --samples as well, whichever comes first.
"$bin/afford" reachability generate --robot "$R" -o "$d/t.afrm" --minutes 0.05 -q "${grid[@]}" 2>"$d/err"
python3 - "$(tail -1 "$d/err")" <<'PY'
import re, sys
line = sys.argv[1]
m = re.search(r"([0-9.]+) s; ended: --minutes 0.05 passed$", line)
assert m and float(m.group(1)) >= 2.95, line
PY
"$bin/afford" reachability generate --robot "$R" -o "$d/s.afrm" --minutes 1 --samples 1000 -q "${grid[@]}" 2>"$d/err"
tail -1 "$d/err" | grep -q "ended: --samples 1.0k drawn" || fail "samples end: $(tail -1 "$d/err")"
# A query on a cell no sample reached says so.
"$bin/afford" reachability query "$d/s.afrm" --point 0.75,0.35,0.45 --axis z --direction 0,0,1 | grep -q "cell never reached" ||
  fail "empty cell: $("$bin/afford" reachability query "$d/s.afrm" --point 0.75,0.35,0.45)"
# Bad files.
head -c 300 "$d/a.afrm" > "$d/cut.afrm"
set +e; "$bin/afford" reachability info "$d/cut.afrm" 2>"$d/err"; rc=$?; set -e
[ $rc -eq 78 ] && grep -q "truncated" "$d/err" || fail "truncated: rc $rc $(cat "$d/err")"
echo "not a map" > "$d/text.afrm"
set +e; "$bin/afford" reachability info "$d/text.afrm" 2>"$d/err"; rc=$?; set -e
[ $rc -eq 78 ] && grep -q "not an afford reachability map" "$d/err" || fail "foreign: rc $rc"
set +e; "$bin/afford" reachability query "$d/a.afrm" --point 1,2 2>"$d/err"; rc=$?; set -e
[ $rc -eq 64 ] || fail "bad --point: rc $rc"
echo "1 passed, 0 failed"
