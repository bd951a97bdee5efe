#include "visual_fusion.hpp"

#include <ceres/cost_function.h>
#include <ceres/normal_prior.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <set>

#include "lpvimo/core/error.hpp"
#include "lpvimo/vision/reprojection_factor.hpp"
#include "lpvimo/vision/triangulation.hpp"
#include "lpvimo/vision/velocity_from_tracks.hpp"

namespace lpvimo {

VisualFusion::VisualFusion(const VisualConfig& config, const CameraCalib& calib)
    : cfg_(config),
      mosaic_(calib.polarization_mosaic),
      camera_(PinholeRadtanCamera::of_front_end_images(calib)),
      T_b_c_(calib.base.T_b_s),
      sqrt_info_(reprojection_sqrt_information(camera_.fx, camera_.fy, config.pixel_sigma_px)),
      loss_(make_robust_loss(config.loss)) {
  if (!mosaic_ && (cfg_.tracker.use_dop || cfg_.tracker.use_aop)) {
    throw ConfigError(
        "camera.tracker: use_dop / use_aop need a polarization mosaic camera (cam0 "
        "polarization_mosaic: true); set both false for a gray camera");
  }
  for (int i = 0; i < 4; ++i) {
    polarization_.pattern.angles_deg[i] = static_cast<int>(calib.polarizer_pattern_deg[i]);
  }
  tracker_ = std::make_unique<FeatureTracker>(camera_, cfg_.tracker);
}

// Whether the mean specific force over (t0, t1] matches the last rest's; the first call sets
// the reference (the Estimator starts from a static window). At rest f_b = R_w_bᵀ·g_up + b_a,
// so the reference is kept in the world frame without the bias, R_w_b·(f̄ − b_a), and carried
// into the present body frame by the estimated attitude: a vehicle that comes to rest at
// another tilt (a cart on a slope of 5.7°: 1 m/s² in the body) is compared with what its rest
// there reads, and its tilt error since the last rest (small: the gyro's) is all that remains.
// Two means of n samples of an IMU that vibrates with σ per axis differ by σ·√(2/n) per axis if
// the vibration is white (an upper bound: a periodic vibration averages out faster), so the
// allowed change of the mean is the larger of the configured one and zupt_acc_noise_sigmas
// times that (4: about the 99.9 % point of the norm of a 3-D Gaussian with that σ per axis): a
// drone whose motors run at rest (EuRoC: σ ≈ 1 m/s²) is held, a quiet IMU keeps the
// configured bound.
bool VisualFusion::imu_at_rest(const std::vector<ImuSample>& imu, TimeNs t0_ns, TimeNs t1_ns,
                               const Eigen::Matrix3d& R_w_b, const Eigen::Vector3d& b_a) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const ImuSample& s : imu) {
    if (s.t_ns > t0_ns && s.t_ns <= t1_ns) {
      sum += s.acc_mps2;
      ++n;
    }
  }
  if (n == 0) return false;
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d f_w = R_w_b * (mean - b_a);
  if (!rest_f_w_mps2_) {
    rest_f_w_mps2_ = f_w;
    return true;
  }
  const double max_change_mps2 =
      std::max(cfg_.zupt_max_acc_change_mps2,
               cfg_.zupt_acc_noise_sigmas * rest_acc_std_mps2_ * std::sqrt(2.0 / n));
  if ((mean - (R_w_b.transpose() * *rest_f_w_mps2_ + b_a)).norm() > max_change_mps2) return false;
  rest_f_w_mps2_ = f_w;  // follows the bias' slow walk while at rest
  return true;
}

Eigen::Matrix3d VisualFusion::gyro_rotation(const std::vector<ImuSample>& imu, TimeNs t0_ns,
                                            TimeNs t1_ns,
                                            const PreintegrationParams& imu_params) const {
  if (t1_ns <= t0_ns) return Eigen::Matrix3d::Identity();
  ImuPreintegration pim(imu_params, Eigen::Vector3d::Zero(), *gyro_bias_ref_);
  pim.add_range(imu, t0_ns, t1_ns);
  return pim.deltas().R;
}

bool VisualFusion::track_frame(const CameraFrame& frame,
                               const std::optional<Eigen::Matrix3d>& R_bprev_bcur, Health& health,
                               std::vector<std::uint64_t>& ids, std::vector<Eigen::Vector2d>& xy) {
  FeatureImages images{&frame.image, nullptr, nullptr};
  if (mosaic_) {
    convert_mosaic(frame.image, polarization_, images_);
    images = {&images_.gray, &images_.dop, &images_.aop};
  }
  // The body's rotation since the previous frame, in the camera frame: the 2-point outlier
  // test of docs/vision.md step 3, which needs no 8 tracks.
  std::optional<CameraMotionPrior> prior;
  if (cfg_.gyro_aided_outliers && R_bprev_bcur) {
    const Eigen::Matrix3d R_b_c = T_b_c_.rotation();
    prior = CameraMotionPrior{
        SE3(R_b_c.transpose() * *R_bprev_bcur * R_b_c, Eigen::Vector3d::Zero()), false};
  }
  const FeatureFrame f = tracker_->track(frame.t_ns, images, prior);
  ++health.vision.frames_tracked;
  health.vision.last_features = static_cast<int>(f.features.size());
  health.vision.last_tracked_from_previous = f.tracked_from_previous;
  std::vector<double> moved_px;
  const double dt_s = last_frame_ns_ ? ns_to_s(frame.t_ns - *last_frame_ns_) : 0.0;
  last_frame_ns_ = frame.t_ns;
  for (const TrackedFeature& t : f.features) {
    ids.push_back(t.id);
    xy.push_back(t.xy_norm);
    if (t.track_length > 1) moved_px.push_back(t.velocity_px_s.norm() * dt_s);
  }
  if (static_cast<int>(moved_px.size()) < cfg_.zupt_min_features) return false;
  const std::size_t k = std::min(
      moved_px.size() - 1,
      static_cast<std::size_t>(cfg_.zupt_motion_quantile * static_cast<double>(moved_px.size())));
  std::nth_element(moved_px.begin(), moved_px.begin() + k, moved_px.end());
  return moved_px[k] < cfg_.zupt_max_motion_px;
}

void VisualFusion::add_frames(SlidingWindow& window, const WindowState& prev,
                              const NavState& prev_estimate, const WindowState& state,
                              const NavState& predicted, const std::vector<CameraFrame>& frames,
                              const std::vector<ImuSample>& imu,
                              const PreintegrationParams& imu_params, Health& health) {
  std::set<std::uint64_t> touched;
  const std::uint64_t zupts_before = health.vision.zero_velocity_updates;
  if (!gyro_bias_ref_) gyro_bias_ref_ = prev_estimate.b_g;
  if (!gyro_cursor_ns_) gyro_cursor_ns_ = prev.t_ns;
  bool image_still = false;  // the last frame passed the still-image test
  for (const CameraFrame& frame : frames) {
    // Only after a reinitialization can a frame predate the previous state: there is no
    // propagation to it. Lost to the restart (it was counted nowhere before).
    if (frame.t_ns <= prev.t_ns) {
      ++health.camera.skipped;
      continue;
    }
    const TimeNs since_ns = last_frame_ns_.value_or(prev.t_ns);
    // The body at the frame's stamp, propagated from prev through the IMU.
    ImuPreintegration pim(imu_params, prev_estimate.b_a, prev_estimate.b_g);
    pim.add_range(imu, prev.t_ns, frame.t_ns);
    const SE3 T_w_bf = pim.predict(prev_estimate).T_w_b();
    std::vector<std::uint64_t> ids;
    std::vector<Eigen::Vector2d> xy;
    // The rotation since the previous frame for the outlier test: the window's (each frame's
    // body propagated from its state's estimate) or, with test_rotation_from_gyro, the gyro's.
    std::optional<Eigen::Matrix3d> R_bprev_bcur;
    if (last_T_w_bf_) {
      R_bprev_bcur =
          cfg_.test_rotation_from_gyro
              ? Eigen::Matrix3d(R_b_since_frame_ *
                                gyro_rotation(imu, *gyro_cursor_ns_, frame.t_ns, imu_params))
              : Eigen::Matrix3d(last_T_w_bf_->rotation().transpose() * T_w_bf.rotation());
    }
    last_T_w_bf_ = T_w_bf;
    R_b_since_frame_.setIdentity();
    gyro_cursor_ns_ = frame.t_ns;
    const bool still = track_frame(frame, R_bprev_bcur, health, ids, xy);
    image_still = still;
    ++health.camera.used;

    const std::set<std::uint64_t> alive(ids.begin(), ids.end());
    for (auto& [id, t] : tracks_) t.alive = alive.count(id) > 0;

    const double dt_prev_s = ns_to_s(frame.t_ns - prev.t_ns);
    const double dt_state_s = ns_to_s(state.t_ns - frame.t_ns);
    if (std::min(dt_prev_s, dt_state_s) > cfg_.max_frame_offset_s) {
      ++health.vision.frames_unattached;
      continue;
    }
    const bool to_prev = dt_prev_s < dt_state_s;
    const WindowState* at = to_prev ? &prev : &state;
    const SE3 T_w_bs = to_prev ? prev_estimate.T_w_b() : predicted.T_w_b();
    // Both poses come from the same IMU propagation from prev, so their relative pose is the
    // IMU's short-term motion (error: velocity error × ≤ 60 ms).
    const SE3 T_bs_c = T_w_bs.inverse() * T_w_bf * T_b_c_;
    const double speed_mps = (to_prev ? prev_estimate.v_w : predicted.v_w).norm();
    if (still && cfg_.zero_velocity_update && speed_mps < cfg_.zupt_max_speed_mps &&
        imu_at_rest(imu, since_ns, frame.t_ns, T_w_bf.rotation(), prev_estimate.b_a) &&
        at->t_ns != last_zupt_state_ns_) {
      WindowState& s = const_cast<WindowState&>(*at);
      const Eigen::Matrix3d W = Eigen::Matrix3d::Identity() / cfg_.zupt_sigma_mps;
      window.add_factor({std::make_shared<ceres::NormalPrior>(W, Eigen::Vector3d::Zero()),
                         nullptr,
                         {s.v_w.data()}});
      last_zupt_state_ns_ = at->t_ns;
      ++health.vision.zero_velocity_updates;
    }
    for (std::size_t k = 0; k < ids.size(); ++k) {
      Track& t = tracks_[ids[k]];
      if (t.outlier) continue;
      t.obs.push_back({at, T_bs_c, xy[k], false});
      ++health.vision.observations;
      touched.insert(ids[k]);
    }
  }
  // Rest is the zero-velocity update's to decide (image and IMU together): a still image that
  // the IMU contradicts (a frozen picture while driving) is not checked against.
  const bool held_at_rest = health.vision.zero_velocity_updates > zupts_before;
  if (cfg_.velocity_check.enabled && !frames.empty() && !held_at_rest && !image_still &&
      (!last_velocity_check_ns_ ||
       ns_to_s(state.t_ns - *last_velocity_check_ns_) >= cfg_.velocity_check.interval_s)) {
    last_velocity_check_ns_ = state.t_ns;
    // The landmarks it removed are made again on the corrected poses, finished tracks too.
    const std::vector<std::uint64_t> removed = check_velocity(window, health);
    touched.insert(removed.begin(), removed.end());
  }
  if (cfg_.test_rotation_from_gyro) {
    R_b_since_frame_ =
        R_b_since_frame_ * gyro_rotation(imu, *gyro_cursor_ns_, state.t_ns, imu_params);
  }
  gyro_cursor_ns_ = state.t_ns;
  for (const std::uint64_t id : touched) fuse(window, id, tracks_.at(id), health);
  // A finished track without a landmark has nothing left to give. Only now, after the fusion:
  // a track that ended within this state's frames still brought its last observations.
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = !it->second.alive && !it->second.landmark ? tracks_.erase(it) : std::next(it);
  }
  health.vision.active_landmarks = static_cast<int>(window.num_landmarks());
  update_blind(window, state.t_ns, held_at_rest, health);
}

// The window's tracks, their depths free, give its velocity error (docs/backend.md §"Visual
// landmarks", item 8). Over the window the IMU's attitude is good and its positions are off
// mostly by δv·t: a wrong velocity carried into the window (a blind stretch, a knock, a bias)
// on which the landmarks were then triangulated consistently with it, so that the solve itself
// does not see it. Only the directions the tracks determine are corrected (a drive at constant
// velocity leaves the scale, along the motion, to the IMU); the newest velocity keeps them as a
// prior with the estimate's information, and the landmarks, triangulated on the poses before
// the correction, are made again from their observations.
std::vector<std::uint64_t> VisualFusion::check_velocity(SlidingWindow& window, Health& health) {
  const WindowState& newest = window.newest();
  std::vector<std::vector<TimedView>> tracks;
  for (const auto& [id, t] : tracks_) {
    if (t.outlier || static_cast<int>(t.obs.size()) < cfg_.min_observations) continue;
    std::vector<TimedView> views;
    for (const Observation& o : t.obs) {
      views.push_back(
          {o.state->nav_state().T_w_b() * o.T_b_c, ns_to_s(o.state->t_ns - newest.t_ns), o.xy});
    }
    tracks.push_back(std::move(views));
  }
  ++health.vision.velocity_checks;
  const VisualConfig::VelocityCheck& c = cfg_.velocity_check;
  const VelocityFromTracks r = velocity_from_tracks(tracks, c.solver);
  if (!r.ok) return {};
  // In units of the reprojection σ: sqrt_info_ is diag(f_x, f_y)/σ on the normalized plane.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(r.information * sqrt_info_(0, 0) *
                                                           sqrt_info_(1, 1));
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  Eigen::MatrixXd A(0, 3);
  for (int k = 0; k < 3; ++k) {
    const double lambda = eig.eigenvalues()(k);
    if (!(lambda * c.max_sigma_mps * c.max_sigma_mps >= 1.0)) continue;
    const Eigen::Vector3d e = eig.eigenvectors().col(k);
    dv += e * e.dot(r.dv_w);
    A.conservativeResize(A.rows() + 1, Eigen::NoChange);
    A.row(A.rows() - 1) = std::sqrt(lambda) * e.transpose();
  }
  const double chi2 = (r.cost_at_zero - r.cost) * sqrt_info_(0, 0) * sqrt_info_(1, 1);
  if (A.rows() == 0 || !(dv.norm() >= c.min_correction_mps) ||
      !(dv.norm() <= c.max_correction_mps) || !(chi2 >= c.min_chi2)) {
    return {};
  }
  window.shift_velocity(dv);
  // The landmarks were triangulated on the poses before the correction: the caller makes each
  // again from its observations.
  std::vector<std::uint64_t> removed;
  for (auto& [id, t] : tracks_) {
    if (!t.landmark) continue;
    remove_landmark(window, id, t);
    for (Observation& o : t.obs) o.fused = false;
    removed.push_back(id);
  }
  WindowState& n = window.newest();
  const Eigen::VectorXd v_newest = Eigen::Map<const Eigen::Vector3d>(n.v_w.data());
  window.add_factor({std::make_shared<ceres::NormalPrior>(A, v_newest), nullptr, {n.v_w.data()}});
  ++health.vision.velocity_corrections;
  health.vision.last_velocity_correction_mps = dv.norm();
  return removed;
}

// Without landmarks the window's motion comes from the other sensors; in a VIO that is the IMU
// alone, whose drift then makes every new triangulation fail (the poses it is tried on are
// wrong), so a blind camera rarely recovers by itself: the status says so instead of a silent
// dead reckoning (docs/backend.md §"Visual landmarks", item 7).
void VisualFusion::update_blind(const SlidingWindow& window, TimeNs t_ns, bool held_at_rest,
                                Health& health) {
  const TimeNs prev_state_ns = last_state_ns_.value_or(t_ns);
  last_state_ns_ = t_ns;
  if (!constrained_ns_ || window.num_landmarks() > 0 || held_at_rest) {
    constrained_ns_ = t_ns;
    blind_ = false;
    health.camera.status = SubsystemStatus::kOk;
    return;
  }
  const double unconstrained_s = ns_to_s(t_ns - *constrained_ns_);
  if (unconstrained_s < cfg_.blind_after_s) return;
  if (!blind_) {
    blind_ = true;
    ++health.vision.blind_episodes;
    health.vision.blind_s += unconstrained_s;
  } else {
    health.vision.blind_s += ns_to_s(t_ns - prev_state_ns);
  }
  health.camera.status = SubsystemStatus::kDegraded;
}

Factor VisualFusion::make_factor(SlidingWindow& window, std::uint64_t id, const Observation& anchor,
                                 const Observation& o) const {
  WindowLandmark* l = window.landmark(id);
  WindowState& a = const_cast<WindowState&>(*anchor.state);  // blocks are mutable for Ceres
  WindowState& s = const_cast<WindowState&>(*o.state);
  return {make_reprojection_factor({anchor.xy, o.xy}, anchor.T_b_c, o.T_b_c, sqrt_info_),
          loss_,
          {a.pose.data(), s.pose.data(), l->inverse_depth.data()}};
}

void VisualFusion::fuse(SlidingWindow& window, std::uint64_t id, Track& t, Health& health) {
  if (t.outlier || t.obs.empty()) return;
  if (!t.landmark) {
    if (static_cast<int>(t.obs.size()) < cfg_.min_observations) return;
    if (t.obs.back().state == t.obs.front().state) return;  // no baseline yet
    if (static_cast<int>(window.num_landmarks()) >= cfg_.max_landmarks) {
      ++health.vision.landmark_cap_reached;
      return;
    }
    const Triangulation tri = triangulate(views_of(t), cfg_.triangulation);
    if (!tri.ok()) {
      ++health.vision.triangulation_failed;
      if (tri.status == TriangulationStatus::kLowParallax)
        ++health.vision.triangulation_low_parallax;
      if (tri.status == TriangulationStatus::kLargeError) ++health.vision.triangulation_large_error;
      return;
    }
    window.add_landmark(id, *t.obs.front().state, 1.0 / tri.anchor_depth_m);
    t.landmark = true;
    t.obs.front().fused = true;
    ++health.vision.landmarks_created;
  }
  const Observation& anchor = t.obs.front();
  for (Observation& o : t.obs) {
    if (o.fused) continue;
    o.fused = true;
    // Ceres takes a block once per residual: an observation on the anchor's own state (two
    // frames for one state) has no factor of this form; it is left out.
    if (o.state == anchor.state) continue;
    Factor f = make_factor(window, id, anchor, o);
    // A landmark behind the new view cannot be evaluated there (the factor returns false);
    // added, it would fail the whole window's solve at its first evaluation (a reinit).
    Eigen::Vector2d r;
    if (!f.cost->Evaluate(f.blocks.data(), r.data(), nullptr) || !r.allFinite()) {
      reject(window, id, t, health);
      return;
    }
    window.add_factor(f);
    t.factors.push_back(std::move(f));
    ++health.vision.factors_added;
  }
}

void VisualFusion::after_solve(SlidingWindow& window, Health& health) {
  for (auto& [id, t] : tracks_) {
    if (!t.landmark) continue;
    const WindowLandmark* l = window.landmark(id);
    bool bad = !l || !(l->inverse_depth[0] > 0.0) || !std::isfinite(l->inverse_depth[0]);
    for (std::size_t k = 0; !bad && k < t.factors.size(); ++k) {
      Eigen::Vector2d r;
      const Factor& f = t.factors[k];
      bad = !f.cost->Evaluate(f.blocks.data(), r.data(), nullptr) || !r.allFinite() ||
            r.norm() > cfg_.outlier_sigma;
    }
    if (!bad) continue;
    reject(window, id, t, health);
  }
  health.vision.active_landmarks = static_cast<int>(window.num_landmarks());
}

void VisualFusion::remove_landmark(SlidingWindow& window, std::uint64_t id, Track& t) {
  window.remove_landmark(id);
  t.landmark = false;
  t.factors.clear();
}

void VisualFusion::reject(SlidingWindow& window, std::uint64_t id, Track& t, Health& health) {
  remove_landmark(window, id, t);
  t.outlier = true;
  t.obs.clear();
  ++health.vision.landmarks_outliers;
}

std::vector<BearingView> VisualFusion::views_of(const Track& t) {
  std::vector<BearingView> views;
  for (const Observation& o : t.obs) {
    views.push_back({o.state->nav_state().T_w_b() * o.T_b_c, o.xy});
  }
  return views;
}

double VisualFusion::landmark_parallax_rad(const SlidingWindow& window, std::uint64_t id,
                                           const Track& t) {
  const WindowLandmark* l = window.landmark(id);
  if (!l || t.obs.size() < 2 || !(l->inverse_depth[0] > 0.0)) return 0.0;
  const std::vector<BearingView> views = views_of(t);
  const Eigen::Vector2d& xy = views.front().xy;
  const Eigen::Vector3d p_w =
      views.front().T_w_c * (Eigen::Vector3d(xy.x(), xy.y(), 1.0) / l->inverse_depth[0]);
  return parallax_rad(p_w, views);
}

void VisualFusion::before_marginalize(SlidingWindow& window, const WindowState& oldest,
                                      Health& health) {
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    Track& t = it->second;
    if (t.landmark && !t.obs.empty() && t.obs.front().state == &oldest) {
      // Well-conditioned landmarks go into the prior with their anchor (the window does it);
      // the others are dropped. Later frames of the track may make a new landmark from new
      // observations only (the old ones are in the prior or gone).
      if (landmark_parallax_rad(window, it->first, t) < cfg_.marginalize_min_parallax_rad) {
        window.remove_landmark(it->first);
        ++health.vision.landmarks_dropped;
      } else {
        ++health.vision.landmarks_marginalized;
      }
      t.landmark = false;
      t.obs.clear();
      t.factors.clear();
    } else if (!t.landmark) {
      t.obs.erase(std::remove_if(t.obs.begin(), t.obs.end(),
                                 [&](const Observation& o) { return o.state == &oldest; }),
                  t.obs.end());
    }
    if (!t.alive && !t.landmark) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

void VisualFusion::set_rest_vibration(const Eigen::Vector3d& acc_std_mps2) {
  rest_acc_std_mps2_ = acc_std_mps2.maxCoeff();
}

void VisualFusion::clear() {
  tracks_.clear();
  gyro_bias_ref_.reset();
  R_b_since_frame_.setIdentity();
  gyro_cursor_ns_.reset();
  last_T_w_bf_.reset();
  last_zupt_state_ns_.reset();
  rest_f_w_mps2_.reset();
  constrained_ns_.reset();
  last_state_ns_.reset();
  last_velocity_check_ns_.reset();
  blind_ = false;
}

}  // namespace lpvimo
