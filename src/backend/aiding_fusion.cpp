#include "aiding_fusion.hpp"

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <cmath>

#include "lpvimo/aiding/flow_dropped_frames.hpp"
#include "lpvimo/aiding/flow_factor.hpp"
#include "lpvimo/aiding/heading_factor.hpp"
#include "lpvimo/aiding/range_at_stamp.hpp"
#include "lpvimo/aiding/robust_loss.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/imu/preintegration.hpp"

namespace lpvimo {
namespace {
constexpr double kDegToRad = M_PI / 180.0;
// Random walk [1/√s] of a held flow scale: numerically an equality between consecutive states.
constexpr double kHeldScaleRandomWalk = 1e-6;
}  // namespace

AidingFusion::AidingFusion(const EstimatorConfig& config, const DatasetCalib& calib)
    : cfg_(config) {
  if (cfg_.use_magnetometer && cfg_.magnetometer.enabled) {
    if (!calib.mag) throw ConfigError("Estimator: use_magnetometer but no mag0 calibration");
    mag_.emplace(*calib.mag);
    mag_gate_.emplace(*mag_, cfg_.magnetometer.gate);
    mag_loss_ = make_robust_loss(cfg_.magnetometer.loss);
  }
  if (cfg_.use_flow && cfg_.flow.enabled) {
    if (!calib.flow) throw ConfigError("Estimator: use_flow but no flow0 calibration");
    flow_ = *calib.flow;
    // The sensor's own noise, where its calibration states it, replaces the preset's (which
    // describes the PMW3901 of configs/imu_flow.yaml); the floor stays the config's.
    if (cfg_.flow.noise_from_calibration) {
      double& preset =
          flow_->angular ? cfg_.flow.angular_noise_radps : cfg_.flow.velocity_noise_mps_per_m;
      const double stated = flow_->angular ? flow_->angular_noise_radps : flow_->velocity_noise_mps;
      if (stated > 0.0) {
        preset = stated;
        flow_noise_from_calibration_ = true;
      }
    }
    flow_gate_.emplace(cfg_.flow.gate);
    flow_loss_ = make_robust_loss(cfg_.flow.loss);
  }
  if (cfg_.use_range && cfg_.range.enabled) {
    // Height from a range sensor (range0), or else from the flow module's own height output.
    if (calib.range) {
      range_ = *calib.range;
      range_beam_ = RangeBeam::from(range_->base.T_b_s, range_->direction_s);
    } else if (!flow_ || flow_->angular) {
      throw ConfigError("Estimator: use_range but neither range0 nor a height-reporting flow0");
    }
    ground_.emplace(cfg_.range.ground);  // anchored by the first reading
    range_loss_ = make_robust_loss(cfg_.range.loss);
  }
  if (cfg_.flow.frame_period_s > 0.0) frame_period_check_.emplace(cfg_.flow.frame_period_s);
  if (cfg_.acc_fault.enabled) {
    if (!flow_) throw ConfigError("Estimator: accelerometer_fault.enabled needs use_flow");
    acc_fault_.emplace(cfg_.acc_fault);
  }
  if (flow_ && flow_->angular && !range_) {
    // d = range reading, or d from the state above the range's ground level: a range either way
    // (the ground is not at the first body pose's height).
    throw ConfigError("Estimator: raw angular flow needs use_range with a range0 calibration");
  }
}

bool AidingFusion::estimates_flow_scale() const { return flow_ && cfg_.flow.estimate_scale; }

PreintegrationParams AidingFusion::imu_params(const PreintegrationParams& nominal) const {
  PreintegrationParams p = nominal;
  if (acc_fault_ && acc_fault_->fault()) {
    p.noise.acc_bias_random_walk =
        std::max(p.noise.acc_bias_random_walk, cfg_.acc_fault.fault_acc_bias_random_walk);
    p.noise.acc_noise_density =
        std::max(p.noise.acc_noise_density, cfg_.acc_fault.fault_acc_noise_density);
  }
  return p;
}

std::optional<double> AidingFusion::initialize(NavState& s0,
                                               const std::vector<MagSample>& static_window) {
  const Eigen::Matrix3d R_tilt = s0.R_w_b();
  if (flow_) {
    // The flow sensor looks along its −z or +z axis: whichever points down now.
    const Eigen::Vector3d z_w = R_tilt * flow_->base.T_b_s.rotation().col(2);
    flow_mount_ = FlowMount::from(flow_->base.T_b_s,
                                  z_w.z() < 0.0 ? FlowViewAxis::kPlusZ : FlowViewAxis::kMinusZ);
  }
  if (!mag_ || static_window.empty()) return std::nullopt;
  s0.q_w_b = Eigen::Quaterniond(mag_->initial_attitude(static_window, R_tilt)).normalized();
  heading_initialized_ = true;
  return cfg_.magnetometer.heading_noise_deg * kDegToRad;
}

void AidingFusion::add_first_state_factors(SlidingWindow& window, WindowState& state) {
  if (!estimates_flow_scale()) return;
  state.flow_scale[0] = cfg_.flow.initial_scale;
  window.add_factor(
      {make_flow_scale_prior_factor(cfg_.flow.initial_scale, cfg_.flow.scale_prior_sigma),
       nullptr,
       {state.flow_scale.data()}});
}

void AidingFusion::add_factors(SlidingWindow& window, WindowState& prev, WindowState& state,
                               const NavState& predicted, const Eigen::Matrix3d& P_v_pred,
                               const AidingBatch& batch, const std::vector<ImuSample>& imu,
                               Health& health) {
  if (estimates_flow_scale()) {
    state.flow_scale = prev.flow_scale;
    // The scale is observable only through the accelerometer (k·v/d is what the flow sees):
    // unless the IMU-vs-flow test verifies the accelerometer, the scale is held (random walk
    // switched off), and with hold_scale_after_fault for good once a fault has been declared.
    const bool held =
        acc_fault_ && (!acc_fault_->verified() ||
                       (cfg_.acc_fault.hold_scale_after_fault && acc_fault_->counts().onsets > 0));
    const double scale_rw = held ? kHeldScaleRandomWalk : cfg_.flow.scale_random_walk_per_sqrt_s;
    window.add_factor(
        {make_flow_scale_random_walk_factor(scale_rw, ns_to_s(state.t_ns - prev.t_ns)),
         nullptr,
         {prev.flow_scale.data(), state.flow_scale.data()}});
  }
  if (mag_) add_mag(window, state, predicted, batch.mag, health);
  if (range_) {
    for (const auto& r : batch.range) {
      recent_ranges_.push_back(r);
      add_height(window, state, predicted, range_beam_, r.range_m, r.t_ns, health, &health.range);
    }
    // Enough history for this batch's flow readings, which lie within a state interval.
    while (recent_ranges_.size() > 2 &&
           recent_ranges_.front().t_ns < recent_ranges_.back().t_ns - s_to_ns(2.0)) {
      recent_ranges_.pop_front();
    }
  } else if (ground_) {
    // The flow module's height, measured along its view axis.
    const RangeBeam view_beam{flow_mount_.p_b_f, flow_mount_.view_b()};
    for (const auto& f : batch.flow) {
      if (!f.angular && f.quality >= cfg_.flow.gate.min_quality) {
        // The flow message is counted once, under flow; its height's fate is in health.ground.
        add_height(window, state, predicted, view_beam, f.height_m, f.t_ns, health, nullptr);
      }
    }
  }
  if (flow_) add_flow(window, state, predicted, P_v_pred, batch, imu, health);
}

// One heading factor per state, from the reading nearest to its stamp: successive readings of
// a 50 Hz magnetometer share their disturbances, so more factors would overstate the
// information.
void AidingFusion::add_mag(SlidingWindow& window, WindowState& state, const NavState& predicted,
                           const std::vector<MagSample>& mags, Health& health) {
  const MagSample* nearest = nullptr;
  for (const auto& m : mags) {
    if (!nearest || std::llabs(m.t_ns - state.t_ns) < std::llabs(nearest->t_ns - state.t_ns)) {
      nearest = &m;
    }
  }
  health.mag.superseded += nearest ? mags.size() - 1 : 0;  // the nearest one stands for them
  if (!nearest) return;
  if (!heading_initialized_) {
    // No reading in the static window: the world's yaw is the first body pose's, not ENU, and a
    // heading factor would pull it by an arbitrary offset. The magnetometer sits this run out.
    ++health.mag.ignored;
    health.mag.status = SubsystemStatus::kDegraded;
    health.mag.last_error =
        "no magnetometer reading in the static window, so no initial heading: heading factors "
        "off for this run (t = " +
        std::to_string(nearest->t_ns) + " ns)";
    return;
  }
  const Eigen::Vector3d B_b = mag_->calibrated_b(nearest->field_uT);
  const MagnetometerGateResult gate =
      mag_gate_->evaluate(B_b, predicted.R_w_b(), heading_initialized_);
  health.mag_gates = mag_gate_->counts();
  mag_decision_ = MagnetometerDecision{nearest->t_ns, gate};
  if (!gate.accepted()) {
    ++health.mag.gated;
    health.mag.status = SubsystemStatus::kDegraded;
    health.mag.last_error = "magnetometer reading rejected by the " +
                            std::string(!gate.norm_ok  ? "field-norm"
                                        : !gate.dip_ok ? "dip"
                                                       : "heading") +
                            " gate (t = " + std::to_string(nearest->t_ns) + " ns)";
    return;
  }
  ++health.mag.used;
  health.mag.status = SubsystemStatus::kOk;
  const double sigma_rad =
      disturbed_heading_sigma(cfg_.magnetometer.heading_noise_deg * kDegToRad,
                              gate.norm_deviation_uT, gate.dip_deviation_rad, mag_->field_norm_uT(),
                              mag_->inclination_rad(), cfg_.magnetometer.disturbance_inflation);
  window.add_factor({make_heading_factor(B_b, mag_->reference_azimuth(), sigma_rad),
                     mag_loss_,
                     {state.pose.data()}});
}

// A height reading: gated, then checked against the ground level; a persistent jump of the
// innovation re-anchors the ground (step, kerb, ramp end) instead of pulling the state.
void AidingFusion::add_height(SlidingWindow& window, WindowState& state, const NavState& predicted,
                              const RangeBeam& beam, double range_m, TimeNs t_ns, Health& health,
                              SensorHealth* counters) {
  const RangeAidingConfig& c = cfg_.range;
  const double rho = range_m + c.offset_m;
  const bool tilt_ok =
      beam_cos_to_down(beam, predicted.R_w_b()) >= std::cos(c.max_tilt_deg * kDegToRad);
  if (!std::isfinite(range_m) || range_m < c.min_range_m || range_m > c.max_range_m || !tilt_ok) {
    if (counters) {
      ++counters->gated;
      counters->last_error =
          "height reading outside its gates (t = " + std::to_string(t_ns) + " ns)";
    }
    return;
  }
  const double e =
      range_height_innovation(beam, predicted.p_w_b, predicted.R_w_b(), rho, ground_->ground_z());
  // No ground-level change can be concluded while the accelerometer is faulty (the height
  // innovation is then the IMU's error) or below the flow sensor's minimum distance (standing
  // on, or taking off from, the ground being measured).
  const bool on_ground = flow_ && rho < cfg_.flow.gate.min_distance_m;
  const bool may_reanchor = !(acc_fault_ && acc_fault_->fault()) && !on_ground;
  const GroundLevelTracker::Decision d = ground_->update(e, may_reanchor);
  health.ground = ground_->counts();
  if (d == GroundLevelTracker::Decision::kHold) {  // a possible step: decided by the next ones
    if (counters) ++counters->gated;
    return;
  }
  if (counters) {
    ++counters->used;
    counters->status = SubsystemStatus::kOk;
  }
  if (cfg_.pose_graph.enabled) {
    fused_heights_.push_back(
        {state.t_ns, beam, rho, ground_->level_id(), ground_->ground_z(), c.noise_m});
  }
  window.add_factor({make_range_height_factor(beam, rho, ground_->ground_z(), c.noise_m),
                     range_loss_,
                     {state.pose.data()}});
}

void AidingFusion::add_flow(SlidingWindow& window, WindowState& state, const NavState& predicted,
                            const Eigen::Matrix3d& P_v_pred, const AidingBatch& batch,
                            const std::vector<ImuSample>& imu, Health& health) {
  const FlowAidingConfig& c = cfg_.flow;
  const bool scale = estimates_flow_scale();
  std::vector<double*> blocks = {state.pose.data(), state.v_w.data(), state.b_g.data()};
  if (scale) blocks.push_back(state.flow_scale.data());
  const RangeBeam view_beam{flow_mount_.p_b_f, flow_mount_.view_b()};
  const double cos_down = beam_cos_to_down(view_beam, predicted.R_w_b());
  // Innovations of the fused readings at the IMU prediction, as horizontal body velocity
  // [m/s], and their reading variance, for the accelerometer fault test (§6.4).
  Eigen::Vector2d innovation_sum = Eigen::Vector2d::Zero();
  double reading_var_sum = 0.0;
  int innovations = 0;
  for (const auto& f : batch.flow) {
    // Frames dropped before this reading (every reading counts for the gap, fused or not).
    FlowDroppedFrames dropped;
    if (frame_period_check_ && last_flow_t_ns_) {
      const double gap_s = ns_to_s(f.t_ns - *last_flow_t_ns_);
      if (!frame_period_check_->add_gap(gap_s)) {
        dropped = flow_dropped_frames(gap_s, c.frame_period_s, c.max_dropped_frames);
      } else if (!health.flow_frame_period_mismatch) {
        // Every reading would count as following dropped frames: reported, rescaling off.
        health.flow_frame_period_mismatch = true;
        health.flow.status = SubsystemStatus::kDegraded;
        health.flow.last_error =
            "optical_flow.frame_period_s = " + std::to_string(c.frame_period_s) +
            " s, but no reading gap was shorter than " +
            std::to_string(frame_period_check_->min_gap_s()) +
            " s: the period is not this sensor's; dropped-frame rescaling switched off (t = " +
            std::to_string(f.t_ns) + " ns)";
      }
    }
    last_flow_t_ns_ = f.t_ns;
    // Distance to the ground along the view axis: the module's own height, the range sensor
    // (the latest reading), or the state.
    double d_m = f.height_m;
    if (f.angular && !c.distance_from_state) {
      const std::optional<double> range_m = range_at_stamp(recent_ranges_, f.t_ns, 0.2);
      if (!range_m) {
        ++health.flow.rejected_invalid;
        health.flow.last_error =
            "angular flow without a range within 0.2 s (t = " + std::to_string(f.t_ns) + " ns)";
        continue;
      }
      d_m = *range_m + cfg_.range.offset_m;
    } else if (f.angular) {
      // The factor takes d from the state; the gate judges the state's d at the prediction.
      if (!distance_to_ground(flow_mount_, predicted.p_w_b, predicted.R_w_b(), ground_->ground_z(),
                              d_m) ||
          !(d_m > 0.0)) {
        ++health.flow.gated;
        health.flow.last_error =
            "angular flow: the predicted state has no distance to the ground (t = " +
            std::to_string(f.t_ns) + " ns)";
        continue;
      }
    }
    const FlowGateReason gate = flow_gate_->evaluate(f, d_m, cos_down);
    health.flow_gates = flow_gate_->counts();
    if (gate != FlowGateReason::kAccepted) {
      ++health.flow.gated;
      health.flow.status = SubsystemStatus::kDegraded;
      health.flow.last_error = std::string("flow reading rejected by the ") + flow_gate_name(gate) +
                               " gate (t = " + std::to_string(f.t_ns) + " ns)";
      continue;
    }
    const Eigen::Vector3d omega = sample_at(imu, f.t_ns).gyro_radps;
    const double k = scale ? state.flow_scale[0] : 1.0;
    // The reading (rescaled to the mean over the gap when frames were dropped before it) and
    // its σ, with the spread of the unknown carried-over motion added (§6.5).
    const Eigen::Vector2d z =
        dropped.rate_gain * (f.angular ? Eigen::Vector2d(f.flow_x_radps, f.flow_y_radps)
                                       : Eigen::Vector2d(f.v_x_mps, f.v_y_mps));
    const double sigma_reading =
        f.angular ? c.angular_noise_radps
                  : std::max(c.velocity_noise_mps_per_m * f.height_m, c.min_velocity_noise_mps);
    const double sigma =
        std::hypot(dropped.rate_gain * sigma_reading, dropped.relative_sigma * z.norm());
    if (dropped.frames > 1) ++health.flow_after_dropped_frames;
    if (f.angular && !c.distance_from_state) {
      // ν_v = d·(z − ẑ)/k: the translational part of the angular flow scaled back to m/s.
      const FlowPrediction pred = predict_angular_flow(flow_mount_, predicted.R_w_b(),
                                                       predicted.v_w, omega, predicted.b_g, d_m, k);
      innovation_sum += d_m / k * (z - pred.z);
      reading_var_sum += std::pow(d_m / k * sigma, 2);
      ++innovations;
    } else if (!f.angular) {
      const FlowPrediction pred = predict_flow_velocity(flow_mount_, predicted.R_w_b(),
                                                        predicted.v_w, omega, predicted.b_g, k);
      innovation_sum += (z - pred.z) / k;
      reading_var_sum += std::pow(sigma / k, 2);
      ++innovations;
    }
    std::shared_ptr<ceres::CostFunction> cost;
    if (f.angular) {
      FlowDistance dist;
      dist.from_state = c.distance_from_state;
      dist.d_m = d_m;
      dist.ground_z = ground_ ? ground_->ground_z() : 0.0;
      cost = make_angular_flow_factor(flow_mount_, z, omega, sigma, dist, scale);
    } else {
      cost = make_flow_velocity_factor(flow_mount_, z, omega, sigma, scale);
    }
    ++health.flow.used;
    health.flow.status =
        health.flow_frame_period_mismatch ? SubsystemStatus::kDegraded : SubsystemStatus::kOk;
    window.add_factor({cost, flow_loss_, blocks});
  }
  if (acc_fault_ && innovations > 0) {
    // Per axis: the mean of n readings has variance Σσ²/n²; the predicted velocity adds its own
    // (horizontal body axes of P_v, averaged over the two axes).
    const Eigen::Matrix3d R_bw = predicted.R_w_b().transpose();
    const Eigen::Matrix3d P_v_b = R_bw * P_v_pred * R_bw.transpose();
    const double var =
        reading_var_sum / (innovations * innovations) + 0.5 * (P_v_b(0, 0) + P_v_b(1, 1));
    const bool was = acc_fault_->fault();
    const bool now = acc_fault_->add(state.t_ns, innovation_sum / innovations, var);
    health.acc_fault = acc_fault_->counts();
    health.acc_fault_active = now;
    health.acc_fault_statistic = acc_fault_->statistic();
    if (now != was) {
      health.last_event =
          std::string(now ? "accelerometer fault declared" : "accelerometer fault cleared") +
          " (IMU-vs-flow mean-shift test T = " + std::to_string(acc_fault_->statistic()) +
          ", t = " + std::to_string(state.t_ns) + " ns)";
    }
  }
}

}  // namespace lpvimo
