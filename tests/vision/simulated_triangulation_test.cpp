// The visual chain end to end on the simulator: polarization mosaics → gray image → tracked
// corners → triangulation with the true camera poses, checked against the depth the scene
// itself gives along each anchor ray, and every landmark's reprojection factors evaluated at the
// truth. A wrong optical-frame convention, a misplaced principal point or a camera mounted
// elsewhere than the calibration says, anywhere between simulator, calibration file and front
// end, shows up here.
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <vector>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/core/time.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "lpvimo/vision/feature_tracker.hpp"
#include "lpvimo/vision/pinhole_radtan_camera.hpp"
#include "lpvimo/vision/reprojection_factor.hpp"
#include "lpvimo/vision/triangulation.hpp"
#include "true_body_pose.hpp"

namespace lpvimo {
namespace {

struct Recorder : DatasetConsumer {
  std::vector<CameraFrame> frames;
  std::vector<GroundTruthSample> gt;
  void on_camera(const CameraFrame& f) override { frames.push_back(f); }
  void on_ground_truth(const GroundTruthSample& s) override { gt.push_back(s); }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// One tracked corner: the true body pose and the normalized point at each of its frames.
struct Track {
  TimeNs anchor_t_imu_ns = 0;
  std::vector<SE3> T_w_b;
  std::vector<Eigen::Vector2d> xy;
};

struct ChainStats {
  int candidates = 0, triangulated = 0;
  std::vector<double> depth_error_rel;       ///< |triangulated − scene| / scene, anchor depth
  std::vector<double> depth_error_rel_wide;  ///< the same where the parallax is ≥ 0.05 rad
  std::vector<double> residual_px;           ///< reprojection factors at the truth, per view
};

// Triangulates every track of ≥ 5 frames with the camera extrinsic `T_b_c` and compares the
// anchor depth with the scene's along the anchor ray.
ChainStats evaluate(const std::vector<Track>& tracks, const SE3& T_b_c, const World& world,
                    const PinholeRadtanCamera& camera) {
  const Eigen::Matrix2d W = reprojection_sqrt_information(camera.fx, camera.fy, 1.0);
  ChainStats s;
  for (const Track& track : tracks) {
    if (track.xy.size() < 5) continue;
    ++s.candidates;
    std::vector<BearingView> views;
    for (std::size_t k = 0; k < track.xy.size(); ++k) {
      views.push_back({track.T_w_b[k] * T_b_c, track.xy[k]});
    }
    const Triangulation t = triangulate(views);
    if (!t.ok()) continue;
    ++s.triangulated;
    const BearingView& a = views.front();
    const Eigen::Vector3d ray_c(a.xy.x(), a.xy.y(), 1.0);
    RayHit hit;
    if (!world.cast(a.T_w_c.translation(), (a.T_w_c.rotation() * ray_c).normalized(), 200.0,
                    ns_to_s(track.anchor_t_imu_ns), hit)) {
      continue;  // a corner against the sky
    }
    const double true_depth_m = hit.t / ray_c.norm();
    const double rel = std::abs(t.anchor_depth_m - true_depth_m) / true_depth_m;
    s.depth_error_rel.push_back(rel);
    if (t.parallax_rad >= 0.05) s.depth_error_rel_wide.push_back(rel);
    // The factor on the true body poses and the triangulated inverse depth.
    const auto block = [](const SE3& T) {
      const Eigen::Quaterniond& q = T.quaternion();
      return std::vector<double>{T.translation().x(),
                                 T.translation().y(),
                                 T.translation().z(),
                                 q.x(),
                                 q.y(),
                                 q.z(),
                                 q.w()};
    };
    const std::vector<double> xi = block(track.T_w_b.front());
    const double rho = 1.0 / t.anchor_depth_m;
    for (std::size_t k = 1; k < views.size(); ++k) {
      const std::vector<double> xj = block(track.T_w_b[k]);
      const auto cost = make_reprojection_factor({a.xy, views[k].xy}, T_b_c, W);
      const double* args[3] = {xi.data(), xj.data(), &rho};
      Eigen::Vector2d r;
      if (cost->Evaluate(args, r.data(), nullptr)) s.residual_px.push_back(r.norm());
    }
  }
  return s;
}

TEST(SimulatedTriangulation, TrackedCornersTriangulateOntoTheSceneWithTheTruePoses) {
  SimulationConfig cfg = SimulationConfig::defaults();
  cfg.seed = 1;
  cfg.duration_s = 7.0;  // the cart stands still for 3.3 s, then drives off
  cfg.imu = cfg.lidar = cfg.mag = cfg.flow = false;
  const SceneSimulator sim(make_scene('a'), cfg);
  Recorder rec;
  sim.run(rec);
  const DatasetCalib calib = sim.calib();
  ASSERT_TRUE(calib.cam.has_value());
  const PinholeRadtanCamera camera = PinholeRadtanCamera::of_front_end_images(*calib.cam);

  FeatureTrackerConfig tcfg;  // gray-only, LVI-SAM's defaults
  tcfg.use_dop = tcfg.use_aop = false;
  tcfg.quality_level = 0.01;
  FeatureTracker tracker(camera, tcfg);
  PolarizationConfig pol;
  PolarizedImages img;
  std::map<std::uint64_t, Track> by_id;
  for (const CameraFrame& frame : rec.frames) {
    const TimeNs t_imu_ns = frame.t_ns + s_to_ns(calib.cam->base.time_offset_s);
    const auto T_w_b = lpvimo_track::true_body_pose(rec.gt, t_imu_ns);
    ASSERT_TRUE(T_w_b.has_value());
    convert_mosaic(frame.image, pol, img);
    for (const TrackedFeature& f :
         tracker.track(frame.t_ns, {&img.gray, nullptr, nullptr}).features) {
      Track& t = by_id[f.id];
      if (t.xy.empty()) t.anchor_t_imu_ns = t_imu_ns;
      t.T_w_b.push_back(*T_w_b);
      t.xy.push_back(f.xy_norm);
    }
  }
  std::vector<Track> tracks;
  for (auto& [id, t] : by_id) tracks.push_back(std::move(t));

  const SE3 T_b_c = calib.cam->base.T_b_s;
  const ChainStats s = evaluate(tracks, T_b_c, sim.scene().world, camera);
  std::printf(
      "tracks of >= 5 frames %d, triangulated %d; anchor depth error median %.3f, p90 "
      "%.3f (parallax >= 0.05 rad: %zu, median %.3f); reprojection median %.3f px, p90 "
      "%.3f px\n",
      s.candidates, s.triangulated, percentile(s.depth_error_rel, 0.5),
      percentile(s.depth_error_rel, 0.9), s.depth_error_rel_wide.size(),
      percentile(s.depth_error_rel_wide, 0.5), percentile(s.residual_px, 0.5),
      percentile(s.residual_px, 0.9));
  // Seed 1 measured 152 / 49 tracks, median 10 % (6 % where the parallax is ≥ 0.05 rad),
  // 0.10 px: the rest of the depth error is the short baselines of a cart driving forward
  // and KLT's drift along the epipolar lines, which no epipolar test sees.
  EXPECT_GE(s.triangulated, 30);
  EXPECT_GE(s.depth_error_rel_wide.size(), 8u);
  EXPECT_LT(percentile(s.depth_error_rel_wide, 0.5), 0.12);
  EXPECT_LT(percentile(s.depth_error_rel, 0.5), 0.2);
  EXPECT_LT(percentile(s.residual_px, 0.5), 0.3);

  // The check catches a convention error: the same tracks with the image axes taken as x left,
  // y up (the optical frame turned 180° about its z axis).
  const SE3 T_b_c_flipped(T_b_c.quaternion() * quat_exp(Eigen::Vector3d(0, 0, M_PI)),
                          T_b_c.translation());
  const ChainStats flipped = evaluate(tracks, T_b_c_flipped, sim.scene().world, camera);
  std::printf("image axes flipped: triangulated %d, depth error median %.3f\n",
              flipped.triangulated, percentile(flipped.depth_error_rel, 0.5));
  EXPECT_LT(flipped.triangulated, s.triangulated / 5);  // seed 1: 1 of 152
  // (A small extrinsic rotation is not caught this way: 2° of yaw rotates every ray alike and
  // moved the median depth error only from 10.3 to 10.9 %.)
}

}  // namespace
}  // namespace lpvimo
