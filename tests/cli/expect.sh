#!/usr/bin/env bash
# expect.sh EXIT_CODE REGEX... -- COMMAND...: runs COMMAND, passes when it exits with EXIT_CODE and
# its output (stdout and stderr) matches every REGEX (grep -E, line by line).
set -uo pipefail
want_code=$1
shift
regexes=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do regexes+=("$1"); shift; done
[ $# -gt 0 ] && shift
output=$("$@" 2>&1)
code=$?
printf '%s\n' "$output"
if [ "$code" -ne "$want_code" ]; then
  echo "expect.sh: exit code $code, wanted $want_code" >&2
  exit 1
fi
for regex in "${regexes[@]}"; do
  # A here-string, not a pipe: grep -q stops at the first match, and printf into a closed pipe
  # would fail the test under pipefail.
  if ! grep -Eq -- "$regex" <<< "$output"; then
    echo "expect.sh: output does not match /$regex/" >&2
    exit 1
  fi
done
