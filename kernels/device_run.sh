#!/usr/bin/env bash
# One call on a GPU host (see kernels/PERF.md): the CUDA parity tests, compute-sanitizer over
# them, `navint bench recognize` for every backend and size with the Figure 4.3 plot, and the
# PyTorch peer on the same card; with PIPELINE=N, the services as processes at N ships (one and two
# recognizer shards on the GPU, no visibility service); with EVERY=N,M,… the same at each size with
# recognition on every frame (bench pipeline --every-frame: recognition throughput). Expects the binaries and their shared libraries in .devbin/
# (made on the build machine: `kernels/device_run.sh --pack`), writes logs and results to $OUT.
# With AB_PIPELINE=DIR as well, the EVERY sizes run with .devbin's services and .devbin/DIR's in turn.
# PIPE_THREADS=N: bench pipeline's --threads (the planner's networks on N threads; default 1); with
# AB_PIPELINE a list (1,8): .devbin's services once at each.
set -uo pipefail
cd "$(dirname "$0")/.."
if [[ "${1:-}" == "--pack" ]]; then
    rm -rf .devbin && mkdir -p .devbin/lib
    bins=(navint navint_kernel_tests navint-simulator navint-visibility navint-recognizer navint-planner)
    for b in "${bins[@]}"; do strip -o ".devbin/$b" "build/bin/$b"; done
    for l in $(cd build/bin && ldd "${bins[@]}" | awk '/=>/{print $3}' | sort -u |
               grep -v 'libc.so\|libm.so\|libgcc_s'); do cp -L "$l" .devbin/lib/; done
    du -sh .devbin
    exit 0
fi
# The device tool brings back at most 8 files from $OUT: everything is written to $OUT/run/ and, at
# the end, packed into $OUT/device_run.tgz beside copies of the benchmark's rows, the peer's and the plot.
FINAL=${OUT:-/tmp/navint-device}
OUT="$FINAL/run"
mkdir -p "$OUT"
pack_results() {
    cp "$OUT"/bench.jsonl "$OUT"/torch.jsonl "$OUT"/fig43.svg "$FINAL"/ 2>/dev/null
    tar czf "$FINAL/device_run.tgz" -C "$OUT" . && rm -rf "$OUT"
}
trap pack_results EXIT
export LD_LIBRARY_PATH="$PWD/.devbin/lib"
export NAVINT_SCENARIOS="$PWD/scenarios"
AGENTS=${AGENTS:-10,32,100,316,1000,3162,10000}  # BACKENDS (serial,cpu,cuda), SECS, SANITIZE=0, TESTS=0, PEER=0, AB=NAME, PROFILE=N (ncu at N ships) also
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.sm,clocks.mem --format=csv | tee "$OUT/gpu.txt"
if [[ "${ONLY:-}" != pipelines ]]; then  # ONLY=pipelines: the PIPELINE and EVERY runs alone (a second call)
if [[ "${TESTS:-1}" != 0 ]]; then  # TESTS=0: no parity tests (nor compute-sanitizer)
echo "== parity tests"
.devbin/navint_kernel_tests 2>&1 | tee "$OUT/tests.log" | tail -5
fi
if [[ "${TESTS:-1}" != 0 && "${SANITIZE:-1}" != 0 ]]; then
    echo "== compute-sanitizer (memcheck) over the parity test"
    timeout 300 compute-sanitizer --tool memcheck --error-exitcode 9 .devbin/navint_kernel_tests \
        --gtest_filter='CudaCore.*' >"$OUT/sanitizer.log" 2>&1
    echo "compute-sanitizer exit $?"; tail -3 "$OUT/sanitizer.log"
fi
echo "== bench recognize"
FLEETS=$(mktemp -d)
.devbin/navint bench recognize --backends "${BACKENDS:-serial,cpu,cuda}" --agents "$AGENTS" --seconds "${SECS:-0.5}" --json \
    --plot "$OUT/fig43.svg" --fleets "$FLEETS" | tee "$OUT/bench.jsonl"
if [[ "${PEER:-1}" != 0 ]]; then  # PEER=0: not the PyTorch peer
echo "== torch peer (the same fleets; its pairs recognized per step compared with navint's)"
PYTHONUNBUFFERED=1 python3 tools/torch_peer.py --agents "$AGENTS" --seconds "${SECS:-0.5}" --fleets "$FLEETS" \
    --navint "$OUT/bench.jsonl" | tee "$OUT/torch.jsonl"
fi
rm -rf "$FLEETS"
if [[ -n "${AB:-}" ]]; then  # AB=NAME: .devbin/navint against .devbin/NAME (a variant build), rounds interleaved
    for round in 1 2 3; do
        for b in navint "$AB"; do
            echo "== A/B round $round: $b, bench recognize --backends cuda --agents ${AB_AGENTS:-1000,10000}"
            .devbin/$b bench recognize --backends cuda --agents "${AB_AGENTS:-1000,10000}" --seconds 1 --json |
                tee -a "$OUT/ab_$b.jsonl"
        done
    done
fi
if [[ -n "${PROFILE:-}" ]]; then
    # A frame is up to eight chunks of five kernels each (step, count, the scan's two, gather): 40
    # step kernels skipped are at least five frames, past the first (no filter state to read yet).
    echo "== ncu: 2 step kernels after the first 40 (five frames or more) at ${PROFILE} ships, then the other kernels of one chunk (clocks left alone)"
    timeout 240 ncu --clock-control none --kernel-name regex:step_kernel --launch-skip 40 --launch-count 2 \
        --section SpeedOfLight --section Occupancy --section MemoryWorkloadAnalysis \
        .devbin/navint bench recognize --backends cuda --agents "$PROFILE" --seconds 0.05 >"$OUT/ncu.txt" 2>&1
    step_rc=$?
    timeout 240 ncu --clock-control none --kernel-name regex:"count_kernel|gather_kernel|DeviceScan" --launch-skip 160 \
        --launch-count 4 --section SpeedOfLight .devbin/navint bench recognize --backends cuda --agents "$PROFILE" \
        --seconds 0.05 >>"$OUT/ncu.txt" 2>&1
    echo "ncu exit $step_rc (step kernels), $? (the others)"
    grep -E "step_kernel|gather_kernel|count_kernel|Device[A-Za-z]*Kernel|Duration|DRAM Throughput|Memory Throughput|L2 Hit|Achieved Occupancy" "$OUT/ncu.txt" | head -60
fi
fi
# The device memory each process holds while a pipeline runs, sampled every second:
# watch_memory NAME & watcher=$! … then report_memory NAME (stops the watcher, prints each process's largest).
watch_memory() {
    while sleep 1; do nvidia-smi --query-compute-apps=pid,process_name,used_memory --format=csv,noheader >>"$OUT/gpu_mem_$1.txt"; done
}
report_memory() {
    kill "$watcher"; wait "$watcher" 2>/dev/null
    echo "device memory (largest per process):"
    sort -t, -k3 -n "$OUT/gpu_mem_$1.txt" | awk -F, '{m[$1]=$0} END {for (p in m) print m[p]}'
}
if [[ -n "${PIPELINE:-}" ]]; then
    for shards in 1 2; do
        echo "== bench pipeline: ${PIPELINE} ships, cuda, ${shards} shard(s) on the one GPU, no visibility"
        watch_memory "pipeline_$shards" & watcher=$!
        timeout 120 .devbin/navint bench pipeline --agents "$PIPELINE" --duration 20 --backend cuda --no-visibility \
            --shards "$shards" --json 2>"$OUT/pipeline_$shards.err" | tee "$OUT/pipeline_$shards.json"
        echo "exit $?"
        report_memory "pipeline_$shards"
    done
fi
if [[ -n "${EVERY:-}" && -n "${AB_PIPELINE:-}" ]]; then
    # AB_PIPELINE=DIR: the services of .devbin against those of .devbin/DIR (a variant build: its own
    # navint, navint-simulator, navint-recognizer and navint-planner), one shard, AB_ROUNDS (2) rounds.
    # .devbin's run once per count in PIPE_THREADS (a list: 1,8), the variant's without --threads
    # (a build from before it may not have the option) unless VARIANT_THREADS=N gives it. VIEWS=1:
    # with the visibility service (local views: the recognizer's steps over the pairs in view).
    vis=(--no-visibility) vis_name="no visibility"
    if [[ "${VIEWS:-0}" != 0 ]]; then vis=() vis_name="local views"; fi
    for round in $(seq "${AB_ROUNDS:-2}"); do
        for agents in ${EVERY//,/ }; do
            for run in $(p=${PIPE_THREADS:-1}; printf "head:%s " ${p//,/ }) "$AB_PIPELINE:"; do
                build=${run%%:*} threads=${run#*:}
                name=$build extra=()
                if [[ -n "${VARIANT_THREADS:-}" ]]; then name=${build}_t$VARIANT_THREADS extra=(--threads "$VARIANT_THREADS"); fi
                if [[ "$build" == head ]]; then build=. name=head_t$threads extra=(--threads "$threads"); fi
                echo "== A/B round $round: $name, bench pipeline --every-frame, ${agents} ships, one shard, $vis_name"
                timeout 150 ".devbin/$build/navint" bench pipeline --agents "$agents" --duration "${EVERY_SECS:-15}" \
                    --backend cuda "${vis[@]}" --every-frame "${extra[@]}" --json \
                    2>"$OUT/ab_every_${agents}_${name}_$round.err" |
                    tee -a "$OUT/ab_every_$name.jsonl"
                echo "exit $?"
            done
        done
    done
elif [[ -n "${EVERY:-}" ]]; then
    for agents in ${EVERY//,/ }; do
        for shards in 1 2; do
            echo "== bench pipeline --every-frame: ${agents} ships, cuda, ${shards} shard(s) on the one GPU, no visibility"
            watch_memory "every_${agents}_$shards" & watcher=$!
            timeout 150 .devbin/navint bench pipeline --agents "$agents" --duration "${EVERY_SECS:-15}" --backend cuda \
                --no-visibility --every-frame --shards "$shards" --threads "${PIPE_THREADS:-1}" --json \
                2>"$OUT/every_${agents}_$shards.err" |
                tee "$OUT/every_${agents}_$shards.json"
            echo "exit $?"
            report_memory "every_${agents}_$shards"
        done
    done
fi
