#!/usr/bin/env bash
# The PyTorch peer (tools/torch_peer.py) recognizes the very fleet navint does and finds the same
# number of pairs with an intention at every step: navint bench recognize --fleets writes the
# frames and its counts, the peer runs on the CPU (PyTorch's CPU build, Debian's python3-torch)
# and compares. Skipped (exit 77) where no python3 here imports torch: CI has none, the GPU hosts do.
# Usage: torch_peer_agrees.sh NAVINT SOURCE_DIR
set -euo pipefail
navint=$1 source=$2
python=
for p in python3 /usr/bin/python3; do
    if command -v "$p" >/dev/null && "$p" -c 'import torch' 2>/dev/null; then python=$p; break; fi
done
if [[ -z "$python" ]]; then echo "SKIP: no python3 with PyTorch here (Debian: python3-torch)"; exit 77; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$navint" bench recognize --backends cpu --agents 10,47 --seconds 0.2 --json --fleets "$work/fleets" >"$work/navint.jsonl"
for n in 10 47; do
    size=$(stat -c %s "$work/fleets/fleet_$n.f64")
    [[ $size -eq $((16 * n * 5 * 8)) ]] || { echo "fleet_$n.f64: $size bytes, expected $((16 * n * 40))"; exit 1; }
done
"$python" "$source/tools/torch_peer.py" --device cpu --agents 10,47 --seconds 0.2 --models "$source/scenarios/models/default.json" \
    --fleets "$work/fleets" --navint "$work/navint.jsonl" | tee "$work/peer.jsonl"
"$python" - "$work/peer.jsonl" <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if '"backend"' in l]
assert len(rows) == 2, rows
for r in rows:
    assert r["steps_compared"] == 64, r
    assert r["navint_recognized"] > 0, r
    assert r["steps_same_count"] == r["steps_compared"], f"{r['agents']} ships: counts differ: {r}"
print("the peer agrees with navint at every step")
PY
