#!/usr/bin/env bash
# System test: `navint view` in headless Chromium — live beside a running `navint run` (the page loads,
# ships appear, a screenshot is taken), and playing an MCAP recording of that run.
# Exits 77 (skipped) where no chromium is installed.
# usage: view_chromium.sh BIN_DIR SCENARIO DOMAIN PORT
set -uo pipefail
bin=$1 scenario=$2 domain=$3 port=$4
browser=$(command -v chromium || command -v chromium-browser || true)
[ -n "$browser" ] || { echo "view_chromium.sh: no chromium here (apt-get install chromium): skipped"; exit 77; }
out=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$out"' EXIT
export NAVINT_DOMAIN=$domain
fail() { echo "view_chromium.sh: $*" >&2; for f in "$out"/*.log; do echo "== $f"; tail -n 5 "$f"; done >&2; exit 1; }
chrome() { timeout 60 "$browser" --headless=new --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$out/profile" \
  --window-size=1280,800 --virtual-time-budget=4000 "$@" 2>>"$out/chromium.log"; }

"$bin/navint" record -o "$out/run.mcap" --duration 14 > "$out/record.log" 2>&1 &
"$bin/navint" run "$scenario" --duration 20 --quiet-alerts > "$out/run.log" 2>&1 &
"$bin/navint" view --port "$port" --seconds 30 > "$out/view.log" 2>&1 &
for _ in $(seq 1 100); do
  curl -sf "http://127.0.0.1:$port/snapshot" 2>/dev/null | grep -q '"frame"' && break
  sleep 0.2
done
curl -sf "http://127.0.0.1:$port/snapshot" | grep -q '"frame"' || fail "the view's snapshot never showed a frame"
chrome --screenshot="$out/live.png" "http://127.0.0.1:$port/" > /dev/null
[ "$(stat -c %s "$out/live.png" 2>/dev/null || echo 0)" -gt 20000 ] || fail "no screenshot (or an empty one)"
chrome --dump-dom "http://127.0.0.1:$port/" > "$out/live.html"
grep -qE 'id="status">t=[0-9.]+ s · frame [0-9]+ · ships: 25' "$out/live.html" || fail "the page shows no ships: $(grep -o 'id="status">[^<]*' "$out/live.html")"
grep -q "NV Guardian" "$out/live.html" || fail "the page lists no naval vessel's threat"
[ -n "${NAVINT_VIEW_SCREENSHOT:-}" ] && cp "$out/live.png" "$NAVINT_VIEW_SCREENSHOT"
wait %1 || fail "navint record failed"

# The recording, played into the page at once.
"$bin/navint" view --mcap "$out/run.mcap" --rate 0 --port $((port + 1)) --seconds 20 > "$out/replay_view.log" 2>&1 &
sleep 1
chrome --dump-dom "http://127.0.0.1:$((port + 1))/" > "$out/replay.html"
grep -qE 'id="status">t=[0-9.]+ s · frame [0-9]+ · ships: 25' "$out/replay.html" || fail "the played recording shows no ships"
echo "view_chromium.sh: ok"
