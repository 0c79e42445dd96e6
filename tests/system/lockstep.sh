#!/usr/bin/env bash
# Lock-step reproducibility across processes (issue 10): the scenario run twice with every service
# its own process and the simulator in lock-step mode (once with one recognizer, once with two
# shards) publishes, step for step, the same intentions per pair, plans and threat levels, and the
# same as `navint eval intents` computes in-process without DDS. Then a service killed during a
# lock-step run releases the barrier after the timeout, with a warning, and the run goes on.
# usage: lockstep.sh BIN_DIR SCENARIO DOMAIN
set -uo pipefail
bin=$1 scenario=$2 domain=$3
out=$(mktemp -d)
export NAVINT_DOMAIN=$domain
test_name="lockstep.sh"
source "$(dirname "$0")/lib.sh"

say "in-process: navint eval intents $(basename "$scenario")"
"$bin/navint" eval intents "$scenario" > "$out/eval.jsonl" 2> "$out/eval.log" || fail "navint eval intents failed"
say "  $(wc -l < "$out/eval.jsonl") recognition steps"

# run NAME SHARDS [SIMULATOR ARGS...]: the services, a recorder of the intentions, then the simulator.
run() {
  local name=$1 shards=$2; shift 2
  local pids=() k
  # --renew 10: a recorder that has met the services but found no intent writer in 10 s starts over
  # as a new participant (once in a clean-clone run it saw none in 30 s: "recording 0 topics").
  "$bin/navint" record -o "$out/$name.mcap" --renew 10 navint/intent/low navint/intent/high > "$out/$name.record.log" 2>&1 &
  local recorder=$!
  "$bin/navint-controller" "$scenario" > "$out/$name.controller.log" 2>&1 & pids+=($!)
  "$bin/navint-visibility" > "$out/$name.visibility.log" 2>&1 & pids+=($!)
  for ((k = 0; k < shards; k++)); do
    "$bin/navint-recognizer" --backend cpu --shard "$k/$shards" > "$out/$name.recognizer$k.log" 2>&1 & pids+=($!)
  done
  "$bin/navint-planner" > "$out/$name.planner.log" 2>&1 & pids+=($!)
  # The recorder subscribes once it has discovered the writers: before the first frame.
  for _ in $(seq 1 300); do
    grep -q "recording navint/intent/low" "$out/$name.record.log" && grep -q "recording navint/intent/high" "$out/$name.record.log" && break
    sleep 0.1
  done
  if ! grep -q "recording navint/intent/high" "$out/$name.record.log"; then
    # Seen once in a clean-clone run (2026-12-24): who is on the domain, as a new participant sees it.
    timeout 30 "$bin/navint" spy participants --discovery 3 > "$out/$name.participants.log" 2>&1
    timeout 30 "$bin/navint" spy topics 'navint/intent/*' --discovery 3 --window 1 > "$out/$name.topics.log" 2>&1
    fail "$name: the recorder did not see the intent writers in 30 s, having started over $(grep -c 'starting over' "$out/$name.record.log") time(s) (a new participant sees: $(tr '\n' ' ' < "$out/$name.participants.log" | cut -c1-600) / $(tr '\n' ' ' < "$out/$name.topics.log" | cut -c1-400))"
  fi
  local began=$SECONDS
  timeout 600 "$bin/navint-simulator" "$scenario" --mode lockstep --lockstep-services $((3 + shards)) \
    --wait-for-controller "$@" > "$out/$name.simulator.log" 2>&1 &
  sim_pid=$!
  service_pids=("${pids[@]}")
  if [ -z "${KILL_AFTER:-}" ]; then
    wait "$sim_pid" || fail "$name: the simulator failed"
    say "$name: $(grep -oE '[0-9]+ frames, [0-9.]+ s simulated' "$out/$name.simulator.log") in $((SECONDS - began)) s wall"
  fi
  # Services keep going after the simulator: give the last frame's samples to the recorder, then stop.
  if [ -z "${KILL_AFTER:-}" ]; then
    kill -INT "$recorder"; wait "$recorder" 2>/dev/null
    kill "${pids[@]}" 2>/dev/null; wait "${pids[@]}" 2>/dev/null
  fi
  recorder_pid=$recorder
}

# One JSON line per recognition step, from a recording's `mcap cat` ("recording": the shards of a
# frame merged) or from `navint eval intents` ("eval"), so that the two compare line for line. eval
# prints a threat level as the double the planner computed; the wire carries it as a float, so both
# are compared as the float it becomes (rounding both to 3 places differs where the float rounds up
# across a place: 90.63049705 is 90.6305008 as a float).
steps_py=$(cat <<'PY'
import json, struct, sys
f32 = lambda x: struct.unpack("f", struct.pack("f", x))[0]
def emit(frame, sim_time_s, pairs, plans, threats):
    print(json.dumps({"frame": frame, "sim_time_s": sim_time_s, "pairs": sorted(pairs),
                      "plans": sorted([p["plan"], p["target"], sorted(p["members"])] for p in plans),
                      "threats": [[t["vessel"], f32(t["level"])] for t in threats]}))
mode, path = sys.argv[1], sys.argv[2]
if mode == "eval":
    for line in open(path):
        s = json.loads(line)
        emit(s["frame"], s["sim_time_s"], [[p["actor"], p["target"], p["intention"]] for p in s["pairs"]],
             s["plans"], s["threats"])
else:
    low, high = {}, {}
    for line in open(path):
        m = json.loads(line)
        s = m["sample"]
        if m["topic"].endswith("navint/intent/low"):
            step = low.setdefault(s["frame"], {"sim_time_s": s["sim_time_s"], "pairs": []})
            step["pairs"] += [[p["actor"], p["target"], p["intention"]] for p in s["pairs"] if p["intention"] != "none"]
        else:
            high[s["frame"]] = s
    for frame in sorted(low):
        h = high.get(frame, {"plans": [], "threats": []})
        emit(frame, low[frame]["sim_time_s"], low[frame]["pairs"], h["plans"], h["threats"])
PY
)

# The steps a recording holds, normalized like eval's lines.
normalize() {
  "$bin/navint" mcap cat "$out/$1.mcap" > "$out/$1.jsonl" || fail "$1: mcap cat failed"
  python3 -c "$steps_py" recording "$out/$1.jsonl" > "$out/$1.steps" || fail "$1: normalizing the recording failed"
}
python3 -c "$steps_py" eval "$out/eval.jsonl" > "$out/eval.steps" || fail "normalizing eval's steps failed"

# Prints the first difference of two normalized files and returns non-zero if they differ (run in
# $(...), so the caller fails: a fail inside would end only the subshell).
same() {
  python3 - "$out/$1.steps" "$out/$2.steps" <<'PY'
import json, sys
a = [json.loads(l) for l in open(sys.argv[1])]
b = [json.loads(l) for l in open(sys.argv[2])]
for x, y in zip(a, b):
    if x != y:
        for key in x:
            if x[key] != y.get(key):
                print(f"first difference at frame {x['frame']} / {y['frame']}, {key}:\n  {x[key]}\n  {y[key]}")
                break
        sys.exit(1)
if len(a) != len(b):
    print(f"{len(a)} steps against {len(b)}")
    sys.exit(1)
pairs = sum(len(s["pairs"]) for s in a)
plans = sum(len(s["plans"]) for s in a)
print(f"{len(a)} steps, {pairs} recognized pairs, {plans} plan detections: identical")
PY
}

run one 1
normalize one
verdict=$(same one eval) || fail "one recognizer and in-process differ: $verdict"
say "one recognizer against in-process: $verdict"
grep -q "lockstep released 0 frames" "$out/one.simulator.log" || fail "one: the barrier was released by a timeout"

run two 2
normalize two
verdict=$(same two eval) || fail "two shards and in-process differ: $verdict"
say "two shards against in-process: $verdict"
grep -q "lockstep released 0 frames" "$out/two.simulator.log" || fail "two: the barrier was released by a timeout"

# A service that dies releases the barrier after the timeout, with a warning; the run goes on.
KILL_AFTER=1 run killed 1 --lockstep-timeout 1
for _ in $(seq 1 300); do [ "$(grep -c 'takes part' "$out/killed.simulator.log")" -ge 4 ] && break; sleep 0.1; done
sleep 3  # a few seconds into the run (the whole scenario takes 15-30 s)
alive() { kill -0 "$1" 2>/dev/null; }
alive "$sim_pid" || fail "killed: the run ended before the recognizer was killed"
kill -9 "${service_pids[2]}"  # the recognizer
say "killed the recognizer during a lock-step run"
# Until a warning names the recognizer: another service may be warned first (seen in a clean-clone
# run: the visibility service late by 1 s on the frame of the kill, the recognizer's warning after).
for _ in $(seq 1 100); do grep "did not finish it within" "$out/killed.simulator.log" | grep -q "'recognizer'" && break; sleep 0.1; done
# The warning names every service late on that frame: on a loaded machine another may be late too.
grep -qE "('[a-z]+', )*'recognizer'(, '[a-z]+')* did not finish it within 1.0 s; stepping on without (it|them)" \
  "$out/killed.simulator.log" \
  || fail "no warning of the barrier's release after the recognizer died"
say "  $(grep -m1 -oE "lockstep: frame [0-9]+: ('[a-z]+', )*'recognizer'(, '[a-z]+')* did not finish it within 1.0 s" "$out/killed.simulator.log") (warned)"
wait "$sim_pid" || fail "killed: the simulator failed"
# The recognizer is left out after its first release: one warning names it. Another service may be
# late past the 1 s once on a loaded machine (or, not established, while Fast DDS's shared-memory
# transport has yet to find the dead process's port dead): such a release is warned too, so every
# release is a warning and only one names the recognizer.
released=$(grep -oE 'lockstep released [0-9]+ frames' "$out/killed.simulator.log" | grep -oE '[0-9]+')
warnings=$(grep -c "did not finish it within" "$out/killed.simulator.log")
naming_it=$(grep "did not finish it within" "$out/killed.simulator.log" | grep -c "'recognizer'")
[ "$naming_it" -eq 1 ] || fail "killed: $naming_it warnings name the recognizer (expected 1: it is left out after the first)"
[ "${released:-0}" -eq "$warnings" ] || fail "killed: $released releases but $warnings warnings (every release is warned)"
others=""
[ "$released" -gt 1 ] && others=" (and $((released - 1)) of another late service: $(grep "did not finish it within" \
  "$out/killed.simulator.log" | grep -v "'recognizer'" | grep -oE "frame [0-9]+: '[a-z]+'" | paste -sd ' '))"
say "  the run went on to its end: $(grep -oE '[0-9]+ frames, [0-9.]+ s simulated' "$out/killed.simulator.log"), one release of the recognizer$others"
kill -INT "$recorder_pid"
echo "$test_name: PASS"
