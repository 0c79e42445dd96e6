#!/usr/bin/env bash
# System test: `navint spy` from another process against a running `navint run`, with nothing but the
# same NAVINT_DOMAIN: it lists the topics, echoes a frame as JSON, measures the 30 Hz frame rate
# within 10%, and finds the planner's output.
# Every step is bounded (the run lasts until it is stopped; each spy has its own time limit) and says
# when it starts, so a step that fails or stalls on a loaded machine is named in the test's output.
# usage: spy_against_run.sh BIN_DIR SCENARIO DOMAIN
set -uo pipefail
bin=$1 scenario=$2 domain=$3
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$out"' EXIT
export NAVINT_DOMAIN=$domain
start=$SECONDS
step() { echo "spy_against_run.sh: +$((SECONDS - start)) s: $*"; }
fail() { echo "spy_against_run.sh: +$((SECONDS - start)) s: $*" >&2; tail -n 20 "$out"/*.log >&2; exit 1; }

step "navint run on domain $domain"
"$bin/navint" run "$scenario" --duration 3600 --quiet-alerts > "$out/run.log" 2>&1 &
run=$!
step "waiting for the state topic's writer"
until grep -q "navint/world/state" "$out/topics.log" 2>/dev/null; do
  kill -0 "$run" 2>/dev/null || fail "navint run exited"
  [ $((SECONDS - start)) -lt 60 ] || fail "no state topic listed within 60 s"
  # SIGKILL 5 s after the SIGTERM at 20 s: a spy stuck where SIGTERM's flag is never read would
  # otherwise hold the test to its ctest timeout with nothing said (twice in clean-clone runs of the
  # suite, 2026-12-15 and -17, never alone). Said when it happens, and the listing tried again.
  timeout -k 5 20 "$bin/navint" spy topics --discovery 1 --window 0.5 > "$out/topics.log" 2>&1
  rc=$?
  if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
    step "navint spy topics did not finish within 20 s (exit $rc; its output: $(tr '\n' ' ' < "$out/topics.log" | cut -c1-300)); again"
  fi
done
grep -qE "navint/world/state +navint::msg::WorldState +1 " "$out/topics.log" || fail "the state topic has not exactly one writer"
grep -q "navint/intent/high" "$out/topics.log" || fail "no planner output listed"

step "echo one frame as JSON"
timeout 30 "$bin/navint" spy echo navint/world/state --once --json > "$out/echo.log" 2>&1 || fail "echo failed or took 30 s"
python3 -c 'import json,sys; j=json.loads(open(sys.argv[1]).readline()); assert j["type"]=="navint::msg::WorldState"; assert len(j["sample"]["agents"])>0' "$out/echo.log" \
  || fail "echo did not print a WorldState as JSON"

step "measure the frame rate"
timeout 30 "$bin/navint" spy hz navint/world/state --window 3 --json > "$out/hz.log" 2>&1 || fail "hz failed or took 30 s"
python3 -c 'import json,sys; r=json.loads(open(sys.argv[1]).readline())["rate_hz"]; sys.exit(0 if abs(r-30)<=3 else 1)' "$out/hz.log" \
  || fail "hz: $(cat "$out/hz.log") is not within 10% of 30 Hz"

step "echo one field"
timeout 30 "$bin/navint" spy echo navint/world/agents --once --field agents.0.class > "$out/field.log" 2>&1 || fail "echo --field failed or took 30 s"
grep -q '"navy"' "$out/field.log" || fail "--field agents.0.class: $(cat "$out/field.log")"

step "a spy that meets participants but no writer of its topic starts over as a new participant"
timeout 30 "$bin/navint" spy echo nobody/here --timeout 7 --renew 2 > "$out/renew.log" 2>&1
rc=$?
[ $rc -eq 2 ] || fail "spy echo of a topic nobody writes: exit $rc, not 2"
grep -q "navint spy: no writer of nobody/here in 2 s though it met [0-9]* participants*: starting over as a new participant" \
  "$out/renew.log" || fail "the spy did not say that it started over"
grep -qE "no writer of nobody/here on domain $domain within 7 s, having started over [1-3] times? \(it met [0-9]+ participants?: " \
  "$out/renew.log" || fail "the spy's last word does not count its new starts: $(tail -n 1 "$out/renew.log")"

step "a recorder that meets participants but no writer of its topics starts over as a new participant"
timeout 30 "$bin/navint" record -o "$out/nobody.mcap" nobody/here --duration 5 --renew 2 > "$out/record_renew.log" 2>&1 ||
  fail "navint record of a topic nobody writes: exit $? ($(tail -n 2 "$out/record_renew.log"))"
grep -q "navint record: no writer of nobody/here in 2 s though it met [0-9]* participants*: starting over as a new participant" \
  "$out/record_renew.log" || fail "the recorder did not say that it started over: $(tail -n 3 "$out/record_renew.log")"
grep -q "wrote $out/nobody.mcap: 0 messages on 0 topics" "$out/record_renew.log" ||
  fail "the recorder's last word: $(tail -n 1 "$out/record_renew.log")"

step "stopping navint run"
kill -INT "$run"
for _ in $(seq 1 100); do kill -0 "$run" 2>/dev/null || break; sleep 0.2; done
kill -0 "$run" 2>/dev/null && fail "navint run did not stop within 20 s of SIGINT"
wait "$run" || fail "navint run exited with $? after SIGINT"
step "ok"
