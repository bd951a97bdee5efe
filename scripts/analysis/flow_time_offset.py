#!/usr/bin/env python3
# Copyright (c) 2026, the lpvimo developers. BSD-3-Clause.
"""How much a time offset between the Crazyflie's angular flow and the other sensors matters.

  flow_time_offset.py FLIGHT_DIR      (e.g. ../shared/data/util/0425-traj17)

For each flow reading with a ToF range ≥ 0.3 m, the flow model at t + τ from the mocap:
flow_x = v_x^B/d − ω_y, flow_y = v_y^B/d + ω_x (v^B: mocap velocity by ±50 ms central
differences rotated into the body, d: the latest range + 3.7 cm, ω: the gyro averaged over the
10 ms before t + τ). Prints, for τ = −40…+40 ms, the rms of the residual's means over 0.1 s bins
of the stamps, with the whole model shifted and with only the gyro term shifted. Python 3
standard library only (docs/results.md, Crazyflie). The bins and d differ from the test
CrazyflieFlow.* (docs/factors.md §10), so the level differs from its 0.1 s figure; the shape
in τ is what this prints for.
"""
import bisect
import math
import sys

from accelerometer_vs_mocap import interpolator, rot, rows

RANGE_OFFSET_M = 0.037  # the ToF reads 3.7 cm short of the mocap height (configs/imu_flow.yaml)


def main(root):
    imu = rows(f"{root}/imu0/data.csv")
    flow = rows(f"{root}/flow0/data.csv")
    rng = rows(f"{root}/range0/data.csv")
    gt = rows(f"{root}/state_groundtruth_estimate0/data.csv")
    t_imu, t_rng = [r[0] for r in imu], [r[0] for r in rng]

    gt_at = interpolator(gt)

    def velocity_w(t):
        p1, p0 = gt_at(t + 50e6), gt_at(t - 50e6)
        return [(p1[i] - p0[i]) / 0.1 for i in (1, 2, 3)]

    def gyro_mean(t0, t1):
        a, b = bisect.bisect_left(t_imu, t0), bisect.bisect_right(t_imu, t1)
        if b <= a:
            a, b = max(a - 1, 0), a + 1
        return [sum(imu[k][i] for k in range(a, b)) / (b - a) for i in (1, 2, 3)]

    def residuals(shift_all_ns, shift_gyro_ns):
        out = []
        for r in flow:
            t = r[0]
            k = bisect.bisect_right(t_rng, t) - 1
            if k < 0 or rng[k][1] < 0.3:
                continue
            g = gt_at(t + shift_all_ns)
            R = rot(*g[4:8])
            v = velocity_w(t + shift_all_ns)
            v_b = [sum(R[j][i] * v[j] for j in range(3)) for i in range(3)]  # Rᵀ·v
            d = rng[k][1] + RANGE_OFFSET_M
            t_w = t + shift_all_ns + shift_gyro_ns
            w = gyro_mean(t_w - 10e6, t_w)
            out.append((t, r[1] - (v_b[0] / d - w[1]), r[2] - (v_b[1] / d + w[0])))
        return out

    def rms_of_bin_means(res):
        bins = {}
        for t, ex, ey in res:
            bins.setdefault(int(t // 100e6), []).append((ex, ey))
        s, n = 0.0, 0
        for v in bins.values():
            if len(v) < 4:
                continue
            mx = sum(a for a, _ in v) / len(v)
            my = sum(b for _, b in v) / len(v)
            s += mx * mx + my * my
            n += 2
        return math.sqrt(s / n)

    print("tau [ms]  whole model shifted [rad/s]  gyro term only [rad/s]  (0.1 s-mean rms)")
    for tau_ms in range(-40, 45, 5):
        whole = rms_of_bin_means(residuals(tau_ms * 1e6, 0.0))
        gyro = rms_of_bin_means(residuals(0.0, tau_ms * 1e6))
        print(f"{tau_ms:8d}  {whole:27.4f}  {gyro:22.4f}", flush=True)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
