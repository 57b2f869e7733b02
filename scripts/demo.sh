#!/usr/bin/env bash
# Installs what is missing, builds, and runs the most complete pipeline there is so far: two
# components (talker, listener with a service) on a DDS domain of their own, inspected with the
# `afford` CLI as a user would. Everything stays on this machine (loopback + shared memory).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh >/dev/null
bin=build/bin
export AFFORD_DOMAIN=${AFFORD_DOMAIN:-42}
pids=()
trap 'kill -TERM "${pids[@]}" 2>/dev/null; wait' EXIT
echo "== starting afford-example-listener and afford-example-talker on DDS domain $AFFORD_DOMAIN"
"$bin/afford-example-listener" --name listener & pids+=($!)
"$bin/afford-example-talker" --name talker --set rate_hz=20 & pids+=($!)
echo "== afford component list"
"$bin/afford" component list --wait 3
echo "== afford topic list -v"
"$bin/afford" topic list -v --wait 2
echo "== afford topic echo afford/examples/pose -n 2"
"$bin/afford" topic echo afford/examples/pose -n 2
echo "== afford topic hz afford/examples/pose --duration 2"
"$bin/afford" topic hz afford/examples/pose --duration 2
echo "== afford topic echo afford/system/parameters -n 1 (state topic: late joiners get it)"
"$bin/afford" topic echo afford/system/parameters -n 1
echo "== stopping the components (SIGTERM)"
