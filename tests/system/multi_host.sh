#!/usr/bin/env bash
# System test across hosts: every service in its own network namespace (its own "host"), joined by
# a bridge over veth pairs on 198.18.0.0/24 (RFC 2544's range for such tests), discovery through a
# discovery server (`navint discovery`, Fast DDS's protocol) in another namespace, UDP only (no shared memory between the "hosts").
# The simulator, controller, visibility, two recognizer shards and the planner produce intentions
# end to end, seen by `navint spy` from a seventh host as a super client; then one shard is killed
# with SIGKILL and restarted, and its recognition resumes.
# usage: multi_host.sh BIN_DIR SCENARIO PROFILES_XML
# Exits 77 (skipped) where network namespaces cannot be made (not root, no CAP_NET_ADMIN).
set -uo pipefail
bin=$1 scenario=$2 profile=$3
tag=nv$$
out=$(mktemp -d)
hosts=(ds sim ctl vis rec0 rec1 plan view)
cleanup() {
  for h in "${hosts[@]}"; do
    ip netns pids "$tag-$h" 2>/dev/null | xargs -r kill -9 2>/dev/null
    ip netns del "$tag-$h" 2>/dev/null
  done
  ip netns del "$tag-sw" 2>/dev/null
  rm -rf "$out"
}
trap cleanup EXIT
fail() { echo "multi_host.sh: $*" >&2; tail -n 20 "$out"/*.log >&2; exit 1; }

if ! ip netns add "$tag-sw" 2>/dev/null; then
  echo "multi_host.sh: skipped: cannot make network namespaces here (needs root with CAP_NET_ADMIN)"
  exit 77
fi
sw="ip netns exec $tag-sw"
$sw ip link add br0 type bridge && $sw ip link set br0 up || fail "no bridge"
i=1
for h in "${hosts[@]}"; do
  ns=$tag-$h
  ip netns add "$ns" || fail "netns $ns"
  ip link add "$tag$i" type veth peer name "p$tag$i" || fail "veth for $h"
  ip link set "$tag$i" netns "$ns"
  ip link set "p$tag$i" netns "$tag-sw"
  $sw ip link set "p$tag$i" master br0 up
  ip netns exec "$ns" ip addr add "198.18.0.$i/24" dev "$tag$i"
  ip netns exec "$ns" ip link set "$tag$i" up
  ip netns exec "$ns" ip link set lo up
  i=$((i + 1))
done
on() { local h=$1; shift; ip netns exec "$tag-$h" "$@"; }
ds=198.18.0.1:11811
export NAVINT_DISCOVERY_SERVER=$ds FASTRTPS_DEFAULT_PROFILES_FILE=$profile NAVINT_LOG_LEVEL=info NAVINT_DOMAIN=0

on ds "$bin/navint" discovery --id 0 --listen 198.18.0.1:11811 > "$out/ds.log" 2>&1 &
on ctl "$bin/navint-controller" "$scenario" > "$out/controller.log" 2>&1 &
on vis "$bin/navint-visibility" > "$out/visibility.log" 2>&1 &
on rec0 "$bin/navint-recognizer" --shard 0/2 > "$out/rec0.log" 2>&1 &
on rec1 "$bin/navint-recognizer" --shard 1/2 > "$out/rec1.log" 2>&1 &
on plan "$bin/navint-planner" > "$out/planner.log" 2>&1 &
# 2,000 s of the scenario at 10x: 200 s at most (a slow resume included); the test stops it earlier.
on sim timeout 260 "$bin/navint-simulator" "$scenario" --duration 2000 --mode realtime --time-scale 10 --wait-for-controller \
  --wait-for-readers 4 > "$out/simulator.log" 2>&1 &

spy() { on view timeout "${spy_limit:-40}" "$bin/navint" spy "$@"; }
# Intentions from each shard, and the planner's output, heard from the viewer's host.
for k in 0 1; do
  spy echo navint/intent/low --once --json --filter "shard==$k" --timeout 30 > "$out/shard$k.json" 2> "$out/spy$k.log" \
    || fail "no intentions from shard $k reached the viewer's host"
done
python3 - "$out/shard0.json" "$out/shard1.json" <<'PY' || fail "the shards' samples are not what --shard asks"
import json, sys
for k, path in enumerate(sys.argv[1:]):
    s = json.loads(open(path).readline())["sample"]
    assert s["shard"] == k and s["shard_count"] == 2, s
    assert all(p["actor"] % 2 == k for p in s["pairs"]), s["pairs"]
PY
spy echo navint/intent/high --once --json --timeout 30 > "$out/high.json" 2> "$out/spyh.log" \
  || fail "no planner output reached the viewer's host"

# One host's service dies and comes back: recognition of its shard resumes.
pkill -9 -f -- "navint-recognizer --shard 0/2" || fail "could not kill shard 0"
sleep 2
on rec0 env NAVINT_LOG_LEVEL=debug "$bin/navint-recognizer" --shard 0/2 > "$out/rec0b.log" 2>&1 &  # debug: what it discovered and received
restarted=$(date +%s.%N)
# Over UDP alone a restarted reader sometimes gets its first samples 13-36 s after matching its
# writers (2.2 s in about half the runs, 2026-12-18; with shared memory beside UDP, as before the
# profiles took effect, it did not happen): waited for up to 90 s, and the time is printed.
spy_limit=100 spy echo navint/intent/low --once --json --filter "shard==0" --timeout 90 > "$out/resumed.json" \
  2> "$out/spyr.log" || fail "shard 0 did not resume within 90 s of its restart"
resumed=$(date +%s.%N)
frame_before=$(python3 -c 'import json,sys; print(json.loads(open(sys.argv[1]).readline())["sample"]["frame"])' "$out/shard0.json")
frame_after=$(python3 -c 'import json,sys; print(json.loads(open(sys.argv[1]).readline())["sample"]["frame"])' "$out/resumed.json")
[ "$frame_after" -gt "$frame_before" ] || fail "the resumed shard's frame $frame_after is not newer than $frame_before"
grep -q "symbol period" "$out/rec0b.log" || fail "the restarted recognizer did not start"
echo "multi_host.sh: ok: 8 namespaces, discovery server at $ds; shard 0 resumed $(python3 -c "print(f'{$resumed - $restarted:.1f}')") s after its restart (frame $frame_before -> $frame_after, including the spy's own discovery)"
