#!/usr/bin/env python3
# Copyright (c) 2026, the lpvimo developers. BSD-3-Clause.
"""Does the Crazyflie's flow scale depend on the flow rate, and would a rate-dependent scale help?

  flow_scale_by_rate.py FLIGHT_DIR      (e.g. ../shared/data/util/0425-traj17)

The readings as the fusion rescales them after dropped frames (flow_dropped_frames.hpp:
rate × gap / m̄, m̄ = (n + 1)/2), gyro added back (flow + ω: the translational part), against the
mocap model v^B/d (d = the latest ToF range + 3.7 cm, range ≥ 0.3 m). Prints
  1. the least-squares scale of the translational flow over 0.1 s windows, by the window's
     translational rate (0.5 rad/s bins);
  2. a flow dead reckoning with the mocap attitude (attitude not in the error) in which each
     reading is divided by k = k0·(1 − c·r), r the translational rate smoothed over ~0.1 s:
     horizontal position ATE [m] at 20 Hz, first pose aligned, for k0 = 0.85 … 1 and
     c = 0 … 0.3 s/rad (c = 0: a constant scale).
Python 3 standard library only (docs/results.md, Crazyflie).
"""
import bisect
import math
import sys

from accelerometer_vs_mocap import interpolator, rot, rows

RANGE_OFFSET_M = 0.037  # the ToF reads 3.7 cm short of the mocap height (configs/imu_flow.yaml)


def main(root):
    imu = rows(f"{root}/imu0/data.csv")
    flow = rows(f"{root}/flow0/data.csv")
    period_ns = [r[4] for r in rows(f"{root}/flow0/raw_counts.csv")]  # the reading's own frame
    rng = rows(f"{root}/range0/data.csv")
    gt_at = interpolator(rows(f"{root}/state_groundtruth_estimate0/data.csv"))
    t_imu, t_rng, t_flow = [r[0] for r in imu], [r[0] for r in rng], [r[0] for r in flow]

    def distance(t):
        k = bisect.bisect_right(t_rng, t) - 1
        return rng[k][1] + RANGE_OFFSET_M if k >= 0 else None

    def gyro(t):
        return imu[min(max(bisect.bisect_left(t_imu, t), 0), len(imu) - 1)][1:4]

    def translational(i):
        """The reading i, rescaled after dropped frames, with the gyro added back [rad/s]."""
        gap = (t_flow[i] - t_flow[i - 1]) * 1e-9
        m = 0.5 * (max(1, round(gap * 1e9 / period_ns[i])) + 1)
        w = gyro(t_flow[i])
        return flow[i][1] / m + w[1], flow[i][2] / m - w[0], gap

    print("1. least-squares scale of the translational flow over 0.1 s windows, by its rate")
    bins, i = {}, 1
    while i < len(flow):
        j = bisect.bisect_left(t_flow, t_flow[i] + 1e8)
        if j >= len(flow):
            break
        y, model, ok = [0.0, 0.0], [0.0, 0.0], True
        for k in range(i + 1, j + 1):
            d = distance(t_flow[k])
            if d is None or d < 0.3:
                ok = False
                break
            tx, ty, gap = translational(k)
            g0, g1 = gt_at(t_flow[k - 1]), gt_at(t_flow[k])
            R = rot(*g1[4:8])
            dp = [g1[q] - g0[q] for q in (1, 2, 3)]
            dp_b = [sum(R[a][b] * dp[a] for a in range(3)) for b in range(3)]
            y = [y[0] + tx * gap, y[1] + ty * gap]
            model = [model[0] + dp_b[0] / d, model[1] + dp_b[1] / d]
        if ok:
            rate = math.hypot(*model) / ((t_flow[j] - t_flow[i]) * 1e-9)
            s = bins.setdefault(min(int(rate / 0.5), 6), [0.0, 0.0, 0])
            s[0] += y[0] * model[0] + y[1] * model[1]
            s[1] += model[0] ** 2 + model[1] ** 2
            s[2] += 1
        i = j
    for b in sorted(bins):
        sxy, sxx, n = bins[b]
        print(f"   {0.5 * b:.1f}-{0.5 * b + 0.5:.1f} rad/s  {n:4d} windows  scale {sxy / sxx:.3f}")

    def dead_reckoning(k0, c):
        p, se, count, next_t, smooth = gt_at(t_flow[0])[1:3], 0.0, 0, t_flow[0], [0.0, 0.0]
        for i in range(1, len(flow)):
            t = t_flow[i]
            g = gt_at(t)
            R = rot(*g[4:8])
            d = distance(t) or 0.0
            tx, ty, gap = translational(i)
            smooth = [0.9 * smooth[0] + 0.1 * tx, 0.9 * smooth[1] + 0.1 * ty]
            k = k0 * (1.0 - c * math.hypot(*smooth))
            v_b = [0.0, 0.0] if d < 0.1 else [d * tx / k, d * ty / k]
            p = [p[j] + (R[j][0] * v_b[0] + R[j][1] * v_b[1]) * gap for j in range(2)]
            if t >= next_t:
                next_t += 50e6
                se += (p[0] - g[1]) ** 2 + (p[1] - g[2]) ** 2
                count += 1
        return math.sqrt(se / count)

    print("2. dead reckoning with the mocap attitude, readings / (k0·(1 − c·r)): ATE [m]")
    cs = (0.0, 0.1, 0.2, 0.3)
    print("   k0 \\ c  " + "  ".join(f"{c:6.2f}" for c in cs))
    for k0 in (0.85, 0.9, 0.95, 1.0):
        print(f"   {k0:5.2f}   " + "  ".join(f"{dead_reckoning(k0, c):6.3f}" for c in cs),
              flush=True)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
