#!/usr/bin/env python3
"""The PyTorch peer of navint's CUDA recognizer: one whole recognition frame for every ordered pair of
N ships, written the way a researcher would today (batched tensor operations, eager mode), timed the
same way as `navint bench recognize` (wall time of one frame, median of many, after a warm-up).

A frame is what navint's is: both steps' ship states copied to the device, the eight evidence
variables of every pair in float64 and its symbol, the gating (range, actor speed), one forward step
of every model from the filter state kept on the device, the switching margin, the selection, and
the compact list of pairs with an intention copied back. With `--fleets DIR` (written by
`navint bench recognize --fleets DIR`) it recognizes the very same fleet as navint and, given
navint's JSON output (`--navint FILE`), compares the pairs recognized at each step with navint's.
Without it, the fleet is drawn here (same kind of traffic, other ships).

Output: one JSON object per line, like `navint bench recognize --json`:
  {"backend": "torch", "agents": 1000, "pairs": 999000, "ms_per_frame": 4.1, "frames_per_s": 243.9}

Usage: python3 tools/torch_peer.py [--models scenarios/models/default.json] [--agents 10,32,...]
       [--fleets DIR --navint bench.jsonl] [--device cuda|cpu]
PyTorch exists on the GPU machines, not in CI; nothing else in navint needs it.
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import torch

OOM = getattr(torch, "OutOfMemoryError", RuntimeError)  # torch < 2.1: a RuntimeError
FRAMES = 16  # as navint bench recognize: 16 frames replayed in a loop
RADIX = {"distance_trend": 3, "bearing_trend": 3, "actor_faces_target": 2, "target_faces_actor": 2,
         "headings_alike": 2, "relative_speed": 3, "target_aspect": 4, "closest_approach": 3,
         "actor_speed_trend": 3, "range_rate": 3, "bearing_rate": 3}


def load_models(path, device):
    doc = json.load(open(path))
    models = doc["models"]
    S = max(m["states"] for m in models)
    K = len(models[0]["b"][0])
    M = len(models)
    pi = torch.zeros(M, S, dtype=torch.float32)
    A = torch.zeros(M, S, S, dtype=torch.float32)
    Bt = torch.zeros(M, K, S, dtype=torch.float32)  # symbol-major: one row of S per model and symbol
    for m, h in enumerate(models):
        n = h["states"]
        pi[m, :n] = torch.tensor(h["pi"])
        A[m, :n, :n] = torch.tensor(h["a"])
        Bt[m, :, :n] = torch.tensor(h["b"]).T
    f = doc["filter"]
    if f["mode"] != "forgetting":
        raise SystemExit(f"{path}: the peer implements the forgetting filter only, not '{f['mode']}'")
    lam = f.get("forgetting", 1.0)
    features = []
    for spec in doc["features"]:
        t = spec["threshold"]
        rad = t * math.pi / 180.0  # as navint's deg_to_rad
        features.append(dict(name=spec["name"], radix=RADIX[spec["name"]], t=t, cos=math.cos(rad),
                             tan=math.tan(min(t, 89.999) * math.pi / 180.0)))
    return dict(pi=pi.to(device), A=A.to(device), Bt=Bt.to(device),
                background=torch.tensor([m.get("intention") == "none" for m in models], device=device),
                lam=lam, margin=f.get("switch_margin", 0.0), manoeuvre=f.get("manoeuvre_margin", 0.0),
                cos_turn=math.cos(f.get("manoeuvre_turn_deg", 20.0) * math.pi / 180.0),
                speed_change=f.get("manoeuvre_speed_mps", 1.0), manoeuvre_min=f.get("manoeuvre_min_symbols", 3),
                threshold=doc["threshold_per_symbol"],
                min_symbols=doc.get("min_symbols", 1), max_range=doc.get("max_range_m", 0.0),
                min_speed=doc.get("min_actor_speed_mps", 0.0), features=features, M=M, S=S, K=K)


def trend(delta, t):
    """0: increasing, 1: decreasing, 2: constant."""
    return torch.where(delta > t, 0, torch.where(delta < -t, 1, 2))


def symbols(F, a0, t0, a1, t1):
    """The symbol of every pair: its features, mixed radix (first most significant). Each argument is
    (P, 5): x, y, hx, hy, speed of the actor and the target before and now."""
    r0x, r0y = t0[:, 0] - a0[:, 0], t0[:, 1] - a0[:, 1]
    r1x, r1y = t1[:, 0] - a1[:, 0], t1[:, 1] - a1[:, 1]
    d0 = torch.sqrt(r0x * r0x + r0y * r0y)
    d1 = torch.sqrt(r1x * r1x + r1y * r1y)
    ahx, ahy, asp = a1[:, 2], a1[:, 3], a1[:, 4]
    thx, thy, tsp = t1[:, 2], t1[:, 3], t1[:, 4]
    sym = torch.zeros_like(d1, dtype=torch.int64)
    for f in F:
        name = f["name"]
        if name == "distance_trend":
            v = trend(d1 - d0, f["t"])
        elif name == "bearing_trend":
            s = -(r0x * r1y - r0y * r1x)
            c = r0x * r1x + r0y * r1y
            v = torch.where(c <= 0.0, torch.where(s >= 0.0, 0, 1),
                            torch.where(s > f["tan"] * c, 0, torch.where(s < -f["tan"] * c, 1, 2)))
        elif name == "actor_faces_target":
            v = (ahx * r1x + ahy * r1y >= f["cos"] * d1).long()
        elif name == "target_faces_actor":
            v = (-(thx * r1x + thy * r1y) >= f["cos"] * d1).long()
        elif name == "headings_alike":
            v = (ahx * thx + ahy * thy >= f["cos"]).long()
        elif name == "relative_speed":
            v = trend(asp - tsp, f["t"])
        elif name == "target_aspect":
            dx, dy = -r1x, -r1y
            ahead = dx * thx + dy * thy
            starboard = dx * thy - dy * thx
            across = starboard.abs()
            v = torch.where(ahead > across, 0, torch.where(-ahead > across, 2, torch.where(starboard > 0.0, 1, 3)))
        elif name == "closest_approach":
            rx, ry = -r1x, -r1y
            vx = ahx * asp - thx * tsp
            vy = ahy * asp - thy * tsp
            vv = vx * vx + vy * vy
            tcpa = torch.where(vv > 1e-9, -(rx * vx + ry * vy) / vv, 0.0)
            cx, cy = rx + vx * tcpa, ry + vy * tcpa
            cpa = torch.sqrt(cx * cx + cy * cy)
            v = torch.where(tcpa <= 0.0, 2, torch.where(cpa < f["t"], 0, torch.where(cpa < 10.0 * f["t"], 1, 2)))
        elif name == "actor_speed_trend":
            v = trend(asp - a0[:, 4], f["t"])
        elif name in ("range_rate", "bearing_rate"):
            # From the velocities now; the fleets' tracks are exact, so no uncertainty margin.
            vx = thx * tsp - ahx * asp
            vy = thy * tsp - ahy * asp
            if name == "range_rate":
                v = trend(torch.where(d1 > 0.0, (r1x * vx + r1y * vy) / d1, 0.0), f["t"])
            else:
                d2 = d1 * d1
                rate = torch.where(d2 > 0.0, (r1y * vx - r1x * vy) / d2, 0.0)
                v = torch.where(d2 > 0.0, trend(rate, f["t"] * math.pi / 180.0), 2)
        else:
            raise SystemExit(f"unknown feature {name}")
        sym = sym * f["radix"] + v
    return sym, d1


class Peer:
    """Every ordered pair's filter state on the device, one frame per call."""

    def __init__(self, models, agents, device):
        self.m, self.N, self.device = models, agents, device
        P = agents * (agents - 1)
        # Ordered pairs actor-major, the target skipping the actor (navint's pair numbering).
        off = ~torch.eye(agents, dtype=torch.bool, device=device)
        self.actor, self.target = off.nonzero(as_tuple=True)
        # α held in half precision between frames, as navint holds it (float arithmetic).
        self.alpha = torch.zeros(P, models["M"], models["S"], device=device, dtype=torch.float16)
        self.score = torch.zeros(P, models["M"], device=device)
        self.count = torch.zeros(P, dtype=torch.int64, device=device)

    def frame(self, before, now):
        m = self.m
        before = before.to(self.device, non_blocking=True)
        now = now.to(self.device, non_blocking=True)
        a0, t0, a1, t1 = before[self.actor], before[self.target], now[self.actor], now[self.target]
        sym, d1 = symbols(m["features"], a0, t0, a1, t1)
        in_range = d1 <= m["max_range"] if m["max_range"] > 0.0 else torch.ones_like(d1, dtype=torch.bool)
        observed = in_range & (a1[:, 4] >= m["min_speed"])
        first = self.count == 0
        b = m["Bt"][:, sym, :].permute(1, 0, 2)  # (P, M, S): each pair's emission row per model
        nxt = torch.where(first[:, None, None], m["pi"].unsqueeze(0), torch.einsum("pms,mst->pmt", self.alpha.float(), m["A"]))
        nxt = nxt * b
        c = nxt.sum(-1)
        alpha = nxt / c.unsqueeze(-1)
        score = torch.where(first[:, None], 0.0, m["lam"] * self.score) + torch.log(c)
        if m["manoeuvre"] > 0.0:  # the manoeuvre margin where the actor turned or changed speed
            turned = (before[:, 2] * now[:, 2] + before[:, 3] * now[:, 3] < m["cos_turn"]) | \
                ((now[:, 4] - before[:, 4]).abs() > m["speed_change"])
            turned = turned[self.actor] & (self.count >= m["manoeuvre_min"])  # symbols before this one
            margin = torch.where(turned, m["manoeuvre"], m["margin"]).to(score.dtype)
            clamped = torch.maximum(score, score.max(-1, keepdim=True).values - margin[:, None])
            score = torch.where((margin > 0.0)[:, None], clamped, score)
        elif m["margin"] > 0.0:
            score = torch.maximum(score, score.max(-1, keepdim=True).values - m["margin"])
        # Observed pairs step; out of range ones forget; the rest keep their history.
        self.alpha = torch.where(observed[:, None, None], alpha.half(), self.alpha)
        self.score = torch.where(observed[:, None], score, torch.where(in_range[:, None], self.score, 0.0))
        self.count = torch.where(observed, self.count + 1, torch.where(in_range, self.count, 0))
        # Selection: the best model, its mean log-likelihood per symbol over the decayed weights.
        best, idx = self.score.max(-1)
        n = self.count.double()
        weight = (1.0 - torch.pow(m["lam"], n)) / (1.0 - m["lam"]) if m["lam"] < 1.0 else n
        per_symbol = (best.double() / weight).float()
        keep = (self.count >= m["min_symbols"]) & torch.isfinite(best) & (per_symbol >= m["threshold"]) \
            & ~m["background"][idx]
        pairs = keep.nonzero().squeeze(-1)
        d = self.score[pairs] - best[pairs].unsqueeze(-1)
        confidence = 1.0 / torch.where(d > -88.0, torch.exp(d), 0.0).sum(-1)
        # The compact result on the host: pair, model, confidence, log-likelihood per symbol.
        return pairs.cpu(), idx[pairs].cpu(), confidence.cpu(), per_symbol[pairs].cpu()


def random_frames(agents, range_m, seed):
    """Ships at random in a square all within range of each other, straight lines, small turns."""
    g = torch.Generator().manual_seed(seed)
    side = max(100.0, (range_m - 600.0) / math.sqrt(2.0))
    x, y = torch.rand(agents, generator=g, dtype=torch.float64) * side, torch.rand(agents, generator=g,
                                                                                    dtype=torch.float64) * side
    heading = torch.rand(agents, generator=g, dtype=torch.float64) * 2 * math.pi
    speed = torch.rand(agents, generator=g, dtype=torch.float64) * 9.0
    frames = []
    for _ in range(FRAMES):
        hx, hy = torch.sin(heading), torch.cos(heading)
        frames.append(torch.stack([x, y, hx, hy, speed], 1).contiguous())
        heading = heading + (torch.rand(agents, generator=g, dtype=torch.float64) * 0.4 - 0.2)
        x, y = x + hx * speed * 2.0, y + hy * speed * 2.0
    return frames


def read_frames(path, agents):
    raw = open(path, "rb").read()
    if len(raw) != FRAMES * agents * 5 * 8:
        raise SystemExit(f"{path}: {len(raw)} bytes, expected {FRAMES} frames of {agents} ships × 5 float64")
    data = torch.frombuffer(bytearray(raw), dtype=torch.float64).reshape(FRAMES, agents, 5)
    return [data[f].clone() for f in range(FRAMES)]


def bench(models, agents, seconds, device, frames, navint_counts):
    if device.type == "cuda":
        frames = [f.pin_memory() for f in frames]
    peer = Peer(models, agents, device)
    counts, times = [], []
    k = 0

    def one():
        nonlocal k
        t = time.perf_counter()
        pairs, _, _, _ = peer.frame(frames[k % FRAMES], frames[(k + 1) % FRAMES])  # ends in a sync (.cpu())
        ms = 1000.0 * (time.perf_counter() - t)
        k += 1
        counts.append(int(pairs.numel()))
        return ms

    warm = 0.0
    while k < 3 or (k < len(navint_counts or []) and warm < 20000.0 * seconds):  # allocator, first launches
        warm += one()
    while len(times) < 3 or sum(times) < 1000.0 * seconds:
        times.append(one())
        if times[-1] > 1000.0 * seconds:
            break
    ms = statistics.median(times)
    row = {"backend": "torch", "agents": agents, "pairs": agents * (agents - 1), "ms_per_frame": round(ms, 4),
           "frames_per_s": round(1000.0 / ms, 1), "pairs_per_s": round(agents * (agents - 1) * 1000.0 / ms),
           "recognized": round(statistics.mean(counts[-len(times):])), "frames": len(times)}
    if device.type == "cuda":
        row["peak_memory_gb"] = round(torch.cuda.max_memory_allocated() / 1e9, 2)
    if navint_counts:
        n = min(len(counts), len(navint_counts))
        diffs = [abs(a - b) for a, b in zip(counts[:n], navint_counts[:n])]
        row["steps_compared"] = n
        row["steps_same_count"] = sum(d == 0 for d in diffs)
        row["max_count_difference"] = max(diffs)
        row["navint_recognized"] = sum(navint_counts[:n])
        row["peer_recognized"] = sum(counts[:n])
    return row


def navint_steps(path):
    """navint's pairs recognized per step, by fleet size, from `navint bench recognize --fleets --json`."""
    steps = {}
    for line in open(path):
        row = json.loads(line)
        if row.get("backend") == "cuda" and "recognized_by_step" in row:
            steps[row["agents"]] = row["recognized_by_step"]
        elif row.get("backend") in ("cpu", "serial") and "recognized_by_step" in row:
            steps.setdefault(row["agents"], row["recognized_by_step"])
    return steps


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--models", default="scenarios/models/default.json")
    ap.add_argument("--agents", default="10,32,100,316,1000,3162,10000")
    ap.add_argument("--seconds", type=float, default=1.0)
    ap.add_argument("--fleets", help="directory of navint's fleets (navint bench recognize --fleets DIR)")
    ap.add_argument("--navint", help="navint bench recognize --fleets --json output, to compare the counts")
    ap.add_argument("--device", default="cuda", help="cuda (default) or cpu (to try the peer without a GPU)")
    args = ap.parse_args()
    device = torch.device(args.device)
    if device.type == "cuda" and not torch.cuda.is_available():
        print("torch_peer: no CUDA device", file=sys.stderr)
        return 2
    models = load_models(args.models, device)
    reference = navint_steps(args.navint) if args.navint else {}
    header = {"torch": torch.__version__, "device": torch.cuda.get_device_name(0) if device.type == "cuda" else "cpu"}
    print(json.dumps(header), flush=True)
    for n in (int(a) for a in args.agents.split(",")):
        if args.fleets:
            path = os.path.join(args.fleets, f"fleet_{n}.f64")
            if not os.path.exists(path):
                print(json.dumps({"backend": "torch", "agents": n, "skipped": f"{path} not written"}), flush=True)
                continue
            frames = read_frames(path, n)
        else:
            frames = random_frames(n, models["max_range"] or 6000.0, n)
        try:
            print(json.dumps(bench(models, n, args.seconds, device, frames, reference.get(n))), flush=True)
        except OOM:
            print(json.dumps({"backend": "torch", "agents": n, "pairs": n * (n - 1),
                              "skipped": "out of device memory"}), flush=True)
        if device.type == "cuda":
            torch.cuda.empty_cache()
            torch.cuda.reset_peak_memory_stats()
    return 0


if __name__ == "__main__":
    sys.exit(main())
