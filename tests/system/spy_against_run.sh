#!/usr/bin/env bash
# System test: `navint spy` from another process against a running `navint run`, with nothing but the
# same NAVINT_DOMAIN: it lists the topics, echoes a frame as JSON, measures the 30 Hz frame rate
# within 10%, and finds the planner's output.
# usage: spy_against_run.sh BIN_DIR SCENARIO DOMAIN
set -uo pipefail
bin=$1 scenario=$2 domain=$3
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$out"' EXIT
export NAVINT_DOMAIN=$domain
fail() { echo "spy_against_run.sh: $*" >&2; cat "$out"/*.log >&2; exit 1; }

"$bin/navint" run "$scenario" --duration 40 --quiet-alerts > "$out/run.log" 2>&1 &
run=$!
# Wait for the system to be up: the spy sees the state topic's writer.
for _ in $(seq 1 40); do
  "$bin/navint" spy topics --discovery 1 --window 0.5 > "$out/topics.log" 2>&1
  grep -q "navint/world/state" "$out/topics.log" && break
done
grep -qE "navint/world/state +navint::msg::WorldState +1 " "$out/topics.log" || fail "no state topic listed"
grep -q "navint/intent/high" "$out/topics.log" || fail "no planner output listed"

"$bin/navint" spy echo navint/world/state --once --json > "$out/echo.log" 2>&1 || fail "echo failed"
python3 -c 'import json,sys; j=json.loads(open(sys.argv[1]).readline()); assert j["type"]=="navint::msg::WorldState"; assert len(j["sample"]["agents"])>0' "$out/echo.log" \
  || fail "echo did not print a WorldState as JSON"

"$bin/navint" spy hz navint/world/state --window 3 --json > "$out/hz.log" 2>&1 || fail "hz failed"
python3 -c 'import json,sys; r=json.loads(open(sys.argv[1]).readline())["rate_hz"]; sys.exit(0 if abs(r-30)<=3 else 1)' "$out/hz.log" \
  || fail "hz: $(cat "$out/hz.log") is not within 10% of 30 Hz"

"$bin/navint" spy echo navint/world/agents --once --field agents.0.class > "$out/field.log" 2>&1
grep -q '"navy"' "$out/field.log" || fail "--field agents.0.class: $(cat "$out/field.log")"
kill -INT "$run"; wait "$run"
echo "spy_against_run.sh: ok"
