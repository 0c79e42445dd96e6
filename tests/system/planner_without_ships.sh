#!/usr/bin/env bash
# System test: a planner that gets intentions but never the ships' list (navint/world/agents, a
# TRANSIENT_LOCAL sample of the simulator's: the secured compose demo's planner once never got it,
# 137 intent samples, 0 frames processed, and said nothing) warns that it skips them, and its closing
# line counts them. The intentions are a recording of `navint run`'s, replayed alone on a second domain.
# usage: planner_without_ships.sh BIN_DIR SCENARIO DOMAIN
set -uo pipefail
bin=$1 scenario=$2 domain=$3
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$out"' EXIT
fail() { echo "planner_without_ships.sh: FAIL: $*" >&2; tail -n 5 "$out"/*.log >&2; exit 1; }

NAVINT_DOMAIN=$domain "$bin/navint" record -o "$out/low.mcap" navint/intent/low --duration 20 > "$out/record.log" 2>&1 &
recorder=$!
for _ in $(seq 1 100); do grep -q "recording" "$out/record.log" && break; sleep 0.1; done
NAVINT_DOMAIN=$domain timeout 60 "$bin/navint" run "$scenario" --duration 120 --time-scale 30 --quiet-alerts \
  > "$out/run.log" 2>&1 || fail "navint run failed"
kill -INT "$recorder"; wait "$recorder"
grep -qE "navint/intent/low +[1-9]" "$out/record.log" || fail "no intentions recorded"

other=$((domain + 1))
NAVINT_DOMAIN=$other "$bin/navint-planner" > "$out/planner.log" 2>&1 &
planner=$!
NAVINT_DOMAIN=$other timeout 60 "$bin/navint" replay "$out/low.mcap" --rate 10 --readers 1 --wait 10 \
  > "$out/replay.log" 2>&1 || fail "navint replay failed"
sleep 1
kill -INT "$planner"; wait "$planner"
grep -qE "planner: recognition frame [0-9]+ skipped: the ships' list \(navint/world/agents, the simulator's\) has not arrived \(1 skipped so far; its reader has 0 writers matched, the state's 0\)" \
  "$out/planner.log" || fail "the planner did not warn that it skipped frames without the ships' list"
skipped=$(grep -oE "[0-9]+ before the ships' list" "$out/planner.log" | grep -oE '^[0-9]+')
[ "${skipped:-0}" -ge 1 ] || fail "the planner's closing line counts no frame before the ships' list"
grep -q " 0 frames processed" "$out/planner.log" || fail "the planner processed frames without the ships' list"
echo "planner_without_ships.sh: $(grep -oE '[0-9]+ intent samples, 0 frames processed \([^)]*\)' "$out/planner.log"), warned: PASS"
