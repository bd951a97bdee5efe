#!/usr/bin/env python3
# Copyright (c) 2026, the lpvimo developers. BSD-3-Clause.
"""How far a simulated dataset's flow readings lie from the truth, through the flow model.

  flow_truth_residual.py DATASET [N]     (a folder written by lpvimo_sim; N readings, default all)

For each of the first N flow0 readings the model is evaluated on the ground truth (17-column
state_groundtruth_estimate0: pose, velocity, gyro bias) and the IMU's bias-corrected gyro at
the reading's IMU-clock time t + time_offset_s, with the flow0 extrinsic T_B_S of calib.yaml
(docs/factors.md §5, §6): velocity mode v_f = R_b_fᵀ·(R_w_bᵀ·v_w + ω × p_b_f) against
(v_x, v_y); angular mode flow_x = v_x/d − ω_y, flow_y = v_y/d + ω_x in axes (x_f, −y_f, −z_f)
with d the range0 reading of the same stamp. Prints the mean and rms residual per axis, with
the clock offset applied and left out, which the calibration's stated noise should match.
Python 3 standard library only (docs/results.md §"Flow noise from the calibration").
"""
import math
import re
import sys

from accelerometer_vs_mocap import interpolator, rot, rows


def flow_calib(path):
    """T_B_S rows, time_offset_s and the measurement kind of the flow0 section of calib.yaml."""
    text = open(path).read()
    section = re.search(r"\n  flow0:\n((?:    .*\n|      .*\n)+)", text).group(1)
    matrix = [list(map(float, m.split(","))) for m in re.findall(r"- \[([^\]]+)\]", section)]
    offset = re.search(r"time_offset_s:\s*([-+0-9.eE]+)", section)
    angular = re.search(r"measurement:\s*angular", section) is not None
    return matrix[:3], float(offset.group(1)) if offset else 0.0, angular


def residuals(root, count):
    T, offset_s, angular = flow_calib(root + "/calib.yaml")
    R_b_f = [row[:3] for row in T]
    p_b_f = [row[3] for row in T]
    flow = rows(root + "/flow0/data.csv")[:count]
    ranges = {int(r[0]): r[1] for r in rows(root + "/range0/data.csv")} if angular else {}
    gt_at = interpolator(rows(root + "/state_groundtruth_estimate0/data.csv"))
    gyro_at = interpolator(rows(root + "/imu0/data.csv"))
    out = {}
    for label, shift_ns in (("clock offset applied", offset_s * 1e9), ("clock offset left out", 0)):
        errors = []
        for reading in flow:
            t = reading[0] + shift_ns
            g = gt_at(t)
            norm = math.sqrt(sum(q * q for q in g[4:8]))
            R = rot(*[q / norm for q in g[4:8]])
            w = [gyro_at(t)[1 + k] - g[11 + k] for k in range(3)]
            v_b = [sum(R[j][i] * g[8 + j] for j in range(3)) for i in range(3)]
            v_b = [v_b[0] + w[1] * p_b_f[2] - w[2] * p_b_f[1],
                   v_b[1] + w[2] * p_b_f[0] - w[0] * p_b_f[2],
                   v_b[2] + w[0] * p_b_f[1] - w[1] * p_b_f[0]]
            v_f = [sum(R_b_f[j][i] * v_b[j] for j in range(3)) for i in range(3)]
            if angular:
                d = ranges.get(int(reading[0]))
                if d is None:
                    continue
                w_f = [sum(R_b_f[j][i] * w[j] for j in range(3)) for i in range(3)]
                model = [v_f[0] / d + w_f[1], -v_f[1] / d + w_f[0]]
            else:
                model = v_f[:2]
            errors.append([reading[1] - model[0], reading[2] - model[1]])
        out[label] = errors
    return out, angular


def main(root, count):
    result, angular = residuals(root, count)
    unit = "rad/s" if angular else "m/s"
    print(f"{root}: {'angular' if angular else 'velocity'} flow, residual reading − model [{unit}]")
    for label, errors in result.items():
        n = len(errors)
        mean = [sum(e[k] for e in errors) / n for k in range(2)]
        rms = [math.sqrt(sum(e[k] ** 2 for e in errors) / n) for k in range(2)]
        print(f"  {label}: {n} readings, mean x {mean[0]:.4f} y {mean[1]:.4f}, "
              f"rms x {rms[0]:.4f} y {rms[1]:.4f}")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) == 3 else None)
