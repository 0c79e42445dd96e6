#!/usr/bin/env bash
# System test: record a live `navint run` to MCAP, check the file with the MCAP project's reader and
# Foxglove's OMG IDL decoder (tests/js), then replay its world state and views into a fresh recognizer
# on another domain and check that it recognizes what the live recognizer did, frame by frame.
# usage: record_replay.sh BIN_DIR SCENARIO DOMAIN_LIVE DOMAIN_REPLAY
set -uo pipefail
bin=$1 scenario=$2 live=$3 again=$4
here=$(cd "$(dirname "$0")" && pwd)
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$out"' EXIT
fail() { echo "record_replay.sh: $*" >&2; for f in "$out"/*.log; do echo "== $f"; tail -n 5 "$f"; done >&2; exit 1; }

NAVINT_DOMAIN=$live "$bin/navint" record -o "$out/live.mcap" --duration 16 'navint/world/*' navint/visibility/views \
  navint/intent/low > "$out/record.log" 2>&1 &
rec=$!
sleep 2  # the recorder listens before the first frame
NAVINT_DOMAIN=$live "$bin/navint" run "$scenario" --duration 120 --time-scale 10 --quiet-alerts > "$out/run.log" 2>&1 \
  || fail "navint run failed"
wait "$rec" || fail "navint record failed"
"$bin/navint" mcap info "$out/live.mcap" || fail "navint mcap info cannot read the recording"

if [ -d "$here/../js/node_modules/@mcap/core" ]; then
  node "$here/../js/validate_mcap.mjs" "$out/live.mcap" > "$out/validate.json" || fail "the MCAP reader refused the file"
  python3 - "$out/validate.json" <<'PY' || fail "decoding with Foxglove's reader: $(head -c 400 "$out/validate.json")"
import json, sys
topics = json.load(open(sys.argv[1]))["topics"]
for name in ("navint/world/state", "navint/visibility/views", "navint/intent/low"):
    t = topics[name]
    assert t["messages"] > 0 and t["decoded"] == t["messages"], (name, t["messages"], t["decoded"])
assert topics["navint/world/state"]["messages"] > 300
assert len(topics["navint/world/state"]["first"]["agents"]) > 0
PY
else
  echo "record_replay.sh: tests/js has no node_modules (npm install in tests/js): the JavaScript check is skipped"
fi

# Replay on another domain into a fresh recognizer, recording what it says.
NAVINT_DOMAIN=$again "$bin/navint-recognizer" --backend cpu > "$out/recognizer.log" 2>&1 &
recognizer=$!
NAVINT_DOMAIN=$again "$bin/navint" record -o "$out/again.mcap" --duration 30 navint/intent/low > "$out/record2.log" 2>&1 &
rec2=$!
sleep 2
NAVINT_DOMAIN=$again "$bin/navint" replay "$out/live.mcap" --topics 'navint/world/*' navint/visibility/views \
  --readers 1 --wait 10 > "$out/replay.log" 2>&1 || fail "navint replay failed"
wait "$rec2" || fail "recording the replay failed"
kill -INT "$recognizer"; wait "$recognizer"
tail -n 1 "$out/recognizer.log"

"$bin/navint" mcap cat "$out/live.mcap" --topics navint/intent/low > "$out/live.jsonl"
"$bin/navint" mcap cat "$out/again.mcap" --topics navint/intent/low > "$out/again.jsonl"
python3 - "$out/live.jsonl" "$out/again.jsonl" <<'PY' || fail "the replay did not reproduce the live intentions"
import json, sys
def frames(path):
    out = {}
    for line in open(path):
        s = json.loads(line)["sample"]
        out[round(s["sim_time_s"], 3)] = sorted((p["actor"], p["target"], p["intention"]) for p in s["pairs"])
    return out
live, again = frames(sys.argv[1]), frames(sys.argv[2])
# After a warm-up: the live recognizer's first steps ran before the first views reached it (from
# global knowledge), the replayed one had views from its first frame; the forgetting filter's memory
# of those first steps fades within 20 steps (40 s).
common = sorted(t for t in set(live) & set(again) if t >= 50.0)
same = sum(live[t] == again[t] for t in common)
pairs = sum(len(live[t]) for t in common)
replayed = sum(len(again[t]) for t in common)
agree = sum(len(set(live[t]) & set(again[t])) for t in common)
print(f"{len(live)} live steps, {len(again)} replayed, {len(common)} in both after 50 s: {same} identical, "
      f"{agree} of {pairs} live recognitions reproduced, {replayed - agree} more in the replay")
assert len(common) >= 15, "too few steps in both"
assert pairs > 0, "nothing was recognized at all"
assert agree >= 0.9 * pairs, "fewer than 90% of the live recognitions reproduced"
assert agree >= 0.8 * replayed, "the replay recognized too much that the live run did not"
PY
echo "record_replay.sh: ok"
