#!/usr/bin/env python3
"""PyTorch CPU peers of qscope's fit, and the fit benchmarks' table (issue 14).

The same problem shape as bench_fit.cpp: 5-64-1 ReLU nets (Glorot-uniform weights, zero
biases), Adam (lr 0.01, betas 0.9/0.999, eps 1e-7), mini-batches of 100 from 14,000 training
rows, reshuffled each epoch, MSE, validation MSE on 6,000 rows after each epoch. Two peers:
  single   one net, a plain loop as a user would write it
  batched  N nets at once through torch.baddbmm (each net its own shuffles and weights,
           the sum of the N batch losses, so each net gets its own gradient), 1 thread
Both print ms per net-epoch (median of the timed epochs, wall) and CPU ms.

  /usr/bin/python3 bench/torch_fit_peer.py --bench build/qscope_bench_fit

runs the C++ benchmarks (lockstep fitter for N = 1..100 on 1 and 2 threads, the previous Eigen
FitMlp, the FMA peak) and both torch peers in one go and prints one table with the ratios.
Rows and targets: --run DIR --iteration I (default: the committed run assets/default_run,
iteration 3, as bench_fit.cpp); without that run, a synthetic stand-in of the same shape.
Other uses: --epochs E, --threads T (single peer), --batched N, --full (a full single fit).
"""
import argparse
import json
import os
import subprocess
import time

import numpy as np
import torch

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_problem(run, iteration):
    """Rows (n, 5) float32 and targets (n, 1) float32 of a run's iteration, or a stand-in."""
    if run and os.path.exists(f"{run}/iterations/{iteration:04d}/targets.npy"):
        s = np.load(f"{run}/dataset/states.npy").astype(np.float32)
        act = np.load(f"{run}/dataset/actions.npy").astype(np.float32)[:, None]
        x = np.concatenate([s, act], axis=1)
        y = np.load(f"{run}/iterations/{iteration:04d}/targets.npy").astype(np.float32)[:, None]
        assert len(x) == 20000, "the benchmark shape needs 20,000 rows"
        return x, y, f"{run} iteration {iteration}"
    n = 20000
    rng = np.random.default_rng(0)
    # random-policy-like inputs; targets a smooth stand-in of Q-values in 0..100
    x = np.concatenate([rng.uniform(-1, 1, (n, 4)), rng.integers(0, 2, (n, 1))], axis=1).astype(np.float32)
    y = (50 + 40 * np.tanh(x[:, 2] * 3 + x[:, 3]) * (2 * x[:, 4] - 1)).astype(np.float32)[:, None]
    return x, y, "synthetic targets"


def split(x, y):
    perm = np.random.default_rng(0).permutation(len(x))
    tr, va = perm[:14000], perm[14000:]
    return (torch.from_numpy(x[tr]), torch.from_numpy(y[tr]), torch.from_numpy(x[va]),
            torch.from_numpy(y[va]))


def single_peer(xt, yt, xv, yv, epochs, full=False):
    """ms per epoch (median wall) and CPU ms per epoch of one net; optionally a full fit."""

    def make():
        net = torch.nn.Sequential(torch.nn.Linear(5, 64), torch.nn.ReLU(), torch.nn.Linear(64, 1))
        for m in net:
            if isinstance(m, torch.nn.Linear):
                torch.nn.init.xavier_uniform_(m.weight)
                torch.nn.init.zeros_(m.bias)
        return net, torch.optim.Adam(net.parameters(), lr=0.01, betas=(0.9, 0.999), eps=1e-7)

    loss_fn = torch.nn.MSELoss()

    def epoch(net, opt):
        order = torch.randperm(14000)
        for s in range(0, 14000, 100):
            idx = order[s:s + 100]
            opt.zero_grad()
            loss = loss_fn(net(xt[idx]), yt[idx])
            loss.backward()
            opt.step()
        with torch.no_grad():
            return loss_fn(net(xv), yv).item()

    net, opt = make()
    epoch(net, opt)  # warm-up
    times = []
    c0 = time.process_time()
    for _ in range(epochs):
        t0 = time.perf_counter()
        epoch(net, opt)
        times.append(time.perf_counter() - t0)
    out = {"ms": 1e3 * float(np.median(times)), "ms_cpu": 1e3 * (time.process_time() - c0) / epochs}
    if full:
        net, opt = make()
        best, best_epoch, e = float("inf"), 0, 0
        t0, c0 = time.perf_counter(), time.process_time()
        while e < 2000:
            e += 1
            v = epoch(net, opt)
            if v < best:
                best, best_epoch = v, e
            elif e - best_epoch >= 50:
                break
        out["full"] = (e, time.perf_counter() - t0, time.process_time() - c0, best, best_epoch)
    return out


def batched_peer(xt, yt, xv, yv, nets, epochs):
    """ms per net-epoch (median wall over epochs / nets) of N nets through baddbmm."""
    g = torch.Generator().manual_seed(0)
    l1, l2 = (6 / (5 + 64)) ** 0.5, (6 / (64 + 1)) ** 0.5
    w1 = ((torch.rand(nets, 5, 64, generator=g) * 2 - 1) * l1).requires_grad_()
    b1 = torch.zeros(nets, 1, 64, requires_grad=True)
    w2 = ((torch.rand(nets, 64, 1, generator=g) * 2 - 1) * l2).requires_grad_()
    b2 = torch.zeros(nets, 1, 1, requires_grad=True)
    opt = torch.optim.Adam([w1, b1, w2, b2], lr=0.01, betas=(0.9, 0.999), eps=1e-7)
    xvb = xv.expand(nets, -1, -1)

    def epoch():
        order = torch.argsort(torch.rand(nets, 14000, generator=g), dim=1)  # per-net shuffles
        for s in range(0, 14000, 100):
            idx = order[:, s:s + 100]
            opt.zero_grad()
            h = torch.relu(torch.baddbmm(b1, xt[idx], w1))
            out = torch.baddbmm(b2, h, w2)
            loss = ((out - yt[idx]) ** 2).mean(dim=(1, 2)).sum()
            loss.backward()
            opt.step()
        with torch.no_grad():
            h = torch.relu(torch.baddbmm(b1, xvb, w1))
            return ((torch.baddbmm(b2, h, w2) - yv) ** 2).mean(dim=(1, 2))

    epoch()  # warm-up
    times = []
    c0 = time.process_time()
    for _ in range(epochs):
        t0 = time.perf_counter()
        epoch()
        times.append(time.perf_counter() - t0)
    return {"ms": 1e3 * float(np.median(times)) / nets,
            "ms_cpu": 1e3 * (time.process_time() - c0) / epochs / nets}


def run_bench(binary):
    """Medians of the C++ fit benchmarks (bench_fit.cpp, bench_fma_peak.cpp) by name."""
    out = subprocess.run([binary, "--benchmark_format=json"], check=True, capture_output=True,
                         text=True).stdout
    rows = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name", "median") != "median":
            continue
        name = b["run_name"] if "run_name" in b else b["name"]
        rows[name] = b
    return rows


def find(rows, prefix):
    for name, b in rows.items():
        if name.startswith(prefix):
            return b
    return None


def table(rows, single, batched, nets_batched):
    eigen = find(rows, "BM_EigenFitMlp")
    print(f"FMA peak (bench_fma_peak.cpp, best of 5): 1 thread "
          f"{find(rows, 'BM_LockstepFit/nets:1/threads:1')['peak_GFLOPs']:.0f} GFLOP/s, "
          f"2 threads {find(rows, 'BM_LockstepFit/nets:4/threads:2')['peak_GFLOPs']:.0f} GFLOP/s")
    print(f"previous Eigen FitMlp: {eigen['ms_per_net_epoch']:.3f} ms per epoch wall, "
          f"{eigen['ms_cpu_per_net_epoch']:.3f} CPU")
    print(f"torch {torch.__version__} single net, 1 thread: {single['ms']:.2f} ms per epoch wall, "
          f"{single['ms_cpu']:.2f} CPU; batched {nets_batched} nets (baddbmm), 1 thread: "
          f"{batched['ms']:.2f} ms per net-epoch wall, {batched['ms_cpu']:.2f} CPU")
    print()
    print("| nets | threads | ms/net-epoch wall | ms/net-epoch CPU | GFLOP/s | of FMA peak "
          "| x Eigen FitMlp | x torch | x torch CPU | x torch bmm | 2-thread scaling |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for threads in (1, 2):
        for nets in (1, 4, 16, 64, 100):
            b = find(rows, f"BM_LockstepFit/nets:{nets}/threads:{threads}/")
            one = find(rows, f"BM_LockstepFit/nets:{nets}/threads:1/")
            ms = b["ms_per_net_epoch"]
            scaling = f"{one['ms_per_net_epoch'] / ms:.2f}x" if threads == 2 else ""
            print(f"| {nets} | {threads} | {ms:.3f} | {b['ms_cpu_per_net_epoch']:.3f} | "
                  f"{b['GFLOPs']:.0f} | {100 * b['peak_share']:.0f} % | "
                  f"{eigen['ms_per_net_epoch'] / ms:.1f} | {single['ms'] / ms:.0f} | "
                  f"{single['ms_cpu'] / b['ms_cpu_per_net_epoch']:.0f} | "
                  f"{batched['ms'] / ms:.0f} | {scaling} |")
    print()
    for nets in (16, 100):
        s = find(rows, f"BM_LockstepScaling/nets:{nets}/")
        if s:
            print(f"scaling, {nets} nets (medians of 5 interleaved rounds): wall "
                  f"{s['ms_per_net_epoch_1t']:.3f} -> {s['ms_per_net_epoch_2t']:.3f} ms per net-epoch "
                  f"= {s['scaling']:.2f}x, FMA peak {s['peak_scaling']:.2f}x, ratio "
                  f"{s['scaling_vs_peak']:.2f}; CPU per net-epoch {s['ms_cpu_per_net_epoch_1t']:.3f}"
                  f" -> {s['ms_cpu_per_net_epoch_2t']:.3f} ms (x{s['cpu_growth']:.3f}; the FMA "
                  f"chains' CPU cost x{s['peak_cpu_growth']:.3f}; ratio {s['cpu_growth_vs_peak']:.3f})")
    f = find(rows, "BM_FitPhases")
    if f:
        print(f"parts of a net-epoch, each alone (best of many runs), against the FMA peak measured "
              f"the same way ({f['peak_GFLOPs']:.0f} GFLOP/s):")
        for part, n in (("gradient", 140), ("adam", 140), ("val_forward", 1), ("shuffle", 1)):
            peak = f.get(f"peak_{part}")
            peak = f"{100 * peak:.0f} % of peak" if peak is not None else "no FLOPs"
            print(f"  {part:12s} {n:3d} x {f[f'us_{part}']:7.2f} us = "
                  f"{100 * f[f'share_{part}']:4.1f} % of the time, {peak}")
        print(f"  sum {f['ms_per_net_epoch_sum']:.3f} ms per net-epoch = "
              f"{100 * f['peak_epoch_sum']:.0f} % of peak")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--epochs", type=int, default=20, help="timed epochs of the single peer")
    ap.add_argument("--threads", type=int, default=1, help="torch threads of the single peer")
    ap.add_argument("--batched", type=int, default=100, help="nets of the batched peer (0: skip)")
    ap.add_argument("--batched-epochs", type=int, default=3, help="timed epochs of the batched peer")
    ap.add_argument("--full", action="store_true", help="also a full single fit (patience 50, cap 2000)")
    ap.add_argument("--run", default=os.path.join(REPO, "assets", "default_run"))
    ap.add_argument("--iteration", type=int, default=3)
    ap.add_argument("--bench", help="qscope_bench_fit binary: run it and print the combined table")
    a = ap.parse_args()
    torch.manual_seed(0)
    x, y, what = load_problem(a.run, a.iteration)
    xt, yt, xv, yv = split(x, y)
    load_before = os.getloadavg()
    rows = run_bench(a.bench) if a.bench else None
    torch.set_num_threads(a.threads)
    single = single_peer(xt, yt, xv, yv, a.epochs, a.full)
    print(f"data: {what}")
    print(f"torch single, {a.threads} threads: {single['ms']:.2f} ms per epoch wall (median of "
          f"{a.epochs}), {single['ms_cpu']:.2f} ms CPU")
    if "full" in single:
        e, wall, cpu, best, best_epoch = single["full"]
        print(f"  full fit: {e} epochs in {wall:.2f} s wall, {cpu:.2f} s CPU (best val {best:.4g} "
              f"at epoch {best_epoch})")
    batched = None
    if a.batched > 0:
        torch.set_num_threads(1)
        batched = batched_peer(xt, yt, xv, yv, a.batched, a.batched_epochs)
        print(f"torch batched, {a.batched} nets, 1 thread: {batched['ms']:.2f} ms per net-epoch "
              f"wall (median of {a.batched_epochs} epochs), {batched['ms_cpu']:.2f} ms CPU")
    print(f"load average (1/5/15 min) before: {load_before[0]:.1f} {load_before[1]:.1f} "
          f"{load_before[2]:.1f}, after: " + " ".join(f"{v:.1f}" for v in os.getloadavg()))
    if rows:
        print()
        if a.threads != 1:
            print("(the ratios below use the torch single peer on", a.threads, "threads)")
        table(rows, single, batched or {"ms": float("nan"), "ms_cpu": float("nan")}, a.batched)


if __name__ == "__main__":
    main()
