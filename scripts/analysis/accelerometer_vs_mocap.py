#!/usr/bin/env python3
# Copyright (c) 2026, the lpvimo developers. BSD-3-Clause.
"""The accelerometer's in-flight error against the motion capture, over windows of T seconds.

  accelerometer_vs_mocap.py FLIGHT_DIR      (e.g. ../shared/data/util/0425-traj17)

For windows starting every 0.05 s (overlapping) with the mocap height above 0.3 m at both ends:
e(T) = Σ (R_mocap·a − g)·δt − (v_mocap(t + T) − v_mocap(t)), v_mocap by ±50 ms central
differences. Prints per T the mean (offset [m/s²]), the spread of e [m/s] and std/√T
[m/s²/√Hz]: flat in T is white noise, growing with T a wandering bias. Python 3 standard
library only (docs/results.md, Crazyflie).
"""
import bisect
import math
import sys

GRAVITY = 9.81


def rows(path):
    return [list(map(float, l.split(","))) for l in open(path) if l.strip() and l[0] != "#"]


def interpolator(table):
    """t -> the rows of `table` linearly interpolated in their first column (clamped at the
    ends; the table's own time unit). Shared by the Crazyflie analysis scripts."""
    stamps = [r[0] for r in table]

    def at(t):
        k = min(max(bisect.bisect_left(stamps, t), 1), len(table) - 1)
        a, b = table[k - 1], table[k]
        f = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
        return [a[i] + (b[i] - a[i]) * f for i in range(len(a))]

    return at


def rot(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def main(root):
    gt = rows(root + "/state_groundtruth_estimate0/data.csv")
    imu = rows(root + "/imu0/data.csv")
    t_gt = [r[0] * 1e-9 for r in gt]
    t_imu = [r[0] * 1e-9 for r in imu]

    def gt_at(t):  # linear interpolation of the ASL row (t, p, q_wxyz)
        i = min(max(bisect.bisect_left(t_gt, t), 1), len(t_gt) - 1)
        span = t_gt[i] - t_gt[i - 1]
        a = (t - t_gt[i - 1]) / span if span > 0 else 0.0
        return [gt[i - 1][k] * (1 - a) + gt[i][k] * a for k in range(8)]

    def velocity(t):
        p0, p1 = gt_at(t - 0.05), gt_at(t + 0.05)
        return [(p1[k] - p0[k]) / 0.1 for k in (1, 2, 3)]

    # Cumulative Σ (R·a − g)·δt at every IMU sample.
    cum = [[0.0, 0.0, 0.0]]
    for i in range(len(imu) - 1):
        R = rot(*gt_at(t_imu[i])[4:8])
        a = imu[i][4:7]
        f = [sum(R[r][c] * a[c] for c in range(3)) for r in range(3)]
        f[2] -= GRAVITY
        dt = t_imu[i + 1] - t_imu[i]
        cum.append([cum[-1][k] + f[k] * dt for k in range(3)])

    def cum_at(t):
        return cum[min(max(bisect.bisect_left(t_imu, t), 1), len(t_imu) - 1)]

    t_first, t_last = t_imu[0] + 2.0, t_imu[-1] - 2.0
    for T in (0.25, 0.5, 1.0, 2.0, 4.0, 8.0):
        errors, t = [], t_first
        while t + T < t_last:
            if gt_at(t)[3] > 0.3 and gt_at(t + T)[3] > 0.3:
                dv_imu = [cum_at(t + T)[k] - cum_at(t)[k] for k in range(3)]
                v0, v1 = velocity(t), velocity(t + T)
                errors.append([dv_imu[k] - (v1[k] - v0[k]) for k in range(3)])
            t += 0.05
        n = len(errors)
        mean = [sum(e[k] for e in errors) / n for k in range(3)]
        std = [math.sqrt(sum((e[k] - mean[k]) ** 2 for e in errors) / n) for k in range(3)]
        print("T %5.2f s  n %4d  offset %s m/s2  std %s m/s  std/sqrt(T) %s m/s2/sqrt(Hz)" % (
            T, n, " ".join("%.3f" % (m / T) for m in mean), " ".join("%.3f" % s for s in std),
            " ".join("%.3f" % (s / math.sqrt(T)) for s in std)))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
