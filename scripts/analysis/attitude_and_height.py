#!/usr/bin/env python3
# Copyright (c) 2026, the lpvimo developers. BSD-3-Clause.
"""Decomposes a trajectory's error against the simulator's ground truth (docs/results.md, LIOMO).

  attitude_and_height.py drift GT.csv EST.tum [N]
      world-frame attitude error R_est·R_gtᵀ (x, y, z components [mrad]) at N+1 times, and the
      z error (translation-only alignment at the first pose) fitted as a + b·x + c·y + d·t:
      a tilted world frame shows as b, c; a drift in time as d.
  attitude_and_height.py true-height GT.csv EST.tum OUT.tum
      EST with its z replaced by the true z (offset at the first pose): what a height aid that
      held the true height exactly would give. Evaluate OUT.tum with lpvimo_eval.
  attitude_and_height.py yaw GT.csv EST.tum [MAG.csv] [BLOCK_S]
      yaw error of EST against the truth relative to the first pose [deg], mean per BLOCK_S
      (default 20) seconds; with lpvimo_run's magnetometer.csv also the mean and standard deviation
      of `yaw_error` (measured minus estimated heading) of the accepted readings, and per block.

GT is an ASL ground-truth CSV (ns, p, q_wxyz, ...), EST a TUM file (s, p, q_xyzw). Python 3
standard library only.
"""
import bisect
import math
import sys


def rot(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def mat_mul_t(a, b):  # a·bᵀ
    return [[sum(a[i][k] * b[j][k] for k in range(3)) for j in range(3)] for i in range(3)]


def read_gt(path):
    rows = [list(map(float, l.split(','))) for l in open(path) if l.strip() and l[0] != '#']
    return [r[0] * 1e-9 for r in rows], rows


def read_tum(path):
    return [l.split() for l in open(path) if l.strip() and l[0] != '#']


def nearest(stamps, t):
    i = bisect.bisect_left(stamps, t)
    if i > 0 and (i == len(stamps) or t - stamps[i - 1] < stamps[i] - t):
        i -= 1
    return i


def solve(a, b):  # Gaussian elimination with partial pivoting
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    x = [0.0] * n
    for r in reversed(range(n)):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


def drift(gt_path, est_path, n_times):
    tg, gt = read_gt(gt_path)
    est = read_tum(est_path)
    pairs = []
    for e in est:
        t = float(e[0])
        g = gt[nearest(tg, t)]
        pe = [float(v) for v in e[1:4]]
        qe = [float(v) for v in e[4:8]]
        d = mat_mul_t(rot(qe[3], *qe[:3]), rot(*g[4:8]))
        pairs.append((t, g[1:4], pe, d))
    t0, g0, e0, _ = pairs[0]
    marks = sorted({round(k * (len(pairs) - 1) / n_times) for k in range(n_times + 1)})
    print("t [s]     attitude error R_est R_gt^T [mrad]: x       y       z")
    for k in marks:
        t, _, _, d = pairs[k]
        print("%8.2f %30.3f %7.3f %7.3f" % (t - t0, 1e3 * (d[2][1] - d[1][2]) / 2,
                                             1e3 * (d[0][2] - d[2][0]) / 2,
                                             1e3 * (d[1][0] - d[0][1]) / 2))
    xs = [[1.0, g[0], g[1], t - t0] for t, g, _, _ in pairs]
    ys = [(e[2] - e0[2]) - (g[2] - g0[2]) for _, g, e, _ in pairs]
    ata = [[sum(x[i] * x[j] for x in xs) for j in range(4)] for i in range(4)]
    aty = [sum(x[i] * y for x, y in zip(xs, ys)) for i in range(4)]
    c = solve(ata, aty)
    res = [y - sum(ci * xi for ci, xi in zip(c, x)) for x, y in zip(xs, ys)]
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v))
    print("z error (first position aligned, no rotation): rms %.4f m" % rms(ys))
    print("  fit a %.4f m, b %.5f m/m (x), c %.5f m/m (y), d %.6f m/s (t); residual rms %.4f m"
          % (*c, rms(res)))


def true_height(gt_path, est_path, out_path):
    tg, gt = read_gt(gt_path)
    out, z0 = [], None
    for e in read_tum(est_path):
        g = gt[nearest(tg, float(e[0]))]
        if z0 is None:
            z0 = float(e[3]) - g[3]
        e[3] = "%.6f" % (g[3] + z0)
        out.append(" ".join(e) + "\n")
    with open(out_path, "w") as f:
        f.write("# t[s] tx ty tz qx qy qz qw (z from the ground truth)\n")
        f.writelines(out)


def yaw_of(w, x, y, z):
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def block_means(samples, block_s):  # [(t, value)] -> "m0 m1 ..." per block from the first t
    t0, blocks = samples[0][0], {}
    for t, v in samples:
        blocks.setdefault(int((t - t0) // block_s), []).append(v)
    return " ".join("%+.2f" % (sum(v) / len(v)) for _, v in sorted(blocks.items()))


def yaw(gt_path, est_path, mag_path, block_s):
    tg, gt = read_gt(gt_path)
    err = []
    for e in read_tum(est_path):
        t, q = float(e[0]), [float(v) for v in e[4:8]]
        g = gt[nearest(tg, t)]
        d = yaw_of(q[3], *q[:3]) - yaw_of(*g[4:8])
        err.append((t, math.atan2(math.sin(d), math.cos(d))))
    e0 = err[0][1]
    print("estimate yaw error, relative to the first pose [deg], %g s means:" % block_s)
    print("  " + block_means([(t, math.degrees(d - e0)) for t, d in err], block_s))
    if mag_path:
        rows = [l.split(",") for l in open(mag_path) if l.strip() and l[0] != "#"]
        acc = [(float(r[0]) * 1e-9, float(r[7])) for r in rows if r[1] == "1"]
        mean = sum(v for _, v in acc) / len(acc)
        sd = math.sqrt(sum((v - mean) ** 2 for _, v in acc) / len(acc))
        print("magnetometer yaw_error of accepted readings [deg]: %d, mean %+.3f, sd %.3f; "
              "%g s means:" % (len(acc), mean, sd, block_s))
        print("  " + block_means(acc, block_s))


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "drift":
        drift(sys.argv[2], sys.argv[3], int(sys.argv[4]) if len(sys.argv) > 4 else 10)
    elif len(sys.argv) == 5 and sys.argv[1] == "true-height":
        true_height(sys.argv[2], sys.argv[3], sys.argv[4])
    elif 4 <= len(sys.argv) <= 6 and sys.argv[1] == "yaw":
        yaw(sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else None,
            float(sys.argv[5]) if len(sys.argv) > 5 else 20.0)
    else:
        sys.exit(__doc__)
