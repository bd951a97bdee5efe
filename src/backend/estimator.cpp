#include "lpvimo/estimator.hpp"

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/normal_prior.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "aiding_fusion.hpp"
#include "lidar_frontend.hpp"
#include "lpvimo/aiding/non_holonomic_factor.hpp"
#include "lpvimo/backend/lidar_measurement.hpp"
#include "lpvimo/backend/pose_prior_factor.hpp"
#include "lpvimo/backend/sliding_window.hpp"
#include "lpvimo/backend/state_propagation_covariance.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/imu/imu_factor.hpp"
#include "lpvimo/imu/imu_propagation.hpp"
#include "lpvimo/imu/preintegration.hpp"
#include "lpvimo/imu/static_init.hpp"
#include "lpvimo/lidar/voxel_filter.hpp"
#include "outage_placement.hpp"
#include "outage_track.hpp"
#include "stage_clock.hpp"
#include "visual_fusion.hpp"

namespace lpvimo {
namespace {

bool finite(const ImuSample& s) { return s.acc_mps2.allFinite() && s.gyro_radps.allFinite(); }

// Beyond any IMU's or magnetometer's range (MEMS full scales reach ±70 rad/s, ±2000 m/s²,
// ±5000 µT): a corrupt value, which would overflow the preintegration or the gates.
constexpr double kMaxGyroRadps = 1e3, kMaxAccMps2 = 1e4, kMaxFieldUt = 1e5;
bool plausible(const ImuSample& s) {
  return s.gyro_radps.cwiseAbs().maxCoeff() <= kMaxGyroRadps &&
         s.acc_mps2.cwiseAbs().maxCoeff() <= kMaxAccMps2;
}

// A stamp near the int64 limits (a corrupt clock value) would overflow the state clock's and
// the gap tests' arithmetic: the clock once ticked 50 ms at a time across 9·10¹⁸ ns.
constexpr const char* kStampRangeError = "stamp outside ±2^62 ns (±146 years)";

// A 3-D Gaussian prior r = W·(x − x̄) on a Euclidean block.
Factor normal_prior(double* block, const Eigen::Vector3d& mean, const Eigen::Vector3d& sigma) {
  Factor f;
  f.cost = std::make_shared<ceres::NormalPrior>(Eigen::Matrix3d(sigma.cwiseInverse().asDiagonal()),
                                                mean);
  f.blocks = {block};
  return f;
}
Factor normal_prior(double* block, const Eigen::Vector3d& mean, double sigma) {
  return normal_prior(block, mean, Eigen::Vector3d::Constant(sigma));
}

// "IMU gap of … s before t = … ns" between the samples at `before_ns` and `after_ns`.
std::string imu_gap_message(TimeNs before_ns, TimeNs after_ns) {
  return "IMU gap of " + message_number(ns_to_s(after_ns - before_ns)) +
         " s before t = " + std::to_string(after_ns) + " ns";
}

// What a window state's priors take from elsewhere than initial_prior × inflation.
struct PriorOverrides {
  std::optional<double> yaw_sigma_rad;
  std::optional<Eigen::Vector3d> gyro_bias_sigma_radps;
  std::optional<double> velocity_sigma_mps;
  std::optional<double> position_sigma_m;
  std::optional<double> bias_inflation;  // of the bias sigmas, instead of the state's
  bool pose = true;                      // false: a LiDAR registration places the state instead
};

}  // namespace

class Estimator::Impl {
 public:
  Impl(EstimatorConfig config, DatasetCalib calib)
      : cfg_(std::move(config)),
        calib_(std::move(calib)),
        aiding_(cfg_, calib_),
        window_(window_options(cfg_)) {
    // The IMU's noise comes from its calibration (datasheet or identified values) when given,
    // scaled by imu_noise_scale to absorb vibration and unmodelled effects (docs/imu.md).
    if (calib_.imu && calib_.imu->gyroscope_noise_density > 0.0 &&
        calib_.imu->accelerometer_noise_density > 0.0) {
      ImuNoiseParams n;
      n.gyro_noise_density = calib_.imu->gyroscope_noise_density;
      n.acc_noise_density = calib_.imu->accelerometer_noise_density;
      n.gyro_bias_random_walk = calib_.imu->gyroscope_random_walk;
      n.acc_bias_random_walk = calib_.imu->accelerometer_random_walk;
      cfg_.imu.noise = n.scaled(cfg_.imu_noise_scale);
    }
    cfg_.imu.noise.acc_noise_density *= cfg_.acc_noise_scale;
    health_.flow_noise_from_calibration = aiding_.flow_noise_from_calibration();
    propagation_.gravity_mps2 = cfg_.imu.gravity_mps2;
    propagation_.max_sample_gap_s = cfg_.imu.max_sample_gap_s;
    if (cfg_.use_lidar) {
      if (!calib_.lidar) {
        throw ConfigError("Estimator: use_lidar is true but the calibration has no lidar0");
      }
      T_b_l_ = calib_.lidar->base.T_b_s;
      lidar_offset_ns_ = s_to_ns(calib_.lidar->base.time_offset_s);
      lidar_.emplace(cfg_.lidar, T_b_l_, propagation_);
      health_.lidar.status = SubsystemStatus::kOk;
    }
    if (cfg_.use_camera) {
      if (!calib_.cam) {
        throw ConfigError("Estimator: use_camera is true but the calibration has no cam0");
      }
      visual_.emplace(cfg_.camera, *calib_.cam);
    }
  }

  // A sample that follows a gap longer than imu.max_sample_gap_s is held until the next one
  // tells whether the stream really went on from there (an outage) or the held stamp was a
  // stray (a corrupt clock value): accepting a stray far-future stamp would reject every later
  // sample as going back.
  MessageStatus add_imu(const ImuSample& sample) {
    SensorHealth& h = health_.imu;
    ++h.received;
    if (!finite(sample))
      return reject(h, MessageStatus::kRejectedInvalid, "non-finite IMU sample", sample.t_ns);
    if (!plausible(sample)) {
      return reject(h, MessageStatus::kRejectedInvalid,
                    "IMU sample beyond any IMU's range (1000 rad/s, 10^4 m/s^2)", sample.t_ns);
    }
    if (!stamp_in_range(sample.t_ns))
      return reject(h, MessageStatus::kRejectedInvalid, kStampRangeError, sample.t_ns);
    if (imu_held_) {
      if (sample.t_ns == imu_held_->t_ns) {
        return reject(h, MessageStatus::kRejectedOrder, "duplicate IMU stamp", sample.t_ns);
      }
      if (sample.t_ns > imu_held_->t_ns) {
        accept_imu(*imu_held_, true);  // the stream goes on after the gap: an outage
        imu_held_.reset();
      } else if (imu_.empty() || sample.t_ns > imu_.back().t_ns) {
        --h.pending;
        reject(h, MessageStatus::kRejectedInvalid,
               "IMU stamp " + std::to_string(imu_held_->t_ns) +
                   " ns jumped ahead and the next sample did not follow it",
               imu_held_->t_ns);
        imu_held_.reset();
      }  // else the sample goes back even before the gap: rejected below, the held one stays
    }
    if (!imu_.empty() && sample.t_ns <= imu_.back().t_ns) {
      return reject(
          h, MessageStatus::kRejectedOrder,
          sample.t_ns == imu_.back().t_ns ? "duplicate IMU stamp" : "IMU stamp going back",
          sample.t_ns);
    }
    if (!imu_.empty() && ns_to_s(sample.t_ns - imu_.back().t_ns) > cfg_.imu.max_sample_gap_s) {
      imu_held_ = sample;
      ++h.pending;
      return MessageStatus::kAccepted;
    }
    accept_imu(sample, false);
    return MessageStatus::kAccepted;
  }

  void accept_imu(const ImuSample& sample, bool was_held) {
    SensorHealth& h = health_.imu;
    if (was_held) {
      --h.pending;
      ++health_.imu_gaps;
      h.status = SubsystemStatus::kDegraded;
      h.last_error = imu_gap_message(imu_.back().t_ns, sample.t_ns);
    } else {
      h.status = SubsystemStatus::kOk;
    }
    imu_.push_back(sample);
    ++h.used;
    process(false);
    if (initialized_ && imu_state_callback_) {
      if (auto s = latest_state()) imu_state_callback_(*s);
    }
  }

  MessageStatus add_lidar_scan(const LidarScan& scan_in) {
    SensorHealth& h = health_.lidar;
    ++h.received;
    if (!cfg_.use_lidar) {  // a valid scan this configuration does not fuse (like the aiding)
      ++h.ignored;
      return MessageStatus::kIgnored;
    }
    if (!stamp_in_range(scan_in.t_ns))
      return reject(h, MessageStatus::kRejectedInvalid, kStampRangeError, scan_in.t_ns);
    LidarScan scan = scan_in;
    scan.t_ns += lidar_offset_ns_;
    if (scan.points.empty())
      return reject(h, MessageStatus::kRejectedInvalid, "empty scan", scan.t_ns);
    // Missed returns (non-finite, or at the origin) are dropped point by point in the front
    // end; a scan of nothing else holds no return at all.
    if (std::none_of(scan.points.begin(), scan.points.end(), [](const LidarPoint& p) {
          return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                 (p.x != 0.0f || p.y != 0.0f || p.z != 0.0f);
        })) {
      return reject(h, MessageStatus::kRejectedInvalid, "scan without a finite return", scan.t_ns);
    }
    const bool far_ahead = !imu_ahead_ok(scan.t_ns);
    if (far_ahead && !may_lead_through_outage(scan.t_ns)) {
      return reject(h, MessageStatus::kRejectedInvalid,
                    "scan " + lead_report(scan.t_ns) + " and beyond lidar.outage_track_max_s = " +
                        message_number(cfg_.lidar.outage_track_max_s) + " s",
                    scan.t_ns);
    }
    if (scan.has_time) {
      for (const auto& p : scan.points) {
        if (!std::isfinite(p.time) || p.time < 0.0f || p.time > 1.0f) {
          return reject(h, MessageStatus::kRejectedInvalid,
                        "point time outside [0, 1] s after the stamp", scan.t_ns);
        }
      }
    }
    if (scan_held_) release_held_scan(scan.t_ns);
    const TimeNs newest = scans_.empty() ? last_scan_ns_ : scans_.back().t_ns;
    if (scan.t_ns <= newest) {
      if (scan.t_ns <= last_scan_ns_) {
        return reject(h, MessageStatus::kRejectedLate, "scan older than the last processed one",
                      scan.t_ns);
      }
      return reject(h, MessageStatus::kRejectedOrder,
                    scan.t_ns == newest ? "duplicate scan stamp" : "scan stamp going back",
                    scan.t_ns);
    }
    ++h.pending;
    if (far_ahead) {
      scan_held_ = std::move(scan);
      return MessageStatus::kAccepted;
    }
    scans_.push_back(std::move(scan));
    process(false);
    return MessageStatus::kAccepted;
  }

  // The scan held for being far ahead of the IMU, when the next scan comes at `next_ns`: if
  // that one follows it, the LiDAR went on through an IMU outage and the held scan is kept;
  // if not, the held stamp was a stray.
  void release_held_scan(TimeNs next_ns) {
    LidarScan held = std::move(*scan_held_);
    scan_held_.reset();
    if (next_ns > held.t_ns) {
      scans_.push_back(std::move(held));
      process(false);
      return;
    }
    --health_.lidar.pending;
    reject(health_.lidar, MessageStatus::kRejectedInvalid,
           "scan stamp " + std::to_string(held.t_ns) +
               " ns far ahead of the IMU, and the next scan did not follow it",
           held.t_ns);
  }

  MessageStatus add_magnetometer(const MagSample& m) {
    const char* invalid = !m.field_uT.allFinite() ? "non-finite magnetometer"
                          : m.field_uT.cwiseAbs().maxCoeff() > kMaxFieldUt
                              ? "magnetometer reading beyond any magnetometer's range (10^5 uT)"
                              : "";
    return buffer_aiding(m, invalid, aiding_.uses_magnetometer(),
                         calib_.mag ? std::optional<SensorCalib>(calib_.mag->base) : std::nullopt,
                         mag_, health_.mag, "magnetometer");
  }
  MessageStatus add_optical_flow(const FlowSample& f) {
    const bool finite = std::isfinite(f.v_x_mps) && std::isfinite(f.v_y_mps) &&
                        std::isfinite(f.height_m) && std::isfinite(f.flow_x_radps) &&
                        std::isfinite(f.flow_y_radps);
    std::string invalid = finite ? "" : "non-finite flow";
    // The calibration's kind picks the noise it states (FlowCalib): a reading of the other
    // kind would be weighted with the wrong one.
    if (finite && calib_.flow && f.angular != calib_.flow->angular) {
      invalid = std::string(f.angular ? "angular flow" : "velocity-and-height flow") +
                " reading, but the flow0 calibration is " +
                (calib_.flow->angular ? "angular" : "velocity_height");
    }
    return buffer_aiding(f, invalid, aiding_.uses_flow(),
                         calib_.flow ? std::optional<SensorCalib>(calib_.flow->base) : std::nullopt,
                         flow_, health_.flow, "flow");
  }
  MessageStatus add_range(const RangeSample& r) {
    return buffer_aiding(
        r, std::isfinite(r.range_m) ? "" : "non-finite range",
        aiding_.uses_range() && calib_.range.has_value(),
        calib_.range ? std::optional<SensorCalib>(calib_.range->base) : std::nullopt, range_,
        health_.range, "range");
  }

  MessageStatus add_polarization_image(const CameraFrame& frame) {
    std::string invalid;
    if (calib_.cam) {
      const CameraCalib& c = *calib_.cam;
      const ImageU8& im = frame.image;
      if (im.width != c.width || im.height != c.height || im.channels != 1 ||
          im.data.size() != static_cast<std::size_t>(c.width) * c.height) {
        invalid = "camera frame of " + std::to_string(im.width) + "x" + std::to_string(im.height) +
                  "x" + std::to_string(im.channels) + " with " + std::to_string(im.data.size()) +
                  " bytes of pixels, the calibration says " + std::to_string(c.width) + "x" +
                  std::to_string(c.height) + "x1";
      }
    }
    // A real sensor's noise never repeats a frame byte for byte: a repeat is a stuck driver (or
    // a noise-free render), whose still image would read as standing still. (A repeated
    // message, same stamp too, is a duplicate stamp instead.)
    if (invalid.empty() && visual_ && last_camera_ns_ && frame.t_ns > *last_camera_ns_ &&
        frame.image.data == last_camera_image_) {
      invalid = "camera frame identical to the previous one (a stuck camera driver?)";
    }
    const MessageStatus status =
        buffer_aiding(frame, invalid, visual_.has_value(),
                      calib_.cam ? std::optional<SensorCalib>(calib_.cam->base) : std::nullopt,
                      cam_, health_.camera, "camera");
    if (status == MessageStatus::kAccepted) {
      last_camera_image_ = frame.image.data;
      last_camera_ns_ = frame.t_ns;
    }
    return status;
  }

  void flush() {
    // The last sample after a gap: nothing came to contradict it.
    if (imu_held_) accept_imu(*std::exchange(imu_held_, std::nullopt), true);
    if (scan_held_) scans_.push_back(std::move(*std::exchange(scan_held_, std::nullopt)));
    process(true);
    health_.camera.unprocessed += cam_.size();
    health_.camera.pending -= cam_.size();
    cam_.clear();
    health_.lidar.unprocessed += scans_.size();
    health_.lidar.pending -= scans_.size();
    scans_.clear();
    for (auto [buf_size, h] : {std::pair{mag_.size(), &health_.mag},
                               {flow_.size(), &health_.flow},
                               {range_.size(), &health_.range}}) {
      h->unprocessed += buf_size;
      h->pending -= buf_size;
    }
    mag_.clear();
    flow_.clear();
    range_.clear();
  }

  bool initialized() const { return initialized_; }

  std::optional<StateEstimate> latest_state() const {
    if (!initialized_ || window_.empty()) return std::nullopt;
    const NavState s0 = window_.newest().nav_state();
    StateEstimate out;
    out.state = s0;
    out.covariance = newest_covariance_;
    if (imu_.empty() || imu_.back().t_ns <= s0.t_ns) return out;
    try {
      const std::vector<ImuSample> samples = imu_between(s0.t_ns, imu_.back().t_ns);
      ImuPreintegration pim(cfg_.imu, s0.b_a, s0.b_g);
      pim.add_range(samples, s0.t_ns, imu_.back().t_ns);
      out.state = pim.predict(s0);
      out.state.t_ns = imu_.back().t_ns;
      out.covariance = propagate_covariance(s0, newest_covariance_, pim);
    } catch (const InputError&) {
      // A gap after the newest state: report the state itself (health carries the gap).
    }
    return out;
  }

  // Whether the next pose-graph node is linked to the last one (not after a reinitialization).
  bool graph_chain_continues() const { return !graph_chain_broken_ && !graph_nodes_.empty(); }

  // A state leaving the window, as the window left it, becomes a pose-graph node; so do, at a
  // reinitialization, the states reported before it, as the last good solve left them. The
  // state a reinitialization restarts from was never reported and is no node: one smoothed pose
  // per reported state.
  void record_graph_node(TimeNs t_ns, const SE3& T_w_b) {
    if (!cfg_.pose_graph.enabled || t_ns == restart_state_ns_) return;
    if (!graph_nodes_.empty() && t_ns <= graph_nodes_.back().t_ns) return;  // recorded already
    graph_nodes_.push_back({t_ns, T_w_b, graph_chain_continues()});
    graph_chain_broken_ = false;
  }

  SmoothedTrajectory smoothed_trajectory() const {
    if (!cfg_.pose_graph.enabled) {
      throw ConfigError("Estimator::smoothed_trajectory: pose_graph.enabled is false");
    }
    std::vector<PoseGraphNode> nodes = graph_nodes_;
    bool follows = graph_chain_continues();
    for (std::size_t i = 0; i < window_.size(); ++i) {
      const WindowState& s = window_.state(i);
      if (s.t_ns == restart_state_ns_) continue;
      nodes.push_back({s.t_ns, s.nav_state().T_w_b(), follows});
      follows = true;
    }
    return solve_pose_graph(nodes, aiding_.fused_heights(), cfg_.pose_graph, cfg_.range.loss);
  }

  std::vector<KeyframePose> keyframes() const {
    std::vector<KeyframePose> out;
    for (const auto& k : keyframes_) out.push_back({k.t_ns, k.T_w_b});
    return out;
  }

  std::vector<Eigen::Vector3f> map_points() const {
    PointCloud3f all;
    for (const auto& k : keyframes_) {
      const SE3 T_w_l = k.T_w_b * T_b_l_;
      const Eigen::Matrix3f R = T_w_l.rotation().cast<float>();
      const Eigen::Vector3f t = T_w_l.translation().cast<float>();
      for (const auto& p : k.points_l) all.push_back(R * p + t);
    }
    return voxel_downsample(all, cfg_.lidar.global_map_voxel_m);
  }

  const Health& health() const { return health_; }

  std::function<void(const StateUpdate&)> update_callback_;
  std::function<void(const StateEstimate&)> imu_state_callback_;

 private:
  struct KeyframeRecord {
    TimeNs t_ns;
    SE3 T_w_b;
    PointCloud3f points_l;  // edge + plane features in the LiDAR frame (for the global map)
  };

  SlidingWindow::Options window_options(const EstimatorConfig& c) const {
    SlidingWindow::Options o;
    o.max_iterations = c.window.max_iterations;
    o.with_flow_scale = aiding_.estimates_flow_scale();
    return o;
  }

  // Validation shared by the aiding and camera streams: valid content (`invalid` says what is
  // wrong, empty if nothing), strictly increasing stamps; the sensor's time offset is applied;
  // an unconfigured sensor is counted, not silently dropped.
  template <typename Sample>
  MessageStatus buffer_aiding(Sample sample, const std::string& invalid, bool used,
                              const std::optional<SensorCalib>& calib, std::deque<Sample>& buffer,
                              SensorHealth& h, const char* name) {
    ++h.received;
    if (!used) {
      ++h.ignored;
      return MessageStatus::kIgnored;
    }
    if (!invalid.empty()) return reject(h, MessageStatus::kRejectedInvalid, invalid, sample.t_ns);
    if (!stamp_in_range(sample.t_ns))
      return reject(h, MessageStatus::kRejectedInvalid, kStampRangeError, sample.t_ns);
    if (calib) sample.t_ns += s_to_ns(calib->time_offset_s);
    if (!imu_ahead_ok(sample.t_ns)) {
      return reject(h, MessageStatus::kRejectedInvalid,
                    std::string(name) + " " + lead_report(sample.t_ns), sample.t_ns);
    }
    // A stream's first message has no lower bound (a stamp of 0 ns is a valid first stamp).
    const auto taken = last_aiding_ns_.find(name);
    const TimeNs newest = !buffer.empty()                  ? buffer.back().t_ns
                          : taken != last_aiding_ns_.end() ? taken->second
                                                           : std::numeric_limits<TimeNs>::min();
    if (sample.t_ns <= newest) {
      return reject(
          h, MessageStatus::kRejectedOrder,
          std::string(name) + (sample.t_ns == newest ? " duplicate stamp" : " stamp going back"),
          sample.t_ns);
    }
    // Older than the newest state: its state was made without it (it came later than
    // reorder_tolerance_s allows), and the next one is not where it was measured.
    const TimeNs made = cfg_.use_lidar ? last_scan_ns_ : last_state_ns_;
    if (sample.t_ns < made) {
      return reject(h, MessageStatus::kRejectedLate,
                    std::string(name) + " older than the newest state (" + std::to_string(made) +
                        " ns): later than reorder_tolerance_s allows",
                    sample.t_ns);
    }
    if (h.status == SubsystemStatus::kUnused) h.status = SubsystemStatus::kOk;
    buffer.push_back(std::move(sample));
    ++h.pending;
    process(false);
    return MessageStatus::kAccepted;
  }

  // Pops the buffered messages up to t_end: they belong to the state being added.
  template <typename Sample>
  std::vector<Sample> take_until(std::deque<Sample>& buffer, TimeNs t_end, SensorHealth& h,
                                 const char* name) {
    std::vector<Sample> out;
    while (!buffer.empty() && buffer.front().t_ns <= t_end) {
      out.push_back(buffer.front());
      buffer.pop_front();
      --h.pending;
    }
    if (!out.empty()) last_aiding_ns_[name] = out.back().t_ns;
    return out;
  }

  // The IMU is the clock: a message stamped further ahead of it than max_stamp_lead_s is a
  // stray stamp (kept, it would make every later message of its stream look as going back).
  bool imu_ahead_ok(TimeNs t_ns) const {
    return imu_.empty() || ns_to_s(t_ns - imu_.back().t_ns) <= cfg_.max_stamp_lead_s;
  }
  // A scan further ahead of the IMU than max_stamp_lead_s may be an IMU outage under a LiDAR
  // that goes on (the outage track registers its scans), up to lidar.outage_track_max_s after
  // the last IMU sample. It is held until the next scan tells (release_held_scan), as add_imu
  // holds a sample after a gap.
  bool may_lead_through_outage(TimeNs t_ns) const {
    return initialized_ && lidar_ && !imu_.empty() &&
           ns_to_s(t_ns - imu_.back().t_ns) <= cfg_.lidar.outage_track_max_s;
  }
  std::string lead_report(TimeNs t_ns) const {
    return "stamped " + std::to_string(ns_to_s(t_ns - imu_.back().t_ns)) +
           " s ahead of the newest IMU sample (max_stamp_lead_s = " +
           std::to_string(cfg_.max_stamp_lead_s) + ")";
  }

  MessageStatus reject(SensorHealth& h, MessageStatus status, const std::string& why, TimeNs t_ns) {
    if (status == MessageStatus::kRejectedInvalid) ++h.rejected_invalid;
    if (status == MessageStatus::kRejectedOrder) ++h.rejected_order;
    if (status == MessageStatus::kRejectedLate) ++h.rejected_late;
    h.last_error = why + " (t = " + std::to_string(t_ns) + " ns)";
    return status;
  }

  // Samples covering [t0, t1]: everything inside plus the neighbours just outside, so that the
  // ends can be interpolated.
  std::vector<ImuSample> imu_between(TimeNs t0, TimeNs t1) const {
    auto first = std::upper_bound(imu_.begin(), imu_.end(), t0,
                                  [](TimeNs t, const ImuSample& s) { return t < s.t_ns; });
    if (first != imu_.begin()) --first;
    auto last = std::lower_bound(imu_.begin(), imu_.end(), t1,
                                 [](const ImuSample& s, TimeNs t) { return s.t_ns < t; });
    if (last != imu_.end()) ++last;
    return std::vector<ImuSample>(first, last);
  }

  // imu_gap_message for the first gap longer than imu.max_sample_gap_s between consecutive
  // samples; empty when there is none.
  std::string imu_gap_report(const std::vector<ImuSample>& samples) const {
    for (std::size_t i = 1; i < samples.size(); ++i) {
      if (ns_to_s(samples[i].t_ns - samples[i - 1].t_ns) > cfg_.imu.max_sample_gap_s) {
        return imu_gap_message(samples[i - 1].t_ns, samples[i].t_ns);
      }
    }
    return {};
  }

  double sweep_duration(const LidarScan& scan) const {
    if (!scan.has_time) return cfg_.lidar.sweep_duration_s;
    float t_max = 0.0f;
    for (const auto& p : scan.points) t_max = std::max(t_max, p.time);
    return std::max(static_cast<double>(t_max), 1e-3);
  }

  // Creates window states in time order: one per LiDAR scan once the IMU covers its whole
  // sweep (plus the reorder tolerance), or, without LiDAR, one per tick of the state clock once
  // the IMU covers the tick. When flushing, whatever the IMU covers. Nothing depends on arrival
  // timing beyond the reorder tolerance.
  void process(bool flushing) {
    const TimeNs tolerance = flushing ? 0 : s_to_ns(cfg_.reorder_tolerance_s);
    if (!cfg_.use_lidar) {
      while (!imu_.empty()) {
        TimeNs t = next_clock_tick();
        // Inside an IMU outage every tick would restart the window: one restart, at its end.
        if (const std::optional<TimeNs> end = imu_outage_end(t)) t = *end;
        if (imu_.back().t_ns < t + tolerance) break;
        last_state_ns_ = t;
        handle_update(t, nullptr);
        trim_imu();
      }
      return;
    }
    while (!scans_.empty() && !imu_.empty()) {
      const LidarScan& scan = scans_.front();
      const TimeNs t_end = scan.t_ns + s_to_ns(sweep_duration(scan));
      if (imu_.back().t_ns < t_end + tolerance) break;
      LidarScan current = std::move(scans_.front());
      scans_.pop_front();
      --health_.lidar.pending;
      last_scan_ns_ = current.t_ns;
      if (imu_.front().t_ns > current.t_ns) {
        // The scan starts before the IMU stream: nothing to predict or initialize from.
        reject(health_.lidar, MessageStatus::kRejectedLate, "scan before the first IMU sample",
               current.t_ns);
        continue;
      }
      // A sweep inside an IMU outage has no motion to deskew or predict with; each such scan
      // used to restart the window. It extends the outage track instead (outage_track.hpp),
      // and the first scan after the outage restarts the window once, placed by the track.
      if (initialized_) {
        if (const std::string gap = imu_gap_report(imu_between(current.t_ns, t_end));
            !gap.empty()) {
          track_through_outage(current, gap);
          continue;
        }
      }
      handle_update(current.t_ns, &current);
      trim_imu();
    }
  }

  // A scan inside an IMU outage: one step of the outage track (started at the last good state
  // for a new outage), `used` when it registers, else `skipped`.
  void track_through_outage(const LidarScan& scan, const std::string& gap) {
    if (!outage_track_.started_at(last_good_.t_ns)) outage_track_.start(last_good_);
    const std::optional<OutagePlacement> placed =
        outage_track_.step(*lidar_, scan, sweep_duration(scan), {}, cfg_.divergence.max_speed_mps);
    if (!placed) {
      ++health_.lidar.skipped;
      health_.lidar.last_error = "scan inside an IMU outage (" + gap + ")";
      if (outage_track_.lost()) {
        health_.lidar.last_error += ", not tracked: " + outage_track_.lost_reason();
      }
      return;
    }
    ++health_.lidar.used;
    count_placement(*placed);
  }

  // An outage registration (a track step or the restart's placement) into the LiDAR's health.
  void count_placement(const OutagePlacement& placed) {
    StateUpdate unreported;
    record_registration(placed.reg, &unreported);
    health_.lidar_frontend.points_dropped += placed.counts.points_dropped;
    health_.lidar_frontend.scans_without_time += placed.counts.scans_without_time;
  }

  // Without LiDAR: the first tick is static_window_s after the first IMU sample (enough history
  // for the static initialisation), then every 1/state_rate_hz.
  TimeNs next_clock_tick() const {
    const TimeNs period = s_to_ns(1.0 / cfg_.state_rate_hz);
    if (last_state_ns_ == std::numeric_limits<TimeNs>::min()) {
      return imu_.front().t_ns + s_to_ns(cfg_.static_window_s);
    }
    return last_state_ns_ + period;
  }

  // The first sample after an IMU gap longer than imu.max_sample_gap_s that t lies in.
  std::optional<TimeNs> imu_outage_end(TimeNs t) const {
    const auto after = std::upper_bound(imu_.begin(), imu_.end(), t,
                                        [](TimeNs x, const ImuSample& s) { return x < s.t_ns; });
    if (after == imu_.begin() || after == imu_.end()) return std::nullopt;
    if (ns_to_s(after->t_ns - std::prev(after)->t_ns) <= cfg_.imu.max_sample_gap_s) {
      return std::nullopt;
    }
    return after->t_ns;
  }

  void trim_imu() {
    TimeNs keep_from = imu_.empty() ? 0 : imu_.back().t_ns - s_to_ns(cfg_.imu_buffer_s);
    if (!window_.empty()) keep_from = std::min(keep_from, window_.newest().t_ns - s_to_ns(0.5));
    while (imu_.size() > 2 && imu_[1].t_ns < keep_from) imu_.pop_front();
  }

  SensorHealth& driving_sensor() { return cfg_.use_lidar ? health_.lidar : health_.imu; }

  void handle_update(TimeNs t_ns, const LidarScan* scan) {
    const auto t0 = StageClock::now();
    StateUpdate update;
    update.t_ns = t_ns;
    update.has_scan = scan != nullptr;
    if (!initialized_ && !try_initialize(t_ns)) {
      if (scan) ++health_.lidar.skipped;
      return;
    }
    try {
      if (!add_state(t_ns, scan, &update)) {
        if (scan) ++health_.lidar.skipped;  // its solution diverged and was thrown away
        return;
      }
    } catch (const InputError& e) {
      // Typically an IMU gap inside the interval: restart from the last good state.
      driving_sensor().last_error = e.what();
      const bool placed =
          reinitialize(t_ns, std::string("input error while adding a state: ") + e.what(), scan);
      if (scan) ++(placed ? health_.lidar.used : health_.lidar.skipped);
      return;
    }
    update.timing.total_ms = ms_since(t0);
    if (scan) ++health_.lidar.used;
    if (update_callback_) update_callback_(update);
  }

  // Takes the magnetometer, flow and range messages stamped up to t_ns out of their buffers
  // as skipped: they predate the first (or restart) state. Returns the magnetometer's, from
  // which the initialization takes its heading.
  std::vector<MagSample> skip_aiding_until(TimeNs t_ns) {
    std::vector<MagSample> mag = take_until(mag_, t_ns, health_.mag, "magnetometer");
    health_.mag.skipped += mag.size();
    health_.flow.skipped += take_until(flow_, t_ns, health_.flow, "flow").size();
    health_.range.skipped += take_until(range_, t_ns, health_.range, "range").size();
    return mag;
  }

  bool try_initialize(TimeNs t_ns) {
    ++health_.init_attempts;
    const TimeNs window_start = t_ns - s_to_ns(cfg_.static_window_s);
    std::vector<ImuSample> window;
    for (const auto& s : imu_) {
      if (s.t_ns >= window_start && s.t_ns <= t_ns) window.push_back(s);
    }
    if (window.size() < 2) {
      health_.init_report = "waiting for IMU data before the first state";
      return false;
    }
    const StaticInitResult init = static_initialize(window, cfg_.static_init);
    health_.init_report = init.report;
    NavState s0;
    std::optional<Eigen::Vector3d> gyro_bias_sigma;
    if (init.is_static) {
      s0 = init.initial_state(t_ns);
      if (visual_) visual_->set_rest_vibration(init.acc_std_mps2);
      if (cfg_.initial_prior.acc_bias_from_window) {
        const Eigen::Vector3d& a = init.acc_mean_mps2;
        s0.b_a = (a.norm() - cfg_.imu.gravity_mps2) * a.normalized();
      }
      if (cfg_.initial_prior.gyro_bias_from_window) {
        const GyroBiasEstimate b =
            gyro_bias_after_window(init, cfg_.initial_prior.gyro_bias_sigma_radps);
        s0.b_g = b.mean_radps;
        gyro_bias_sigma = b.sigma_radps;
        char line[160];
        std::snprintf(line, sizeof(line),
                      "  gyro bias prior from the window: (%.3g, %.3g, %.3g) +- (%.2g, %.2g, "
                      "%.2g) rad/s\n",
                      b.mean_radps.x(), b.mean_radps.y(), b.mean_radps.z(), b.sigma_radps.x(),
                      b.sigma_radps.y(), b.sigma_radps.z());
        health_.init_report += line;
      }
    } else if (cfg_.allow_moving_start &&
               std::abs(init.acc_mean_mps2.norm() - cfg_.imu.gravity_mps2) <
                   cfg_.static_init.max_gravity_error_mps2) {
      // A gently moving start (a hovering drone): tilt from the mean specific force, gyro bias
      // zero (its prior then carries the whole uncertainty), velocity zero within its prior.
      s0.t_ns = t_ns;
      s0.q_w_b = init.q_w_b;
      health_.last_event = "initialized from a moving start (tilt from the mean specific force)";
    } else {
      // Not a static start: keep waiting for a still moment (reported in health).
      health_.estimator = SubsystemStatus::kFailed;
      health_.last_event = "non-static start: static initialisation refused";
      return false;
    }
    // Aiding messages up to the first state: the magnetometer's give the initial ENU heading;
    // the rest predate the estimate.
    std::vector<MagSample> mag_window;
    const TimeNs mag_window_start = t_ns - s_to_ns(cfg_.magnetometer.static_window_s);
    for (const auto& m : skip_aiding_until(t_ns)) {
      if (m.t_ns >= mag_window_start) mag_window.push_back(m);
    }
    health_.camera.skipped += take_until(cam_, t_ns, health_.camera, "camera").size();
    const std::optional<double> yaw_sigma = aiding_.initialize(s0, mag_window);
    WindowState& w = window_.push(s0);
    PriorOverrides priors;
    priors.yaw_sigma_rad = yaw_sigma;
    priors.gyro_bias_sigma_radps = gyro_bias_sigma;
    add_state_priors(w, s0, 1.0, priors);
    aiding_.add_first_state_factors(window_, w);
    last_good_ = s0;
    initialized_ = true;
    health_.initialized = true;
    health_.estimator = SubsystemStatus::kOk;
    if (init.is_static) health_.last_event = "initialized from a static window";
    return true;
  }

  // Gauge and initial uncertainty: position and yaw tight (they define the world frame), tilt,
  // velocity and biases as configured; `o` replaces some of them (a restart), or drops the
  // pose prior where a LiDAR factor places the state in the map's frame. The rotation prior is
  // expressed in the body tangent: δθ_w = R_w_b·δθ_b, so Λ_θ,b = R_w_bᵀ·diag(1/σ_tilt², 1/σ_tilt²,
  // 1/σ_yaw²)·R_w_b.
  void add_state_priors(WindowState& w, const NavState& s, double inflation,
                        const PriorOverrides& o = {}) {
    const InitialPriorConfig& p = cfg_.initial_prior;
    const Eigen::Vector3d gyro_bias_sigma =
        o.gyro_bias_sigma_radps.value_or(Eigen::Vector3d::Constant(p.gyro_bias_sigma_radps));
    if (o.pose) {
      const double yaw_sigma = o.yaw_sigma_rad.value_or(p.yaw_sigma_rad);
      Matrix6d info = Matrix6d::Zero();
      info.topLeftCorner<3, 3>() =
          Eigen::Matrix3d::Identity() /
          std::pow(o.position_sigma_m.value_or(inflation * p.position_sigma_m), 2);
      const Eigen::Vector3d rot_var(std::pow(inflation * p.tilt_sigma_rad, 2),
                                    std::pow(inflation * p.tilt_sigma_rad, 2),
                                    std::pow(inflation * yaw_sigma, 2));
      const Eigen::Matrix3d R = s.R_w_b();
      info.bottomRightCorner<3, 3>() = R.transpose() * rot_var.cwiseInverse().asDiagonal() * R;
      window_.add_factor({make_pose_prior_factor(s.T_w_b(), sqrt_information_from(info)),
                          nullptr,
                          {w.pose.data()}});
    }
    window_.add_factor(normal_prior(
        w.v_w.data(), s.v_w, o.velocity_sigma_mps.value_or(inflation * p.velocity_sigma_mps)));
    const double bias_inflation = o.bias_inflation.value_or(inflation);
    window_.add_factor(normal_prior(w.b_a.data(), s.b_a, bias_inflation * p.acc_bias_sigma_mps2));
    window_.add_factor(normal_prior(w.b_g.data(), s.b_g, bias_inflation * gyro_bias_sigma));
  }

  // The non-holonomic constraint of a wheeled vehicle on a new state (docs/factors.md §12),
  // every state after the first or a restart one. One per state: the constraint is a model
  // whose error (slip) is correlated over a turn, so more would overstate it.
  void add_non_holonomic(WindowState& state, const Eigen::Vector3d& omega_meas_radps) {
    const NonHolonomicConfig& c = cfg_.non_holonomic;
    window_.add_factor({make_non_holonomic_factor(c.R_b_v(), c.reference_point_m, omega_meas_radps,
                                                  c.lateral_sigma_mps, c.vertical_sigma_mps),
                        std::make_shared<ceres::HuberLoss>(c.huber_scale),
                        {state.pose.data(), state.v_w.data(), state.b_g.data()}});
    ++health_.non_holonomic_constraints;
  }

  // The LiDAR factor of a registered scan on a window state's pose.
  void add_lidar_factor(WindowState& state, const RegistrationResult& reg) {
    const BodyPoseMeasurement m =
        body_pose_from_lidar(reg.measurement_T_m_l, reg.information, T_b_l_);
    window_.add_factor({make_pose_prior_factor(m.T_w_b, sqrt_information_from(m.information)),
                        std::make_shared<ceres::HuberLoss>(cfg_.window.lidar_huber_scale),
                        {state.pose.data()}});
  }

  // One new window state at t_ns: IMU factor from the previous state, the LiDAR factor when a
  // scan is given, optimization, divergence check, keyframe, marginalization. False when the
  // solution diverged (the window was reinitialized).
  bool add_state(TimeNs t_ns, const LidarScan* scan, StateUpdate* update) {
    ScanTiming& timing = update->timing;
    const bool first = window_.newest().t_ns == t_ns;  // the initialisation state
    const NavState prev = window_.newest().nav_state();

    // IMU prediction to the new stamp, and the preintegration for the IMU factor.
    NavState predicted = prev;
    Matrix15d P_predicted = newest_covariance_;
    std::optional<ImuPreintegration> pim;
    Eigen::Vector3d omega_at_state = Eigen::Vector3d::Zero();  // the gyro interpolated at t_ns
    if (!first) {
      const std::vector<ImuSample> samples = imu_between(prev.t_ns, t_ns);
      // Interpolating across an IMU outage would invent the motion: restart instead.
      if (const std::string gap = imu_gap_report(samples); !gap.empty()) throw InputError(gap);
      // An accelerometer fault declared by the IMU-vs-flow test loosens the bias random walk.
      pim.emplace(aiding_.imu_params(cfg_.imu), prev.b_a, prev.b_g);
      pim->add_range(samples, prev.t_ns, t_ns);
      if (cfg_.non_holonomic.enabled) {
        omega_at_state = sample_at(samples, t_ns).gyro_radps;  // add_range checked the cover
      }
      predicted = pim->predict(prev);
      predicted.t_ns = t_ns;
      P_predicted = propagate_covariance(prev, newest_covariance_, *pim);
    }

    std::optional<LidarStep> lidar;
    if (scan) {
      const double sweep_s = sweep_duration(*scan);
      lidar = lidar_->process(*scan, sweep_s, predicted, P_predicted.topLeftCorner<6, 6>(),
                              imu_between(t_ns, t_ns + s_to_ns(sweep_s)), health_.lidar_frontend,
                              timing);
    }

    WindowState* state = &window_.newest();
    if (!first) {
      NavState initial = predicted;
      const bool registered = lidar && lidar->reg && lidar->reg->ok();
      if (registered) {
        const SE3 T_w_b = lidar->reg->T_m_l * T_b_l_.inverse();
        initial.q_w_b = T_w_b.quaternion();
        initial.p_w_b = T_w_b.translation();
      }
      WindowState& prev_state = window_.newest();
      state = &window_.push(initial);
      window_.add_factor({std::shared_ptr<ceres::CostFunction>(create_imu_factor(*pim)),
                          nullptr,
                          {prev_state.pose.data(), prev_state.v_w.data(), prev_state.b_a.data(),
                           prev_state.b_g.data(), state->pose.data(), state->v_w.data(),
                           state->b_a.data(), state->b_g.data()}});
      if (lidar && lidar->reg) record_registration(*lidar->reg, update);
      add_aiding(prev_state, *state, predicted, P_predicted.block<3, 3>(6, 6));
      if (cfg_.non_holonomic.enabled) add_non_holonomic(*state, omega_at_state);
      update->magnetometer = aiding_.take_mag_decision();
      if (visual_) {
        // Every state, with or without frames: the gyro's rotation between frames and the
        // blind-camera timer run on (a camera that stops sending is reported blind).
        const std::vector<CameraFrame> frames = take_until(cam_, t_ns, health_.camera, "camera");
        visual_->add_frames(window_, prev_state, prev, *state, predicted, frames,
                            imu_between(prev.t_ns, t_ns), aiding_.imu_params(cfg_.imu), health_);
      }
      if (registered) add_lidar_factor(*state, *lidar->reg);
    }

    auto t = StageClock::now();
    const SolveReport solve = window_.optimize();
    update->solver_iterations = solve.iterations;
    timing.optimization_ms = ms_since(t);
    const NavState estimate = state->nav_state();
    if (const std::string why = divergence_reason(solve, estimate); !why.empty()) {
      reinitialize(t_ns, why);
      return false;
    }
    if (visual_) visual_->after_solve(window_, health_);
    health_.last_update_ns = estimate.t_ns;
    if (health_.estimator == SubsystemStatus::kReinit) health_.estimator = SubsystemStatus::kOk;
    update->state = estimate;
    update->T_w_b = estimate.T_w_b();
    update_keyframe_poses();

    // Keyframe: the scan's features enter the local map at the optimized pose.
    t = StageClock::now();
    if (lidar) {
      const bool time_due = keyframes_.empty() ||
                            ns_to_s(t_ns - keyframes_.back().t_ns) >= cfg_.window.keyframe_time_s;
      if (lidar_->map_empty() || lidar_->wants_keyframe(estimate.T_w_b()) || time_due) {
        lidar_->add_keyframe(estimate.T_w_b(), lidar->features);
        state->keyframe = true;
        update->keyframe = true;
        KeyframeRecord k{t_ns, estimate.T_w_b(), lidar->features.edges};
        k.points_l.insert(k.points_l.end(), lidar->features.planes.begin(),
                          lidar->features.planes.end());
        keyframes_.push_back(std::move(k));
      }
    }
    timing.map_update_ms = ms_since(t);

    t = StageClock::now();
    while (static_cast<int>(window_.size()) > cfg_.window.size) {
      record_graph_node(window_.state(0).t_ns, window_.state(0).nav_state().T_w_b());
      if (visual_) visual_->before_marginalize(window_, window_.state(0), health_);
      window_.marginalize_oldest();
    }
    newest_covariance_ = window_.newest_covariance();
    timing.marginalization_ms = ms_since(t);
    return true;
  }

  // The aiding messages nearest to the new state: up to half-way to the next one (estimated
  // from the last spacing, at most the reorder tolerance ahead).
  // `P_v_pred` is the predicted velocity's covariance [m²/s², world] for the fault test.
  void add_aiding(WindowState& prev, WindowState& state, const NavState& predicted,
                  const Eigen::Matrix3d& P_v_pred) {
    const TimeNs half = std::min((state.t_ns - prev.t_ns) / 2, s_to_ns(cfg_.reorder_tolerance_s));
    const TimeNs t_end = state.t_ns + half;
    AidingBatch batch;
    batch.mag = take_until(mag_, t_end, health_.mag, "magnetometer");
    batch.flow = take_until(flow_, t_end, health_.flow, "flow");
    batch.range = take_until(range_, t_end, health_.range, "range");
    // A flow reading needs the gyro at its stamp. One older than the IMU still held (only
    // after a restart) is lost to the restart; one past the newest sample (at flush) is
    // unprocessed. Both used to throw out of the batch, losing its readings uncounted.
    std::vector<FlowSample> covered;
    for (const FlowSample& f : batch.flow) {
      if (imu_.empty() || f.t_ns < imu_.front().t_ns) {
        ++health_.flow.skipped;
      } else if (f.t_ns > imu_.back().t_ns) {
        ++health_.flow.unprocessed;
      } else {
        covered.push_back(f);
      }
    }
    batch.flow = std::move(covered);
    if (batch.mag.empty() && batch.flow.empty() && batch.range.empty() &&
        !aiding_.estimates_flow_scale()) {
      return;
    }
    TimeNs t_first = state.t_ns;
    for (const auto& f : batch.flow) t_first = std::min(t_first, f.t_ns);
    const std::vector<ImuSample> imu = imu_between(std::min(t_first, prev.t_ns), t_end);
    aiding_.add_factors(window_, prev, state, predicted, P_v_pred, batch, imu, health_);
  }

  void record_registration(const RegistrationResult& reg, StateUpdate* result) {
    LidarHealth& lh = health_.lidar_frontend;
    SensorHealth& h = health_.lidar;
    result->registered = reg.ok();
    if (!reg.ok()) {
      ++lh.registrations_failed;
      lh.last_message = reg.message;
      h.status = SubsystemStatus::kFailed;
      return;
    }
    ++lh.registrations_ok;
    lh.last_num_degenerate = reg.degeneracy.num_degenerate;
    lh.last_min_normalized_eigenvalue = reg.degeneracy.normalized_eigenvalues.minCoeff();
    result->degenerate = reg.degenerate();
    if (reg.degenerate()) {
      ++lh.degenerate_scans;
      h.status = SubsystemStatus::kDegraded;
    } else {
      h.status = SubsystemStatus::kOk;
    }
  }

  std::string divergence_reason(const SolveReport& solve, const NavState& s) const {
    const DivergenceConfig& d = cfg_.divergence;
    if (!solve.usable) return "solver failure: " + solve.message;
    if (!s.is_valid()) return "non-finite state";
    if (s.v_w.norm() > d.max_speed_mps) return "speed beyond divergence.max_speed_mps";
    if (s.b_a.norm() > d.max_acc_bias_mps2) return "accelerometer bias beyond bound";
    if (s.b_g.norm() > d.max_gyro_bias_radps) return "gyro bias beyond bound";
    return {};
  }

  // Restarts the window at t_ns from the last good state (the newest one that passed the
  // checks), keeping the local map, with priors inflated by initial_prior.reinit_inflation:
  // - after a gap of at most 1 s without an IMU outage, carried to t_ns through the IMU;
  // - across an IMU outage, where the motion is unknown, placed by `scan` registered against
  //   the map (outage_placement.hpp: no pose prior then, the scan's LiDAR factor instead), or,
  //   when it is not placed, at a constant-velocity guess with σs as large as the velocity and
  //   the distance it covers; the biases keep un-inflated σs across an outage;
  // - otherwise held in place and at rest.
  // True when `scan` placed the restart state: the scan is then used, not skipped, though no
  // update is reported for it (a restart state never is).
  bool reinitialize(TimeNs t_ns, const std::string& why, const LidarScan* scan = nullptr) {
    ++health_.reinitializations;
    health_.estimator = SubsystemStatus::kReinit;
    health_.last_event = "reinitialized: " + why;
    NavState good = last_good_;
    // The window's states that were reported enter the pose graph as the last good solve left
    // them (the failed one diverged); the graph's chain restarts after them.
    for (const PoseGraphNode& n : last_good_window_) record_graph_node(n.t_ns, n.T_w_b);
    last_good_window_.clear();
    graph_chain_broken_ = true;
    window_.clear();
    if (visual_) visual_->clear();
    if (!good.is_valid() || good.t_ns == 0) {
      initialized_ = false;
      health_.initialized = false;
      return false;
    }
    bool biases_reset = false;
    if (good.b_a.norm() > cfg_.divergence.max_acc_bias_mps2) {
      good.b_a.setZero();
      biases_reset = true;
    }
    if (good.b_g.norm() > cfg_.divergence.max_gyro_bias_radps) {
      good.b_g.setZero();
      biases_reset = true;
    }
    const InitialPriorConfig& p = cfg_.initial_prior;
    PriorOverrides priors;
    std::optional<OutagePlacement> placed;
    if (t_ns > good.t_ns) {
      bool carried = false;
      // Not across an IMU outage: the interpolated samples would invent the motion.
      const bool across_outage = !imu_gap_report(imu_between(good.t_ns, t_ns)).empty();
      if (ns_to_s(t_ns - good.t_ns) <= 1.0 && !across_outage) {
        try {
          ImuPreintegration pim(cfg_.imu, good.b_a, good.b_g);
          pim.add_range(imu_between(good.t_ns, t_ns), good.t_ns, t_ns);
          const NavState next = pim.predict(good);
          carried = next.is_valid() && next.v_w.norm() <= cfg_.divergence.max_speed_mps;
          if (carried) good = next;
        } catch (const InputError&) {
          carried = false;
        }
      }
      if (!carried && across_outage) {
        // The old pose at the usual inflated σs made a moving platform's window explain the
        // LiDAR's displacement by an accelerometer bias, restart after restart. The guess
        // starts from the outage track's newest pose: the last good state when no scan inside
        // the outage was tracked.
        NavState before = good;
        const bool tracked = outage_track_.started_at(last_good_.t_ns) && outage_track_.has_poses();
        if (tracked) {
          if (biases_reset) outage_track_.set_biases(good.b_a, good.b_g);
          const NavState& n = outage_track_.newest();
          before.t_ns = n.t_ns;
          before.q_w_b = n.q_w_b;
          before.p_w_b = n.p_w_b;
          before.v_w = n.v_w;
          health_.last_event +=
              "; tracked through it by " + std::to_string(outage_track_.steps()) + " scans";
        }
        const double dt_s = ns_to_s(t_ns - before.t_ns);
        // An outage does not change the biases the last good window estimated (unless they
        // were reset above): their prior keeps the un-inflated σs.
        if (!biases_reset) priors.bias_inflation = 1.0;
        good = before;
        good.p_w_b += before.v_w * dt_s;
        good.t_ns = t_ns;
        bool stepped = false;  // placed by one more step of the track
        if (scan && lidar_) {
          const double sweep_s = sweep_duration(*scan);
          const std::vector<ImuSample> sweep_imu = imu_between(t_ns, t_ns + s_to_ns(sweep_s));
          bool searched = false;  // by the track's step, which need not be repeated
          if (tracked && outage_track_.can_step_to(t_ns)) {
            placed = outage_track_.step(*lidar_, *scan, sweep_s, sweep_imu,
                                        cfg_.divergence.max_speed_mps);
            stepped = placed.has_value();
            searched = outage_track_.last_step_searched();
            if (!stepped) {
              health_.last_event +=
                  "; the track lost the first scan after it: " + outage_track_.lost_reason();
            }
          }
          if (!placed && !searched) {
            placed = place_after_outage(*lidar_, *scan, sweep_s, sweep_imu, good, before,
                                        cfg_.divergence.max_speed_mps);
          }
          if (placed && placed->runner_up_ratio >= kAmbiguousInlierRatio) {
            health_.last_event +=
                "; not placed by the first scan after it: ambiguous (a distinct "
                "pose had " +
                message_number(std::round(100.0 * placed->runner_up_ratio)) +
                " % of the best one's inliers)";
            placed.reset();
          }
          if (placed) count_placement(*placed);
        }
        if (placed) {
          // The map places the body (its LiDAR factor replaces the pose prior). After a search
          // the velocity is the mean since `before`; the end velocity may lie anywhere from
          // rest to twice the mean, and a constant acceleration would end |mean − v_before|
          // beyond it: σ as large as the larger of the two. After a step it is the track's
          // mean over its last 0.5 s, within a·0.25 s of the end velocity: the inflated σ. The
          // next scans then fix it.
          const Eigen::Vector3d b_a = good.b_a, b_g = good.b_g;
          good = placed->state;
          good.b_a = b_a;
          good.b_g = b_g;
          const double baseline_s = outage_track_.newest_velocity_baseline_s();
          const bool half_second_mean = stepped && baseline_s >= 0.4 && baseline_s <= 0.6;
          priors.velocity_sigma_mps =
              half_second_mean ? p.reinit_inflation * p.velocity_sigma_mps
                               : std::max({p.reinit_inflation * p.velocity_sigma_mps,
                                           good.v_w.norm(), (good.v_w - before.v_w).norm()});
          priors.pose = false;
        } else {
          // Constant velocity, with σs as large as the velocity and the distance it covers.
          priors.velocity_sigma_mps =
              std::max(p.reinit_inflation * p.velocity_sigma_mps, good.v_w.norm());
          priors.position_sigma_m =
              std::max(p.reinit_inflation * p.position_sigma_m, good.v_w.norm() * dt_s);
        }
      } else if (!carried) {
        good.v_w.setZero();
      }
      good.t_ns = t_ns;
    }
    // Aiding messages up to the restart state predate it, as at the initialization: left in
    // the buffers, the next state took them, and after an IMU outage those were the flow
    // readings of the outage's first second, 4 s old: LIO + flow restarted 91 times on b/209.
    skip_aiding_until(good.t_ns);
    WindowState& w = window_.push(good);
    restart_state_ns_ = w.t_ns;
    add_state_priors(w, good, p.reinit_inflation, priors);
    if (placed) add_lidar_factor(w, placed->reg);
    aiding_.add_first_state_factors(window_, w);
    newest_covariance_ = window_.newest_covariance();
    last_good_ = good;
    outage_track_.clear();
    return placed.has_value();
  }

  void update_keyframe_poses() {
    last_good_ = window_.newest().nav_state();
    if (cfg_.pose_graph.enabled) {
      last_good_window_.clear();
      for (std::size_t i = 0; i < window_.size(); ++i) {
        const WindowState& s = window_.state(i);
        last_good_window_.push_back({s.t_ns, s.nav_state().T_w_b(), true});
      }
    }
    for (std::size_t i = 0; i < window_.size(); ++i) {
      const WindowState& s = window_.state(i);
      if (!s.keyframe) continue;
      for (auto it = keyframes_.rbegin(); it != keyframes_.rend(); ++it) {
        if (it->t_ns == s.t_ns) {
          it->T_w_b = s.nav_state().T_w_b();
          break;
        }
        if (it->t_ns < s.t_ns) break;
      }
    }
  }

  EstimatorConfig cfg_;
  DatasetCalib calib_;
  AidingFusion aiding_;
  SE3 T_b_l_;
  TimeNs lidar_offset_ns_ = 0;
  PropagationParams propagation_;
  SlidingWindow window_;
  std::optional<LidarFrontend> lidar_;
  std::optional<VisualFusion> visual_;
  std::deque<CameraFrame> cam_;
  std::deque<ImuSample> imu_;
  std::optional<ImuSample> imu_held_;  // the sample after a gap, until the next one follows it
  std::deque<LidarScan> scans_;
  std::deque<MagSample> mag_;
  std::deque<FlowSample> flow_;
  std::deque<RangeSample> range_;
  std::map<std::string, TimeNs> last_aiding_ns_;  // newest stamp taken per aiding stream
  TimeNs last_scan_ns_ = std::numeric_limits<TimeNs>::min();
  std::optional<LidarScan> scan_held_;  // far ahead of the IMU, until the next scan follows it
  OutageTrack outage_track_;            // the body through an IMU outage, from its scans
  TimeNs last_state_ns_ = std::numeric_limits<TimeNs>::min();  // state clock without LiDAR
  bool initialized_ = false;
  NavState last_good_;
  Matrix15d newest_covariance_ = Matrix15d::Identity();
  std::vector<KeyframeRecord> keyframes_;
  std::vector<PoseGraphNode> graph_nodes_;       // states that left the window (pose_graph.enabled)
  std::vector<std::uint8_t> last_camera_image_;  // the last accepted frame (repeat test)
  std::optional<TimeNs> last_camera_ns_;         // and its stamp as given
  bool graph_chain_broken_ = false;              // a reinitialization since the last node
  std::vector<PoseGraphNode> last_good_window_;  // the window after its last good solve
  std::optional<TimeNs> restart_state_ns_;       // the last reinitialization's own state
  Health health_;
};

namespace {
EstimatorConfig validated(EstimatorConfig config) {
  config.validate();
  return config;
}
}  // namespace

Estimator::Estimator(EstimatorConfig config, DatasetCalib calib)
    : impl_(std::make_unique<Impl>(validated(std::move(config)), std::move(calib))) {}
Estimator::~Estimator() = default;
MessageStatus Estimator::add_imu(const ImuSample& sample) { return impl_->add_imu(sample); }
MessageStatus Estimator::add_lidar_scan(const LidarScan& scan) {
  return impl_->add_lidar_scan(scan);
}
MessageStatus Estimator::add_magnetometer(const MagSample& sample) {
  return impl_->add_magnetometer(sample);
}
MessageStatus Estimator::add_optical_flow(const FlowSample& sample) {
  return impl_->add_optical_flow(sample);
}
MessageStatus Estimator::add_range(const RangeSample& sample) { return impl_->add_range(sample); }
MessageStatus Estimator::add_polarization_image(const CameraFrame& frame) {
  return impl_->add_polarization_image(frame);
}
void Estimator::flush() { impl_->flush(); }
bool Estimator::initialized() const { return impl_->initialized(); }
std::optional<StateEstimate> Estimator::latest_state() const { return impl_->latest_state(); }
std::vector<KeyframePose> Estimator::keyframes() const { return impl_->keyframes(); }
SmoothedTrajectory Estimator::smoothed_trajectory() const { return impl_->smoothed_trajectory(); }
std::vector<Eigen::Vector3f> Estimator::map_points() const { return impl_->map_points(); }
const Health& Estimator::health() const { return impl_->health(); }
void Estimator::set_update_callback(std::function<void(const StateUpdate&)> callback) {
  impl_->update_callback_ = std::move(callback);
}
void Estimator::set_imu_state_callback(std::function<void(const StateEstimate&)> callback) {
  impl_->imu_state_callback_ = std::move(callback);
}

}  // namespace lpvimo
