#!/bin/sh
# run_fuzzer.sh FUZZER SEEDS WORK SECONDS: runs a libFuzzer target for SECONDS from the committed
# seeds (read only) plus its working corpus (WORK, kept between runs in the build folder); any crash
# fails the test and leaves crash-* in WORK.
set -eu
fuzzer=$1 seeds=$2 work=$3 seconds=$4
mkdir -p "$work"
cd "$work"
exec "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -max_len=65536 "$work" "$seeds"
