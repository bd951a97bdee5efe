#!/usr/bin/env python3
# Copyright (c) 2026, the lpvimo developers. BSD-3-Clause.
"""Whether the Crazyflie's ToF stamps lag the motion they measure.

  range_time_offset.py FLIGHT_DIR      (e.g. ../shared/data/util/0425-traj17)

For each range reading in flight (mocap z > 0.3 m, range < 3.5 m), the tilt-corrected range
range·R₂₂ (R₂₂ = 1 − 2(q_x² + q_y²) of the mocap attitude at t + τ) against the mocap height at
t + τ, both linearly interpolated. Prints, for τ = −0.15…+0.15 s in 10 ms steps, the least rms
of the difference with its median removed (the mounting offset), and the rms at τ = 0. Python 3
standard library only (docs/results.md, Crazyflie: the range at the flow reading's stamp).
"""
import bisect
import math
import sys


def load(path):
    rows = []
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        rows.append([float(x) for x in line.split(',')])
    return rows


def interp(t, ts, vs):
    i = bisect.bisect_left(ts, t)
    if i <= 0:
        return vs[0]
    if i >= len(ts):
        return vs[-1]
    w = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
    return vs[i - 1] + w * (vs[i] - vs[i - 1])


def main(flight):
    ranges = load(flight + '/range0/data.csv')
    truth = load(flight + '/state_groundtruth_estimate0/data.csv')
    t_truth = [row[0] * 1e-9 for row in truth]
    z_truth = [row[3] for row in truth]
    r22 = [1.0 - 2.0 * (row[5] ** 2 + row[6] ** 2) for row in truth]  # q_w, q_x, q_y, q_z at 4..7
    results = []
    for k in range(-15, 16):
        tau = 0.01 * k
        diff = []
        for t_ns, range_m in ranges:
            t = t_ns * 1e-9 + tau
            z = interp(t, t_truth, z_truth)
            if z > 0.3 and range_m < 3.5:
                diff.append(range_m * interp(t, t_truth, r22) - z)
        diff.sort()
        median = diff[len(diff) // 2]
        rms = math.sqrt(sum((d - median) ** 2 for d in diff) / len(diff))
        results.append((rms, tau))
    best = min(results)
    at_zero = [rms for rms, tau in results if abs(tau) < 1e-9][0]
    print('%s: least rms %.4f m at tau %+.2f s; at tau 0: %.4f m'
          % (flight.rstrip('/').split('/')[-1], best[0], best[1], at_zero))


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
