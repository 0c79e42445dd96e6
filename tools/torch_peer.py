#!/usr/bin/env python3
"""The PyTorch peer of navint's CUDA recognizer: the same forward step and selection for every
ordered pair of N ships, written the way a researcher would today (batched tensor operations), timed
the same way as `navint bench recognize` (one whole frame, median of many, after a warm-up).

It does less than navint's frame: the symbols are drawn on the device beforehand (no symbolization
from ship states, no gating), so the ratio it gives is in PyTorch's favour. Output: one JSON object
per line, like `navint bench recognize --json`:
  {"backend": "torch", "agents": 1000, "pairs": 999000, "ms_per_frame": 4.1, "frames_per_s": 243.9}

Usage: python3 tools/torch_peer.py [--models scenarios/models/default.json] [--agents 10,32,...]
PyTorch exists on the GPU machines, not in CI; nothing else in navint needs it.
"""
import argparse
import json
import statistics
import sys

import torch


def load_models(path, device):
    doc = json.load(open(path))
    models = doc["models"]
    S = max(m["states"] for m in models)
    K = len(models[0]["b"][0])
    M = len(models)
    pi = torch.zeros(M, S, dtype=torch.float32)
    A = torch.zeros(M, S, S, dtype=torch.float32)
    Bt = torch.zeros(M, K, S, dtype=torch.float32)  # symbol-major, as navint stores it
    for m, h in enumerate(models):
        n = h["states"]
        pi[m, :n] = torch.tensor(h["pi"])
        A[m, :n, :n] = torch.tensor(h["a"])
        Bt[m, :, :n] = torch.tensor(h["b"]).T
    background = torch.tensor([m.get("intention") == "none" for m in models])
    f = doc["filter"]
    lam = f.get("forgetting", 1.0) if f["mode"] == "forgetting" else 1.0
    return dict(pi=pi.to(device), A=A.to(device), Bt=Bt.to(device), background=background.to(device),
                lam=lam, threshold=doc["threshold_per_symbol"], M=M, S=S, K=K)


def bench(models, agents, seconds, device):
    P = agents * (agents - 1)
    M, S, K = models["M"], models["S"], models["K"]
    g = torch.Generator(device=device).manual_seed(agents)
    frames = [torch.randint(0, K, (P,), device=device, generator=g) for _ in range(4)]
    alpha = torch.zeros(P, M, S, device=device)
    score = torch.zeros(P, M, device=device)
    lam, thr = models["lam"], models["threshold"]
    weight = [0.0]

    def step(k):
        nonlocal alpha, score
        sym = frames[k % len(frames)]
        b = models["Bt"][:, sym, :].permute(1, 0, 2)  # (P, M, S): each pair's emission row per model
        if k == 0:
            nxt = models["pi"].unsqueeze(0) * b
        else:
            nxt = torch.einsum("pms,mst->pmt", alpha, models["A"]) * b
        c = nxt.sum(-1)
        alpha = nxt / c.unsqueeze(-1)
        score = (0.0 if k == 0 else lam) * score + torch.log(c)
        weight[0] = lam * weight[0] + 1.0
        best, idx = score.max(-1)
        keep = (best / weight[0] >= thr) & ~models["background"][idx]
        pairs = keep.nonzero().squeeze(-1)
        confidence = 1.0 / torch.exp(score[pairs] - best[pairs].unsqueeze(-1)).sum(-1)
        return pairs.cpu(), idx[pairs].cpu(), confidence.cpu()  # the compact result on the host

    start, stop = torch.cuda.Event(enable_timing=True), torch.cuda.Event(enable_timing=True)
    k = 0
    for _ in range(5):  # warm-up: allocator, kernels' first launch
        step(k)
        k += 1
    times = []
    while len(times) < 5 or sum(times) < 1000.0 * seconds:
        start.record()
        pairs, _, _ = step(k)
        stop.record()
        torch.cuda.synchronize()
        times.append(start.elapsed_time(stop))
        k += 1
    ms = statistics.median(times)
    return {"backend": "torch", "agents": agents, "pairs": P, "ms_per_frame": round(ms, 4),
            "frames_per_s": round(1000.0 / ms, 1), "pairs_per_s": round(P * 1000.0 / ms),
            "recognized": int(pairs.numel()), "frames": len(times),
            "peak_memory_gb": round(torch.cuda.max_memory_allocated() / 1e9, 2)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--models", default="scenarios/models/default.json")
    ap.add_argument("--agents", default="10,32,100,316,1000,3162,10000")
    ap.add_argument("--seconds", type=float, default=1.0)
    args = ap.parse_args()
    if not torch.cuda.is_available():
        print("torch_peer: no CUDA device", file=sys.stderr)
        return 2
    device = torch.device("cuda")
    models = load_models(args.models, device)
    print(json.dumps({"torch": torch.__version__, "device": torch.cuda.get_device_name(0)}), flush=True)
    for n in (int(a) for a in args.agents.split(",")):
        try:
            print(json.dumps(bench(models, n, args.seconds, device)), flush=True)
        except torch.OutOfMemoryError:
            print(json.dumps({"backend": "torch", "agents": n, "pairs": n * (n - 1),
                              "skipped": "out of device memory"}), flush=True)
        torch.cuda.empty_cache()
        torch.cuda.reset_peak_memory_stats()
    return 0


if __name__ == "__main__":
    sys.exit(main())
