# Sourced by the system tests of whole-system runs (faults.sh, soak.sh, lockstep.sh). Expects $test_name
# (the prefix of every line), $out (the folder of the services' logs) and $bin; sets the EXIT trap.
start=$SECONDS
# At exit: every background job killed, and its children (a `timeout` killed with SIGKILL leaves
# its command running, which would go on publishing into the next test on this domain). With
# NAVINT_KEEP_LOGS=DIR the services' logs are kept in DIR/<pid of the test> first.
stop_everything() {
  local jobs_left
  jobs_left=$(jobs -p)
  [ -n "$jobs_left" ] && kill -9 $jobs_left $(for j in $jobs_left; do pgrep -P "$j"; done) 2>/dev/null
  if [ -n "${NAVINT_KEEP_LOGS:-}" ]; then
    mkdir -p "$NAVINT_KEEP_LOGS/$$" && cp -r "$out"/. "$NAVINT_KEEP_LOGS/$$/"
  fi
  rm -rf "$out"
}
trap stop_everything EXIT
say() { echo "$test_name: +$((SECONDS - start)) s: $*"; }
# The reason is printed before the logs' tails and again after them, where a log cut to its ends shows it.
fail() {
  echo "$test_name: +$((SECONDS - start)) s: FAIL: $*" >&2
  tail -n 15 "$out"/*.log >&2
  echo "$test_name: FAIL (the logs' tails above): $*" >&2
  exit 1
}

# Fails unless every alert the simulator and the planner wrote (their closing counts) is in
# $out/alerts.mcap, a recorder's; sets alerts_written.
check_alerts_recorded() {
  local sim plan recorded
  sim=$(grep -oE '[0-9]+ alerts, [0-9]+ commands applied' "$out/simulator.log" | grep -oE '^[0-9]+')
  plan=$(sed -nE 's/.* bad views, ([0-9]+) alerts.*/\1/p' "$out/planner.log" | tail -n 1)
  recorded=$("$bin/navint" mcap cat "$out/alerts.mcap" --topics navint/alerts | wc -l)
  say "alerts: simulator ${sim:-?} + planner ${plan:-?} written, $recorded recorded"
  [ -n "$sim" ] && [ -n "$plan" ] && [ "$recorded" -eq $((sim + plan)) ] \
    || fail "an alert was lost: ${sim:-?} + ${plan:-?} written, $recorded recorded"
  alerts_written=$((sim + plan))
}

# The simulator's closing count of commands that never arrived (after each source's first).
commands_missed() { grep -oE 'rejected, [0-9]+ missed' "$out/simulator.log" | grep -oE '[0-9]+'; }
