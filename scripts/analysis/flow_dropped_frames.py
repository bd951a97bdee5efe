#!/usr/bin/env python3
# Copyright (c) 2026, the lpvimo developers. BSD-3-Clause.
"""What the Crazyflie's flow readings after dropped frames carry, and what it costs.

  flow_dropped_frames.py FLIGHT_DIR      (e.g. ../shared/data/util/0425-traj17)

The flow model from the mocap (flow_x = v_x^B/d − ω_y, flow_y = v_y^B/d + ω_x; v^B from 5 ms
mocap position differences rotated into the body, d = the latest ToF range + 3.7 cm, ω the
integrated gyro), with the ToF range ≥ 0.3 m. Prints
  1. the flow accumulated over intervals T, summed as counts (rate × its own frame period,
     flow0/raw_counts.csv `dt_used`) and as rate × gap to the previous reading, against the
     model accumulated over the same interval, and as the fusion rescales them
     (flow_dropped_frames.hpp: rate × gap / m̄, m̄ = (n + 1)/2): rms error [rad] and
     least-squares scale (at short T the scale is biased low by the noise of the mocap model);
  2. per gap of n frame periods, the fit counts = α·(model over the reading's own frame) +
     β·(model over the missed frames): what a reading after dropped frames carries
     (flow_dropped_frames.hpp's β), and the distribution of the rescaled readings' residuals;
  3. flow dead reckoning with the mocap attitude (so attitude is not in the error), each
     reading integrated over gap / m, m = 1 + (n − 1)·β, for β = 0 … 1 and a flow scale
     s = 0.9, 1.0, 1.1: position ATE [m] at 20 Hz, first pose aligned, horizontal.
Python 3 standard library only (docs/results.md, Crazyflie).
"""
import bisect
import math
import sys

from accelerometer_vs_mocap import interpolator, rot, rows

RANGE_OFFSET_M = 0.037  # the ToF reads 3.7 cm short of the mocap height (configs/imu_flow.yaml)
STEP_NS = 5e6


def main(root):
    imu = rows(f"{root}/imu0/data.csv")
    flow = rows(f"{root}/flow0/data.csv")
    raw = rows(f"{root}/flow0/raw_counts.csv")
    rng = rows(f"{root}/range0/data.csv")
    gt = rows(f"{root}/state_groundtruth_estimate0/data.csv")
    t_imu, t_rng = [r[0] for r in imu], [r[0] for r in rng]
    t_flow = [r[0] for r in flow]
    period_ns = [r[4] for r in raw]  # dt_used: the reading's own frame period

    gt_at = interpolator(gt)

    def distance(t):
        k = bisect.bisect_right(t_rng, t) - 1
        return rng[k][1] + RANGE_OFFSET_M if k >= 0 else None

    gyro_cum = [[0.0, 0.0, 0.0]]
    for k in range(1, len(imu)):
        dt = (imu[k][0] - imu[k - 1][0]) * 1e-9
        gyro_cum.append([gyro_cum[-1][i] + imu[k][i + 1] * dt for i in range(3)])

    def gyro_angle(t):
        k = min(max(bisect.bisect_left(t_imu, t), 1), len(imu) - 1)
        f = (t - imu[k - 1][0]) / (imu[k][0] - imu[k - 1][0])
        return [gyro_cum[k - 1][i] + (gyro_cum[k][i] - gyro_cum[k - 1][i]) * f for i in range(3)]

    # The model accumulated on a 5 ms grid.
    grid_t, grid_c, c, t = [], [0.0, 0.0], [0.0, 0.0], t_flow[0]
    while t < t_flow[-1]:
        g0, g1, gm = gt_at(t), gt_at(t + STEP_NS), gt_at(t + STEP_NS / 2)
        R = rot(*gm[4:8])
        dp = [g1[i] - g0[i] for i in (1, 2, 3)]
        dp_b = [sum(R[j][i] * dp[j] for j in range(3)) for i in range(3)]
        d = distance(t + STEP_NS / 2) or 1.0
        w0, w1 = gyro_angle(t), gyro_angle(t + STEP_NS)
        c = [c[0] + dp_b[0] / d - (w1[1] - w0[1]), c[1] + dp_b[1] / d + (w1[0] - w0[0])]
        t += STEP_NS
        grid_t.append(t)
        grid_c.append(list(c))
    grid_t.insert(0, t_flow[0])

    def model(t):
        k = min(max(bisect.bisect_left(grid_t, t), 1), len(grid_t) - 1)
        f = (t - grid_t[k - 1]) / (grid_t[k] - grid_t[k - 1])
        return [grid_c[k - 1][i] + (grid_c[k][i] - grid_c[k - 1][i]) * f for i in range(2)]

    airborne = [(distance(t) or 0.0) >= 0.3 for t in t_flow]
    cum = {"counts": [[0.0, 0.0]], "rate x gap": [[0.0, 0.0]], "rescaled": [[0.0, 0.0]]}
    for i in range(1, len(flow)):
        gap, own = (t_flow[i] - t_flow[i - 1]) * 1e-9, period_ns[i] * 1e-9
        n = max(1, round(gap / own))
        for name, dt in (("counts", own), ("rate x gap", gap), ("rescaled", gap / (0.5 * (n + 1)))):
            prev = cum[name][-1]
            cum[name].append([prev[0] + flow[i][1] * dt, prev[1] + flow[i][2] * dt])

    print("1. accumulated flow against the mocap model")
    print("   T [s]  rule        n      rms error [rad]  rms / T [rad/s]  LS scale")
    for T in (0.01, 0.05, 0.1, 0.5, 1.0, 4.0):
        for name, c in cum.items():
            se = sxy = sxx = 0.0
            n, i, step = 0, 1, max(1, int(T / 0.0099 / 2))
            while i < len(flow):
                j = bisect.bisect_left(t_flow, t_flow[i] + T * 1e9)
                if j >= len(flow):
                    break
                if all(airborne[i:j + 1]):
                    a, b = model(t_flow[i]), model(t_flow[j])
                    for k in range(2):
                        m, y = b[k] - a[k], c[j][k] - c[i][k]
                        se, sxy, sxx, n = se + (y - m) ** 2, sxy + y * m, sxx + m * m, n + 1
                i += step
            rms = math.sqrt(se / n)
            print(f"   {T:5.2f}  {name:10s}  {n:5d}  {rms:15.4f}  {rms / T:15.4f}  {sxy / sxx:8.3f}")

    print("2. what a reading after n frame periods carries: counts = α·own frame + β·missed")
    sums = {}
    for i in range(1, len(flow)):
        if not airborne[i]:
            continue
        n = min(4, max(1, round((t_flow[i] - t_flow[i - 1]) / period_ns[i])))
        y = [flow[i][1] * period_ns[i] * 1e-9, flow[i][2] * period_ns[i] * 1e-9]
        end, start, prev = model(t_flow[i]), model(t_flow[i] - period_ns[i]), model(t_flow[i - 1])
        s = sums.setdefault(n, [0.0] * 5 + [0])
        for k in range(2):
            a, b = end[k] - start[k], start[k] - prev[k]
            s[0], s[1], s[2], s[3], s[4] = s[0] + a * a, s[1] + a * b, s[2] + b * b, \
                s[3] + y[k] * a, s[4] + y[k] * b
        s[5] += 1
    for n in sorted(sums):
        aa, ab, bb, ya, yb, count = sums[n]
        if n == 1:
            print(f"   n = 1: {count:5d} readings, α {ya / aa:.3f}")
            continue
        det = aa * bb - ab * ab
        alpha, beta = (ya * bb - yb * ab) / det, (yb * aa - ya * ab) / det
        print(f"   n = {n}: {count:5d} readings, α {alpha:.3f}, β {beta:.3f}, "
              f"frames of motion held α + (n − 1)·β = {alpha + (n - 1) * beta:.2f}")

    print("   residual of each reading (rescaled by 1/m̄ after a gap) against the model's mean")
    print("   rate over its gap [rad/s]: sd, and the share beyond 1.5 / 2 / 3 / 4 sd")
    residuals = {True: [], False: []}
    for i in range(1, len(flow)):
        if not airborne[i]:
            continue
        gap = (t_flow[i] - t_flow[i - 1]) * 1e-9
        n = max(1, round(gap * 1e9 / period_ns[i]))
        a, b = model(t_flow[i - 1]), model(t_flow[i])
        for k in range(2):
            residuals[n == 1].append(flow[i][k + 1] / (0.5 * (n + 1)) - (b[k] - a[k]) / gap)
    for single, res in ((True, residuals[True]), (False, residuals[False])):
        sd = math.sqrt(sum(x * x for x in res) / len(res))
        tails = " / ".join(f"{100.0 * sum(abs(x) > k * sd for x in res) / len(res):.1f} %"
                           for k in (1.5, 2, 3, 4))
        print(f"   {'n = 1 ' if single else 'n >= 2'}: {len(res):5d} values, sd {sd:.3f}, {tails}"
              "  (a normal distribution: 13.4 / 4.6 / 0.3 / 0.006 %)")

    print("3. dead reckoning with the mocap attitude, reading × gap / (1 + (n − 1)·β): ATE [m]")
    gyro_mean = lambda t0, t1: [(b - a) / ((t1 - t0) * 1e-9)
                                for a, b in zip(gyro_angle(t0), gyro_angle(t1))]

    def dead_reckoning(beta, scale):
        p, se, count, next_t = gt_at(t_flow[0])[1:3], 0.0, 0, t_flow[0]
        for i in range(1, len(flow)):
            t = t_flow[i]
            g = gt_at(t)
            R = rot(*g[4:8])
            d = distance(t) or 0.0  # the ToF measures along the flow sensor's axis
            gap = (t - t_flow[i - 1]) * 1e-9
            n = max(1, round(gap / (period_ns[i] * 1e-9)))
            w = gyro_mean(t - 10e6, t)
            v_b = [0.0, 0.0] if d < 0.1 else [scale * d * (flow[i][1] + w[1]),
                                               scale * d * (flow[i][2] - w[0])]
            dt = gap / (1.0 + (n - 1) * beta)
            p = [p[j] + (R[j][0] * v_b[0] + R[j][1] * v_b[1]) * dt for j in range(2)]
            if t >= next_t:
                next_t += 50e6
                se += (p[0] - g[1]) ** 2 + (p[1] - g[2]) ** 2
                count += 1
        return math.sqrt(se / count)

    print("   beta   s = 0.9  s = 1.0  s = 1.1")
    for beta in (0.0, 0.25, 0.5, 0.75, 1.0):
        print(f"   {beta:4.2f}  " + "  ".join(f"{dead_reckoning(beta, s):7.3f}" for s in (0.9, 1.0, 1.1)),
              flush=True)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
