#!/usr/bin/env python3
"""The numpy peer of `qscope slice --policy anti-angle`: the same equations (Gymnasium's
CartPole-v1 and the paper's reward), vectorised the way a Python user would write it, one array
row per (start state, first action). Writes the same CSV columns: theta, q_left, q_right."""
import argparse
import math

import numpy as np


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--points", type=int, default=200000)
    p.add_argument("--horizon", type=int, default=1000)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--out", default="")
    a = p.parse_args()

    T = 12 * 2 * math.pi / 360
    gravity, masscart, masspole, length, force_mag, tau = 9.8, 1.0, 0.1, 0.5, 10.0, 0.02
    total_mass = masspole + masscart
    polemass_length = masspole * length

    theta0 = np.linspace(-T, T, a.points)
    n = 2 * a.points  # rows: (point, first action)
    x = np.zeros(n)
    x_dot = np.zeros(n)
    theta = np.repeat(theta0, 2)
    theta_dot = np.zeros(n)
    first = np.tile(np.array([0, 1]), a.points)
    q = np.zeros(n)
    alive = np.ones(n, dtype=bool)
    for k in range(a.horizon):
        idx = np.nonzero(alive)[0]
        if idx.size == 0:
            break
        th = theta[idx]
        act = first[idx] if k == 0 else (th.astype(np.float32) > 0).astype(np.int64)
        force = np.where(act == 1, force_mag, -force_mag)
        c, s = np.cos(th), np.sin(th)
        td = theta_dot[idx]
        temp = (force + polemass_length * np.square(td) * s) / total_mass
        thetaacc = (gravity * s - c * temp) / (length * (4.0 / 3.0 - masspole * np.square(c) / total_mass))
        xacc = temp - polemass_length * thetaacc * c / total_mass
        xi = x[idx] + tau * x_dot[idx]
        x_dot[idx] = x_dot[idx] + tau * xacc
        thn = th + tau * td
        theta_dot[idx] = td + tau * thetaacc
        x[idx] = xi
        theta[idx] = thn
        r = (1 - (xi / 2.4) ** 2 + 1 - (thn / 0.2095) ** 2) / 2
        q[idx] += a.gamma ** k * r
        done = (xi < -2.4) | (xi > 2.4) | (thn < -T) | (thn > T)
        alive[idx[done]] = False
    if a.out:
        qq = q.reshape(a.points, 2)
        np.savetxt(a.out, np.column_stack([theta0, qq[:, 0], qq[:, 1]]), delimiter=",",
                   header="theta,q_left,q_right", comments="", fmt="%.17g")


if __name__ == "__main__":
    main()
