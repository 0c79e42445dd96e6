#!/usr/bin/env bash
# The close passes in `navint run scenarios/solent.json --report FILE` against `navint eval ais`
# over the same seconds: the same number of passes, of judged directions and of agreements, and
# the report's sections for an AIS replay (the pass table, the judged pairs' timeline; no
# truth-label tables).
# usage: ais_report_matches_eval.sh NAVINT REPORT SECONDS
set -uo pipefail
navint=$1 report=$2 seconds=$3
fail() { echo "ais_report_matches_eval.sh: $*" >&2; exit 1; }
[ -s "$report" ] || fail "no report at $report (cli.run_solent writes it)"
# The live world replays the recording interpolated between reports (the services take no sensor
# yet): eval ais --interpolated is what the same recognizer makes of it in-process.
expected=$("$navint" eval ais --interpolated --duration "$seconds" --json 2>/dev/null | python3 -c '
import json, sys
r = json.load(sys.stdin)
agreed = sum(n for truth, row in r["confusion"].items() for call, n in row.items() if call == truth)
print("%d close passes in the %.0f s the run covered" % (r["close_passes"], r["duration_s"]))
print("%d of %d agreed" % (agreed, r["judged"]))') || fail "navint eval ais failed"
while IFS= read -r line; do
  grep -qF "$line" "$report" || fail "the report does not say '$line' (navint eval ais does)"
  echo "both: $line"
done <<< "$expected"
grep -q "<th>A → B: truth / recognized</th>" "$report" || fail "no table of close passes"
grep -q "The judged pairs over time" "$report" || fail "no timeline of the judged pairs"
! grep -q "Key intentions against the truth" "$report" || fail "a truth-label table in a recording's report"
! grep -qE 'src=|href=' "$report" || fail "the report fetches something"
echo "ais_report_matches_eval.sh: the report judges the close passes as navint eval ais does"
