#!/usr/bin/env bash
# System test: the simulator, the controller and the recognizer as three separate processes on a
# private DDS domain, talking only over DDS. Passes when the controller steered the scenario's
# behaviours (commands sent and applied) and the recognizer recognized pairs from the state it received.
# usage: three_processes.sh BIN_DIR SCENARIO DOMAIN
set -uo pipefail
bin=$1 scenario=$2 domain=$3
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$out"' EXIT
export NAVINT_DOMAIN=$domain NAVINT_LOG_LEVEL=info

"$bin/navint-controller" "$scenario" > "$out/controller.log" 2>&1 &
controller=$!
"$bin/navint-recognizer" > "$out/recognizer.log" 2>&1 &
recognizer=$!
# 300 s of the scenario at 20× real time: 15 s.
timeout 90 "$bin/navint-simulator" "$scenario" --mode realtime --time-scale 20 --duration 300 --wait-for-controller --wait-for-readers 2 \
  > "$out/simulator.log" 2>&1
sim_rc=$?
sleep 1  # let the last frames reach the others before they stop
kill -INT "$controller" "$recognizer"
wait "$controller" "$recognizer"
cat "$out/simulator.log" "$out/controller.log" "$out/recognizer.log"

fail() { echo "three_processes.sh: $*" >&2; exit 1; }
[ "$sim_rc" -eq 0 ] || fail "the simulator exited with $sim_rc"
applied=$(grep -oE '[0-9]+ commands applied' "$out/simulator.log" | grep -oE '^[0-9]+')
sent=$(grep -oE '[0-9]+ commands sent' "$out/controller.log" | grep -oE '^[0-9]+')
seen=$(grep -oE '[0-9]+ frames seen' "$out/controller.log" | grep -oE '^[0-9]+')
steps=$(grep -oE '[0-9]+ symbol steps' "$out/recognizer.log" | grep -oE '^[0-9]+')
[ -n "$sent" ] && [ "$sent" -gt 100 ] || fail "the controller sent ${sent:-no} commands"
# Commands are TRANSIENT_LOCAL, so those written before the controller's writer matched the
# simulator's reader arrive when it does; the last ones can still be in flight when the simulator
# stops (lock-step, issue 10, will make this exact).
[ -n "$applied" ] && [ $((applied * 10)) -ge $((sent * 9)) ] || fail "the simulator applied ${applied:-no} of $sent commands"
[ -n "$seen" ] && [ "$seen" -ge 6000 ] || fail "the controller saw ${seen:-no} of 9001 frames"
# Matching is asymmetric: the simulator sees the recognizer's reader matched before the recognizer's
# side has matched the writer, and a VOLATILE reader only gets what is written after that, so a slow
# discovery costs the recognizer the first seconds (seen: up to a third of the run on a loaded machine).
[ -n "$steps" ] && [ "$steps" -ge 50 ] || fail "the recognizer made ${steps:-no} symbol steps (150 at most)"
echo "three processes: $sent commands sent and applied, $seen frames seen by the controller, $steps recognizer symbol steps"
