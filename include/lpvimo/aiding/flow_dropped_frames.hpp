// A flow reading that follows dropped sensor frames (docs/factors.md §6.5).
//
// A flow sensor integrates the image motion of one frame period T and its driver reports
// rate r = counts / T. When the n − 1 frames before a reading were not delivered (the gap to the
// previous reading is n·T, n ≥ 2), the counts hold the reading's own frame and an unknown part
// β ∈ [0, 1] of each missed frame's motion (sensors and drivers differ in what they carry over):
//     r = m·r̄,   m = 1 + (n − 1)·β,   r̄ = the mean true rate over the gap.
// With β unknown and uniform (E m = m̄ = (n + 1)/2, var m = (n − 1)²/12), the rescaled reading
//     z = r / m̄ = r̄·m / m̄
// is unbiased for r̄, and the unknown carry-over adds σ_β = |r̄|·(n − 1)/(m̄·√12) to its noise
// (|z| stands for |r̄|). The reading's own noise σ_r scales with it: σ² = (σ_r/m̄)² + σ_β².
// Taking r at face value overstates the mean rate over the gap by m×.
#pragma once

namespace lpvimo {

struct FlowDroppedFrames {
  int frames = 1;               ///< n: frame periods since the previous reading (1 = none dropped)
  double rate_gain = 1.0;       ///< 1/m̄: multiplies the reported flow (rate or velocity)
  double relative_sigma = 0.0;  ///< σ_β / |r̄|: added in quadrature to the reading's noise
};

/// From the gap to the previous reading [s] and the sensor's frame period [s] (> 0); n is the
/// gap in whole periods (at least 1), capped at `max_frames` (a longer gap is an outage, and
/// its reading is taken as a single frame).
FlowDroppedFrames flow_dropped_frames(double gap_s, double frame_period_s, int max_frames);

}  // namespace lpvimo
