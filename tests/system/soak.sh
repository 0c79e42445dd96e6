#!/usr/bin/env bash
# Soak (issue 10): every service as its own process for DURATION seconds of real time. After a
# warm-up (a fifth of the run, at least 60 s) each process's resident memory grows by less than
# 1 MB per 10 minutes, and its open file descriptors and threads stay flat; no reliable sample is
# lost (every alert written reaches a recorder; no command goes missing). Samples /proc every 10 s.
# usage: soak.sh BIN_DIR SCENARIO DOMAIN [DURATION_S (default 600)]
set -uo pipefail
bin=$1 scenario=$2 domain=$3 duration=${4:-600}
out=$(mktemp -d)
export NAVINT_DOMAIN=$domain NAVINT_LOG_LEVEL=info
test_name=soak.sh
source "$(dirname "$0")/lib.sh"

declare -A pid
"$bin/navint" record -o "$out/alerts.mcap" navint/alerts > "$out/record.log" 2>&1 &
recorder=$!
"$bin/navint-controller" "$scenario" > "$out/controller.log" 2>&1 &
pid[controller]=$!
"$bin/navint-visibility" > "$out/visibility.log" 2>&1 &
pid[visibility]=$!
"$bin/navint-recognizer" --backend cpu > "$out/recognizer.log" 2>&1 &
pid[recognizer]=$!
"$bin/navint-planner" > "$out/planner.log" 2>&1 &
pid[planner]=$!
"$bin/navint-simulator" "$scenario" --mode realtime --duration "$duration" --wait-for-controller \
  --wait-for-readers 4 > "$out/simulator.log" 2>&1 &
pid[simulator]=$!
say "$duration s of $(basename "$scenario") in real time, five processes"

# One line per sample: SECONDS NAME RSS_KB FDS THREADS
sample() {
  for name in "${!pid[@]}"; do
    local p=${pid[$name]} rss threads fds
    [ -r "/proc/$p/status" ] || continue
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$p/status")
    threads=$(awk '/^Threads:/ {print $2}' "/proc/$p/status")
    fds=$(ls "/proc/$p/fd" 2>/dev/null | wc -l)
    echo "$((SECONDS - start)) $name $rss $fds $threads" >> "$out/samples.txt"
  done
}
# Sampled within the run's duration only: the simulator ends the run itself and then tears its
# participant down (half its fds and threads gone), which a sample taken then would call a change.
# Its run starts once the others are up, so none of it falls before `start + duration`.
while kill -0 "${pid[simulator]}" 2>/dev/null && ((SECONDS - start < duration)); do
  sample
  for s in controller visibility recognizer planner; do
    kill -0 "${pid[$s]}" 2>/dev/null || fail "the $s died"
  done
  sleep 10
done
wait "${pid[simulator]}" || fail "the simulator exited with $?"
for s in controller visibility recognizer planner; do kill -INT "${pid[$s]}"; done
for s in controller visibility recognizer planner; do wait "${pid[$s]}" || fail "the $s exited with $?"; done
kill -INT "$recorder"; wait "$recorder"

python3 - "$out/samples.txt" "$duration" <<'PY' || fail "a resource grew"
import collections, sys
rows = [line.split() for line in open(sys.argv[1])]
duration = float(sys.argv[2])
warm = max(60.0, duration / 5)
by = collections.defaultdict(list)
for t, name, rss, fds, threads in rows:
    by[name].append((float(t), int(rss), int(fds), int(threads)))
ok = True
print(f"soak.sh: after {warm:.0f} s of warm-up, per process: RSS (kB) first→last, growth per 10 min; fds; threads")
for name, s in sorted(by.items()):
    s = [x for x in s if x[0] >= warm]
    if len(s) < 2:
        print(f"soak.sh: {name}: too few samples"); ok = False; continue
    (t0, r0, f0, h0), (t1, r1, f1, h1) = s[0], s[-1]
    per10 = (r1 - r0) * 600.0 / max(t1 - t0, 1.0)
    fds = sorted({x[2] for x in s}); threads = sorted({x[3] for x in s})
    bad = per10 >= 1024 or len(fds) > 1 or len(threads) > 1
    ok = ok and not bad
    print(f"soak.sh: {name:11s} RSS {r0}→{r1} ({per10:+.0f} kB/10 min); fds {fds}; threads {threads}{'  <-- FAIL' if bad else ''}")
    if bad:  # when the counts changed
        changes = [x for i, x in enumerate(s) if i > 0 and x[2:] != s[i - 1][2:]]
        print(f"soak.sh: {name}: samples (s, RSS, fds, threads) {s[0]} then, where fds or threads changed, {changes}")
sys.exit(0 if ok else 1)
PY
check_alerts_recorded
missed=$(commands_missed)
say "${missed:-?} commands missed"
[ "${missed:-1}" -eq 0 ] || fail "commands went missing"
say "ok"
