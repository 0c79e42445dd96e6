#!/usr/bin/env bash
# System test: a participant that finds no room in /dev/shm for its shared memory talks over UDP
# alone, with a warning, instead of dying of SIGBUS inside Fast DDS (Fast DDS writes the whole 16 MB
# segment as it makes it; docker gives a container 64 MB of /dev/shm, and a participant holds a
# departed peer's segment of the same container until it sees the peer gone: the secured compose
# demo's third sniffer died so, 2 runs of 35). In a mount namespace of its own with a 20 MB /dev/shm,
# the simulator takes 16 MB and the sniffer started after it finds 4 MB: it must still get a frame.
# usage: small_shm.sh BIN_DIR SCENARIO DOMAIN
# Exits 77 (skipped) where no mount namespace can be made (not root, no unshare).
set -uo pipefail
bin=$1 scenario=$2 domain=$3
skip() { echo "small_shm.sh: skipped: $*"; exit 77; }
fail() { echo "small_shm.sh: FAIL: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || skip "a mount namespace with a small /dev/shm needs root"
command -v unshare > /dev/null || skip "no unshare (Debian: util-linux)"
unshare --mount true 2> /dev/null || skip "unshare --mount is not allowed here"

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Inside: a private 20 MB /dev/shm, the simulator, then once its segment is made, the sniffer.
unshare --mount bash -s "$bin" "$scenario" "$domain" "$out" > "$out/inside.log" 2>&1 <<'INSIDE'
set -uo pipefail
bin=$1 scenario=$2 domain=$3 out=$4
mount --make-rprivate / && mount -t tmpfs -o size=20m tmpfs /dev/shm || { echo "no tmpfs on /dev/shm"; exit 3; }
export NAVINT_DOMAIN=$domain
"$bin/navint-simulator" "$scenario" --duration 60 > "$out/simulator.log" 2>&1 &
sim=$!
for _ in $(seq 1 100); do ls /dev/shm | grep -qE '^fastrtps_[0-9a-f]{16}$' && break; sleep 0.1; done
echo "/dev/shm with the simulator: $(df -k /dev/shm | awk 'NR == 2 {print $3 " kB used, " $4 " kB free"}')"
timeout 60 "$bin/navint" spy echo navint/world/state --once --json --field frame --timeout 30 > "$out/frame.txt" 2> "$out/spy.log"
echo "spy exit $?"
kill -INT "$sim"; wait "$sim"
INSIDE
rc=$?
cat "$out/inside.log"
[ "$rc" -ne 3 ] || skip "no tmpfs could be mounted on /dev/shm in the namespace"
grep -q "talks over UDP only" "$out/simulator.log" && fail "the simulator found no room either: $(cat "$out/simulator.log")"
grep -q "spy exit 0" "$out/inside.log" || fail "the sniffer got no frame: $(tail -n 3 "$out/spy.log")"
grep -qE '^[0-9]+$' "$out/frame.txt" || fail "the sniffer printed no frame number: $(head -c 200 "$out/frame.txt")"
grep -q "has [0-9.]* MB free, less than the [0-9.]* MB of shared memory a participant makes; this one talks over UDP only" \
  "$out/spy.log" || fail "the sniffer did not say it went without shared memory: $(tail -n 3 "$out/spy.log")"
echo "small_shm.sh: the sniffer, with no room in /dev/shm, got frame $(cat "$out/frame.txt") over UDP and said why: PASS"
