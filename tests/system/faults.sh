#!/usr/bin/env bash
# System tests of faults, with every service as its own process on one private DDS domain (issue 10):
#   kill       each of the controller, visibility, recognizer and planner is killed with SIGKILL in
#              turn and restarted: the simulator and the others keep running; the simulator notices
#              the death within the participant lease; the restarted service gets the map and agent
#              info as a late joiner and frames again within 2 s of its start.
#   loss PCT   PCT% of the datagrams every process sends dropped at random (NAVINT_FAULTS, Fast DDS's
#              test transport, UDP only): the reliable topics lose nothing (map and agent info reach
#              every service; every alert written reaches a recorder); commands and frames are counted.
#   partition  all traffic cut (NAVINT_FAULTS' partition file) for 6 s and healed: every service is
#              lost within the lease and rematched within 5 s of the heal.
#   stall      the simulator stopped (SIGSTOP) for 3 s and resumed, its lease 10 s so that it stays
#              matched: every reader of frames warns of the missed deadline (1 s) and says when
#              samples come again, with the silence's length; nobody loses the simulator. (That a
#              silence is warned of once is Watchdog.*'s, where no busy machine can add another.)
# Times come from the services' own log lines (spdlog's millisecond stamps, NAVINT_LOG_LEVEL=debug).
# usage: faults.sh BIN_DIR SCENARIO DOMAIN kill|loss PCT|partition|stall
set -uo pipefail
bin=$1 scenario=$2 domain=$3 mode=$4 pct=${5:-0}
out=$(mktemp -d)
export NAVINT_DOMAIN=$domain NAVINT_LOG_LEVEL=debug
test_name="faults.sh $mode"
source "$(dirname "$0")/lib.sh"
now() { date +%s.%N; }
# The epoch time of the first line of FILE matching PATTERN at or after EPOCH, or nothing. navint's
# log lines start "[HH:MM:SS.mmm L]" (local time, common/src/logging.cpp): the day is EPOCH's.
log_time() {
  python3 - "$@" <<'PY'
import datetime, re, sys
path, pattern, after = sys.argv[1], re.compile(sys.argv[2]), float(sys.argv[3])
day = datetime.datetime.fromtimestamp(after).date()
for line in open(path, errors="replace"):
    m = re.match(r"\[(\d\d):(\d\d):(\d\d\.\d{3}) ", line)
    if not m or not pattern.search(line):
        continue
    t = datetime.datetime(day.year, day.month, day.day, int(m.group(1)), int(m.group(2))).timestamp() + float(m.group(3))
    if t < after - 43200:
        t += 86400  # past midnight
    if t >= after - 0.001:  # the log's milliseconds are truncated
        print(f"{t:.3f}")
        break
PY
}
# The seconds in "<topic>: first sample received S s after start" of a log, or nothing.
first_received() { grep -oE "$2: first sample received [0-9.]+ s" "$1" | head -1 | grep -oE '[0-9]+\.[0-9]+'; }
lt() { python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) <= float(sys.argv[2]) else 1)" "$1" "$2"; }
# within FILE PATTERN SINCE BAR WHAT: the first line of FILE matching PATTERN after SINCE came within
# BAR seconds; says after how long, or fails naming WHAT.
within() {
  local at delay
  at=$(log_time "$1" "$2" "$3")
  [ -n "$at" ] || fail "$5: not seen"
  delay=$(python3 -c "print(f'{$at - $3:.2f}')")
  lt "$delay" "$4" || fail "$5: after $delay s (bar: $4 s)"
  say "  $5: after $delay s"
}
alive() { kill -0 "$1" 2>/dev/null; }

case $mode in
  kill) duration=75 ;;
  loss) duration=45; export NAVINT_FAULTS="loss=$pct" ;;
  partition) duration=45; export NAVINT_FAULTS="partition=$out/cut" ;;
  stall) duration=30 ;;
  *) echo "usage: faults.sh BIN_DIR SCENARIO DOMAIN kill|loss PCT|partition|stall" >&2; exit 2 ;;
esac
sim_env=()
if [ "$mode" = stall ]; then
  # The simulator's participant announces a 10 s lease: stopped for 3 s it is stuck, not dead.
  cat > "$out/long_lease.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="long_lease" is_default_profile="true">
    <rtps>
      <builtin>
        <discovery_config>
          <leaseDuration><sec>10</sec></leaseDuration>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
    </rtps>
  </participant>
</profiles>
XML
  sim_env=(env FASTRTPS_DEFAULT_PROFILES_FILE="$out/long_lease.xml")  # the participant's default profile
fi

declare -A pid cmd
cmd[controller]="$bin/navint-controller $scenario"
cmd[visibility]="$bin/navint-visibility"
cmd[recognizer]="$bin/navint-recognizer --backend cpu"
cmd[planner]="$bin/navint-planner"
services=(controller visibility recognizer planner)
launch() {  # launch SERVICE LOGNAME
  ${cmd[$1]} > "$out/$2.log" 2>&1 &
  pid[$1]=$!
}

if [ "$mode" = loss ]; then
  "$bin/navint" record -o "$out/alerts.mcap" navint/alerts navint/world/map navint/world/agents > "$out/record.log" 2>&1 &
  recorder=$!
fi
for s in "${services[@]}"; do launch "$s" "$s"; done
say "simulator: $duration s of $(basename "$scenario") in real time${NAVINT_FAULTS:+, NAVINT_FAULTS=$NAVINT_FAULTS}"
timeout $((duration + 60)) "${sim_env[@]}" "$bin/navint-simulator" "$scenario" --mode realtime --duration "$duration" \
  --wait-for-controller --wait-for-readers 4 > "$out/simulator.log" 2>&1 &
sim=$!
for _ in $(seq 1 300); do grep -q "first sample written" "$out/simulator.log" && break; sleep 0.1; done
grep -q "first sample written" "$out/simulator.log" || fail "the simulator did not start publishing within 30 s"

case $mode in
kill)
  sleep 6
  for s in "${services[@]}"; do
    { kill -9 "${pid[$s]}"; wait "${pid[$s]}"; } 2>/dev/null
    killed=$(now)
    say "killed the $s (pid ${pid[$s]})"
    sleep 3
    within "$out/simulator.log" "participant 'navint-$s' lost" "$killed" 3.0 "the simulator noticed the death (lease 2 s)"
    alive "$sim" || fail "the simulator stopped after the $s was killed"
    for o in "${services[@]}"; do [ "$o" = "$s" ] || alive "${pid[$o]}" || fail "the $o stopped after the $s was killed"; done
    launch "$s" "$s.restarted"
    sleep 5
    # What the first incarnation received, the restarted one received too: the map and agent info
    # as a late joiner, and frames again within 2 s of its start.
    for topic in $(grep -oE "navint/[a-z/]+: first sample received" "$out/$s.log" | cut -d: -f1 | sort -u); do
      t=$(first_received "$out/$s.restarted.log" "$topic")
      [ -n "$t" ] || fail "the restarted $s never received $topic"
      case $topic in navint/world/state | navint/visibility/views) lt "$t" 2.0 || fail "the restarted $s's first $topic came $t s after its start (bar: 2 s)" ;; esac
      say "  restarted $s: $topic after $t s"
    done
    # And its output again: views at once, intentions at the next symbol step (every 2 s of the scenario).
    case $s in visibility) topic=navint/visibility/views bar=2.0 ;; recognizer) topic=navint/intent/low bar=4.0 ;;
      planner) topic=navint/intent/high bar=4.0 ;; *) topic= ;; esac
    if [ -n "$topic" ]; then
      t=$(grep -oE "$topic: first sample written [0-9.]+ s" "$out/$s.restarted.log" | grep -oE '[0-9]+\.[0-9]+')
      [ -n "$t" ] || fail "the restarted $s never wrote $topic"
      lt "$t" "$bar" || fail "the restarted $s's first $topic was written $t s after its start (bar: $bar s)"
      say "  restarted $s: wrote $topic after $t s"
    fi
  done
  ;;
loss)
  sleep $((duration - 5))
  ;;
partition)
  sleep 8
  cut=$(now) # taken before the cut and the heal: what they cause cannot come before the time
  touch "$out/cut"
  say "partitioned every process"
  sleep 6
  alive "$sim" || fail "the simulator stopped during the partition"
  for s in "${services[@]}"; do
    within "$out/simulator.log" "participant 'navint-$s' lost" "$cut" 3.0 "the simulator lost the $s (lease 2 s)"
  done
  # Before the lease ran out, the readers of frames had warned of the silence (DDS deadline, 1 s).
  for s in visibility recognizer planner; do
    grep -q "navint/world/state: no sample for 1.0 s" "$out/$s.log" || fail "the $s did not warn of the frames' silence"
  done
  healed=$(now)
  rm -f "$out/cut"
  say "healed"
  sleep 7
  for s in "${services[@]}"; do
    within "$out/$s.log" "navint/world/state: a writer joined" "$healed" 5.0 "the $s rematched the simulator's frames"
  done
  ;;
stall)
  sleep 6
  simulator=$(pgrep -P "$sim" -f navint-simulator) || fail "no simulator process under timeout (pid $sim)"
  stopped=$(now)
  kill -STOP "$simulator"
  say "stopped the simulator (SIGSTOP, pid $simulator) for 3 s"
  sleep 3
  resumed=$(now)
  kill -CONT "$simulator"
  say "resumed it"
  sleep 3
  for s in visibility recognizer planner; do
    within "$out/$s.log" "navint/world/state: no sample for 1.0 s" "$stopped" 2.0 "the $s warned of the silence (deadline 1 s)"
    within "$out/$s.log" "navint/world/state: samples again after" "$resumed" 1.5 "the $s said when frames came again"
    silence=$(grep -oE "navint/world/state: samples again after [0-9.]+ s" "$out/$s.log" | head -1 | grep -oE '[0-9]+\.[0-9]+')
    lt 2.5 "$silence" && lt "$silence" 4.5 || fail "the $s measured a silence of $silence s for a 3 s stop"
    ! grep -q "participant 'navint-simulator' lost" "$out/$s.log" || fail "the $s lost the stopped simulator (lease 10 s)"
    say "  the $s: a silence of $silence s, the simulator never lost"
  done
  ;;
esac

wait "$sim"
rc=$?
[ "$rc" -eq 0 ] || fail "the simulator exited with $rc"
frames=$(grep -oE '[0-9]+ frames, [0-9.]+ s simulated' "$out/simulator.log" | grep -oE '^[0-9]+')
[ "${frames:-0}" -eq $((duration * 30)) ] || fail "the simulator published ${frames:-no} frames, not $((duration * 30))"
sleep 1
for s in "${services[@]}"; do kill -INT "${pid[$s]}" 2>/dev/null; done
for s in "${services[@]}"; do wait "${pid[$s]}" || fail "the $s exited with $? at the end"; done
say "simulator: $frames frames, never stopped; every service ran to the end"

if [ "$mode" = loss ]; then
  kill -INT "$recorder"; wait "$recorder"
  for s in "${services[@]}"; do
    for topic in navint/world/map navint/world/agents; do
      grep -q "$topic: first sample received" "$out/$s.log" && say "  the $s received $topic"
    done
  done
  for s in visibility planner; do
    grep -q "navint/world/agents: first sample received" "$out/$s.log" || fail "the $s never received the agent info"
  done
  grep -q "navint/world/map: first sample received" "$out/visibility.log" || fail "the visibility service never received the map"
  check_alerts_recorded
  [ "$alerts_written" -gt 0 ] || fail "no alerts at all: nothing was tested"
  applied=$(grep -oE '[0-9]+ commands applied' "$out/simulator.log" | grep -oE '^[0-9]+')
  missed=$(commands_missed)
  sent=$(grep -oE '[0-9]+ commands sent' "$out/controller.log" | grep -oE '^[0-9]+')
  say "commands: $sent sent, $applied applied, ${missed:-?} missed after the first that arrived (the rest were sent before the writer matched)"
  [ "${applied:-0}" -gt 0 ] || fail "no command applied: nothing was tested"
  [ "${missed:-1}" -eq 0 ] || fail "${missed:-?} commands lost after the controller's writer matched"
  for s in visibility recognizer; do
    say "$s: $(grep -oE '[0-9]+ frames received[^;]*' "$out/$s.log" | tail -1)"
  done
fi
say "ok"
