#!/usr/bin/env python3
"""PyTorch CPU peer of qscope's fit (bench_learning.cpp BM_FitEpoch / BM_FullFit).

The same problem shape: a 5-64-1 ReLU net (Glorot-uniform weights, zero biases), Adam
(lr 0.01, betas 0.9/0.999, eps 1e-7), mini-batches of 100 from 14,000 training rows,
reshuffled each epoch, MSE, validation MSE on 6,000 rows after each epoch. A plain loop, as
a user would write it. Prints ms per epoch (median of timed epochs) and the full-fit time.

  python3 bench/torch_fit_peer.py [--epochs 30] [--threads 2] [--full] [--run DIR --iteration I]

With --run, the rows are a qscope run's data set and the targets iteration I's targets.npy
(the exact fit qscope did); otherwise a synthetic stand-in of the same shape.
"""
import argparse
import time

import numpy as np
import torch


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--epochs", type=int, default=30, help="timed epochs")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--full", action="store_true", help="also run a full fit (early stopping, patience 50, cap 2000)")
    ap.add_argument("--run", help="qscope run directory to take the data set and targets from")
    ap.add_argument("--iteration", type=int, default=1)
    a = ap.parse_args()
    torch.set_num_threads(a.threads)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    if a.run:
        s = np.load(f"{a.run}/dataset/states.npy").astype(np.float32)
        act = np.load(f"{a.run}/dataset/actions.npy").astype(np.float32)[:, None]
        x = np.concatenate([s, act], axis=1)
        y = np.load(f"{a.run}/iterations/{a.iteration:04d}/targets.npy").astype(np.float32)[:, None]
        n = len(x)
        assert n == 20000, "the benchmark shape needs 20,000 rows"
    else:
        n = 20000
        # random-policy-like inputs; targets a smooth stand-in of Q-values in 0..100
        x = np.concatenate([rng.uniform(-1, 1, (n, 4)), rng.integers(0, 2, (n, 1))], axis=1).astype(np.float32)
        y = (50 + 40 * np.tanh(x[:, 2] * 3 + x[:, 3]) * (2 * x[:, 4] - 1)).astype(np.float32)[:, None]
    perm = rng.permutation(n)
    tr, va = perm[:14000], perm[14000:]
    xt, yt = torch.from_numpy(x[tr]), torch.from_numpy(y[tr])
    xv, yv = torch.from_numpy(x[va]), torch.from_numpy(y[va])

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
    for _ in range(a.epochs):
        t0 = time.perf_counter()
        epoch(net, opt)
        times.append(time.perf_counter() - t0)
    cpu = (time.process_time() - c0) / a.epochs
    print(f"torch {torch.__version__}, {a.threads} threads: {1e3 * float(np.median(times)):.2f} ms per epoch wall "
          f"(median of {a.epochs}, 140 Adam steps + validation), {1e3 * cpu:.2f} ms CPU per epoch")
    if a.full:
        net, opt = make()
        best, best_epoch, e = float("inf"), 0, 0
        t0 = time.perf_counter()
        c0 = time.process_time()
        while e < 2000:
            e += 1
            v = epoch(net, opt)
            if v < best:
                best, best_epoch = v, e
            elif e - best_epoch >= 50:
                break
        print(f"full fit: {e} epochs in {time.perf_counter() - t0:.2f} s wall, {time.process_time() - c0:.2f} s CPU "
              f"(best val {best:.4g} at epoch {best_epoch})")


if __name__ == "__main__":
    main()
