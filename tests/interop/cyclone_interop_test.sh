#!/usr/bin/env bash
# An afford component (Fast DDS) publishes PoseStamped; a Cyclone DDS subscriber built from the
# same IDL must receive them with the right content.
set -euo pipefail
bin=$1 sub=$2 cfg=$3
source "$(dirname "$0")/../e2e/lib.sh"
claim_domain
export CYCLONEDDS_URI="file://$cfg"
start_bg talker "$bin/afford-example-talker" --name cyclone-talker --set topic=test/cyclone \
  --set rate_hz=50 --set height_m=1.75
out=$(timeout 60 "$sub" test/cyclone 5 30) || { echo "Cyclone subscriber failed"; cat "$LOGDIR/talker.log"; exit 1; }
echo "$out"
lines=$(echo "$out" | wc -l)
[ "$lines" -eq 5 ] || { echo "expected 5 samples, got $lines"; exit 1; }
echo "$out" | awk '{ if ($2 != "world" || $5 != "1.750000") { print "bad sample: " $0; exit 1 } }'
# the orientation is a unit quaternion
echo "$out" | awk '{ n = $6*$6 + $7*$7 + $8*$8 + $9*$9; if (n < 0.999 || n > 1.001) { print "bad quaternion: " $0; exit 1 } }'
stop_bg talker
echo "1 passed, 0 failed"
