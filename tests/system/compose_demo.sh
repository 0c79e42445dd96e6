#!/usr/bin/env bash
# System test of the docker-compose demo (deploy/docker-compose.yml): starts Debian's docker engine
# if none runs (as root, address pools in 198.18.0.0/15), makes the debian:bookworm base image itself
# when there is none (debootstrap --variant=minbase, then docker import: no registry is needed),
# builds the navint image from the sources, brings the demo up, checks with the sniffer that
# intentions and plans flow and that the viewer serves the scene on its port, and takes it down; then
# the same with the secured demo (deploy/docker-compose.secure.yml), where a sniffer without a
# certificate must see no writer at all.
# usage: compose_demo.sh SOURCE_DIR
# Exits 77 (skipped) only where no docker engine can start.
set -uo pipefail
src=$1
project=navinttest$$
port=$((18000 + $$ % 1000))
out=$(mktemp -d)
compose=(docker-compose -f "$src/deploy/docker-compose.yml" -p "$project")
started_dockerd=""
cleanup() {
  for f in docker-compose.yml docker-compose.secure.yml; do
    NAVINT_VIEW_PORT=$port docker-compose -f "$src/deploy/$f" -p "$project" down -v > /dev/null 2>&1
  done
  [ -n "$started_dockerd" ] && kill "$started_dockerd" 2>/dev/null
  rm -rf "$out"
}
trap cleanup EXIT
fail() { echo "compose_demo.sh: $*" >&2; NAVINT_VIEW_PORT=$port "${compose[@]}" logs --tail 20 >&2 2>/dev/null; exit 1; }
skip() { echo "compose_demo.sh: skipped: $*"; exit 77; }

command -v docker > /dev/null && command -v docker-compose > /dev/null || skip "no docker or docker-compose command (Debian: docker.io, docker-compose)"
if ! docker info > /dev/null 2>&1; then
  [ "$(id -u)" -eq 0 ] || skip "no docker engine runs, and starting one needs root"
  command -v dockerd > /dev/null || skip "no dockerd to start (Debian: docker.io)"
  dockerd --default-address-pool base=198.18.0.0/15,size=24 > "$out/dockerd.log" 2>&1 &
  started_dockerd=$!
  for _ in $(seq 1 30); do docker info > /dev/null 2>&1 && break; sleep 1; done
  docker info > /dev/null 2>&1 || skip "the docker engine did not start here: $(tail -n 3 "$out/dockerd.log" | tr '\n' ' ')"
fi

if ! docker image inspect debian:bookworm > /dev/null 2>&1; then
  command -v debootstrap > /dev/null || fail "no debian:bookworm image and no debootstrap to make one (Debian: debootstrap)"
  mirror=$(sed -n 's/^URIs: *\(http[^ ]*\/debian\)$/\1/p' /etc/apt/sources.list.d/debian.sources 2>/dev/null | head -n 1)
  echo "compose_demo.sh: making debian:bookworm with debootstrap from ${mirror:=http://deb.debian.org/debian}"
  rootfs=/var/tmp/navint-bookworm-rootfs
  rm -rf "$rootfs"
  debootstrap --variant=minbase bookworm "$rootfs" "$mirror" > "$out/debootstrap.log" 2>&1 \
    || fail "debootstrap failed: $(tail -n 3 "$out/debootstrap.log")"
  tar -C "$rootfs" -c . | docker import - debian:bookworm > /dev/null || fail "docker import failed"
  rm -rf "$rootfs"
fi

echo "compose_demo.sh: building the image (the sources, compiled inside; minutes)"
NAVINT_VIEW_PORT=$port "${compose[@]}" build > "$out/build.log" 2>&1 || { tail -n 30 "$out/build.log" >&2; fail "docker-compose build failed"; }
# The sniffer inside the viewer's container; `spy_wait` seconds for discovery and a sample (a secured
# sniffer first authenticates with every participant).
# Secured, a second sniffer is tried when the first finds nothing: now and then (5 sniffers of some
# 180, 2026-12-24) a secured sniffer authenticated with all six participants never learns one's
# writer, and a new participant finds it at once. `navint spy` now starts over as a new participant
# itself after 30 s of that (--renew; in 60 secured runs 5 sniffers of 120 did, and found the writer
# 31-33 s in), so the second sniffer is a last resort. When both fail, the diagnostics below say
# more: in the one such run of 90 the planner had never got the ships' list (navint/world/agents,
# now written again every 5 s) and published nothing. The cause inside Fast DDS 2.9.1 is not
# established (deploy/README.md).
exec 9>&2  # the test's own stderr, for notes from inside redirected calls
spy_once() { NAVINT_VIEW_PORT=$port "${compose[@]}" exec -T viewer timeout $((spy_wait + 30)) navint spy "$@" --timeout "$spy_wait"; }
spy() {
  spy_once "$@" && return 0
  [ "$secured" = 1 ] || return 1
  echo "compose_demo.sh: the secured sniffer found nothing ($(tail -n 1 "$out/spy.log")); a second one" >&9
  spy_once "$@" && return 0
  # For whoever reads the failure: which participants a third sniffer meets (authenticated ones
  # only, with security on) and their endpoints.
  echo "compose_demo.sh: the participants a third secured sniffer meets:" >&9
  NAVINT_VIEW_PORT=$port "${compose[@]}" exec -T viewer timeout 60 navint spy participants --discovery 10 >&9 2>&9
  # Which of the intentions flow to this sniffer (the recognizer's to the planner, the planner's out),
  # then what the recognizer and planner say they received and sent: SIGINT makes each print its counts.
  echo "compose_demo.sh: samples per second a fourth secured sniffer gets:" >&9
  NAVINT_VIEW_PORT=$port "${compose[@]}" exec -T viewer timeout 90 navint spy hz navint/intent/low navint/intent/high \
    --discovery 10 --timeout 30 --window 10 >&9 2>&9
  NAVINT_VIEW_PORT=$port "${compose[@]}" kill -s INT recognizer planner > /dev/null 2>&1
  sleep 3
  echo "compose_demo.sh: the recognizer's and the planner's logs, stopped with SIGINT:" >&9
  NAVINT_VIEW_PORT=$port "${compose[@]}" logs --no-color --tail 40 recognizer planner >&9 2>&9
  return 1
}
spy_failed() { fail "$1 ($(tail -n 3 "$out/spy.log" | tr '\n' ' '))"; }
# demo FILE WHAT: brings the demo of deploy/FILE up, checks it, takes it down.
demo() {
  compose=(docker-compose -f "$src/deploy/$1" -p "$project")
  spy_wait=45 secured=0
  [ "$1" = docker-compose.secure.yml ] && spy_wait=90 secured=1
  NAVINT_VIEW_PORT=$port "${compose[@]}" up -d --no-build > "$out/up.log" 2>&1 || { cat "$out/up.log" >&2; fail "$2: docker-compose up failed"; }
  # The first sample with pairs: the recognizer's first step may come before the visibility
  # service's first views (the secured demo's sniffer once got that step: no pairs in view yet).
  spy echo navint/intent/low --once --json --filter 'pairs.*.actor>=0' > "$out/low.json" 2> "$out/spy.log" \
    || spy_failed "$2: no intentions on navint/intent/low"
  python3 -c 'import json,sys; s=json.loads(open(sys.argv[1]).readline())["sample"]; assert s["pairs"], s' "$out/low.json" \
    || fail "$2: the recognizer's sample holds no pairs"
  spy echo navint/intent/high --once --json > "$out/high.json" 2> "$out/spy.log" || spy_failed "$2: no planner output on navint/intent/high"
  for _ in $(seq 1 30); do
    curl -sf "http://127.0.0.1:$port/snapshot" > "$out/snapshot.json" && \
      python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["state"] and s["state"]["agents"] and s["map"]' "$out/snapshot.json" 2>/dev/null && break
    sleep 1
  done
  python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["state"]["agents"]' "$out/snapshot.json" 2>/dev/null \
    || fail "$2: the viewer at port $port shows no ships"
  ships=$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["state"]["agents"]))' "$out/snapshot.json")
  containers=$(NAVINT_VIEW_PORT=$port "${compose[@]}" ps -q | wc -l)
  if [ "$1" = docker-compose.secure.yml ]; then
    # Without a certificate, on the same network: no writer is discovered (nothing unencrypted either).
    if NAVINT_VIEW_PORT=$port "${compose[@]}" exec -T -e NAVINT_SECURITY_DIR= viewer timeout 60 \
      navint spy echo navint/world/state --once --json --timeout 10 > "$out/intruder.json" 2> "$out/intruder.log"; then
      fail "$2: a sniffer without a certificate received frames: $(head -c 300 "$out/intruder.json")"
    fi
    grep -q "no writer of navint/world/state" "$out/intruder.log" \
      || fail "$2: the sniffer without a certificate failed otherwise: $(tail -n 3 "$out/intruder.log")"
  fi
  NAVINT_VIEW_PORT=$port "${compose[@]}" down -v > /dev/null 2>&1 || fail "$2: docker-compose down failed"
  echo "compose_demo.sh: ok: $2: $containers containers, intentions and plans on the wire, the viewer on port $port showed $ships ships"
}
demo docker-compose.yml "the demo"
demo docker-compose.secure.yml "the secured demo (a sniffer without a certificate saw no writer)"
