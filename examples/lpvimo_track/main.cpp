// lpvimo_track: runs the feature front end over a dataset's polarization camera twice — gray
// only (the LVI-SAM baseline) and polarized (gray + DoP + AoP) — and prints, per mode, the median
// number of features tracked from the previous frame, the median feature count and the median
// track length over the whole sequence; then, for the polarized mode, where its features come
// from (detections and tracked features per frame by channel, median final track length) and,
// for both modes, why tracks end (KLT lost, image border, epipolar outlier, spacing). With the
// dataset's ground truth (the simulator writes it) it also prints, per channel, how far the
// tracked features lie from their true epipolar lines (lpvimo/vision/epipolar_distance.hpp);
// --no-ransac runs both modes without the epipolar test, so that the figure covers every KLT
// track, and --true-motion gives both trackers the true camera motion, so that their outlier
// test is the true epipolar lines instead of RANSAC (a perfect IMU-aided test: what better
// outlier rejection could reach; a frame outside the ground truth's span falls back to RANSAC);
// --true-rotation gives them the true rotation only, for the 2-point test of a gyro-aided
// tracker.
// --overlay DIR writes every N-th polarized frame (rgb.png of the conversion) with its features
// marked by channel: gray white, DoP red, AoP cos yellow, AoP sin cyan.
//
//   lpvimo_track --dataset DIR [--quality 0.9] [--max-features 150] [--min-distance 20]
//                [--aop-dop-gain G] [--no-ransac | --true-motion | --true-rotation]
//                [--overlay DIR [--overlay-every 50]]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/dataset_reader.hpp"
#include "lpvimo/io/image_io.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"
#include "lpvimo/vision/epipolar_distance.hpp"
#include "lpvimo/vision/feature_tracker.hpp"
#include "lpvimo/vision/feature_tracker_config.hpp"
#include "lpvimo/vision/pinhole_radtan_camera.hpp"
#include "lpvimo/vision/triangulation.hpp"
#include "rotation_from_tracks.hpp"
#include "true_body_pose.hpp"

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct ModeStats {
  std::vector<double> tracked, features, track_length;
  // Per channel (gray, DoP, AoP cos, AoP sin): new detections and features tracked from the
  // previous frame, summed over the sequence; lengths of the tracks at their last frame.
  std::array<double, lpvimo::kFeatureChannelCount> detected{}, tracked_by_channel{};
  std::array<std::vector<double>, lpvimo::kFeatureChannelCount> final_length;
  std::map<std::uint64_t, std::pair<int, int>> live;  // id → (channel, length) in the last frame
  double klt_lost = 0, klt_backward = 0, border = 0, ransac = 0,
         spacing = 0;  // losses summed over the sequence
  // Distance of each tracked feature from its true epipolar line [px], by channel.
  std::array<std::vector<double>, lpvimo::kFeatureChannelCount> epipolar_px;
  // With the truth: every live track's true camera poses and points, and by channel the
  // triangulation status of each finished track of at least kLandmarkViews frames.
  std::map<std::uint64_t, std::vector<lpvimo::BearingView>> views;
  std::array<std::map<lpvimo::TriangulationStatus, int>, lpvimo::kFeatureChannelCount> landmarks;
  // With the truth: the rotation error the tracks imply (rotation_from_tracks.hpp) per body
  // axis, against the true rotation of the frame step: Σδθ, Σθ², Σδ, Σdt, frames.
  // Groups: every track, then the tracks of one channel (gray, DoP, AoP cos and sin).
  struct RotationFit {
    Eigen::Array3d delta_theta = Eigen::Array3d::Zero(), theta_sq = Eigen::Array3d::Zero(),
                   delta_sum = Eigen::Array3d::Zero();
    double dt_s = 0.0;
    int frames = 0;
  };
  std::array<RotationFit, 4> rotation;
};

// The rotation fit's group of a track's channel: 1 gray, 2 DoP, 3 AoP (cos and sin); 0 = all.
std::size_t rotation_group(lpvimo::FeatureChannel c) {
  switch (c) {
    case lpvimo::FeatureChannel::kGray:
      return 1;
    case lpvimo::FeatureChannel::kDop:
      return 2;
    default:
      return 3;
  }
}

// Frames whose true baseline is shorter than this leave the rotation fit to the noise.
constexpr double kRotationFitMinBaselineM = 0.03;

// A track becomes a landmark candidate after this many frames (a window of a few keyframes).
constexpr std::size_t kLandmarkViews = 3;

void finish_track(ModeStats& m, std::uint64_t id, int channel) {
  const auto it = m.views.find(id);
  if (it == m.views.end()) return;
  if (it->second.size() >= kLandmarkViews) {
    ++m.landmarks[static_cast<std::size_t>(channel)][lpvimo::triangulate(it->second).status];
  }
  m.views.erase(it);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// Marks each feature of `f` on a copy of the polarized RGB image by a 7×7 box in its channel's
/// colour.
lpvimo::ImageU8 overlay(const lpvimo::ImageU8& rgb, const lpvimo::FeatureFrame& f) {
  static constexpr std::uint8_t kColour[lpvimo::kFeatureChannelCount][3] = {
      {255, 255, 255}, {255, 0, 0}, {255, 255, 0}, {0, 255, 255}};
  lpvimo::ImageU8 out = rgb;
  for (const auto& t : f.features) {
    const int u = static_cast<int>(std::lround(t.uv_px.x()));
    const int v = static_cast<int>(std::lround(t.uv_px.y()));
    for (int d = -3; d <= 3; ++d) {
      for (const auto& [x, y] :
           {std::pair{u + d, v - 3}, {u + d, v + 3}, {u - 3, v + d}, {u + 3, v + d}}) {
        if (x < 0 || y < 0 || x >= out.width || y >= out.height) continue;
        for (int c = 0; c < 3; ++c) out.at(x, y, c) = kColour[static_cast<int>(t.channel)][c];
      }
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lpvimo_track: gray-only vs polarized feature tracking over a dataset"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string dataset;
  lpvimo::FeatureTrackerConfig base;
  base.quality_level = 0.9;  // the paper's "Harsh" corner quality
  app.add_option("--dataset", dataset, "dataset folder with a polarization cam0")->required();
  app.add_option("--quality", base.quality_level, "Shi-Tomasi quality level");
  app.add_option("--max-features", base.max_features, "features per frame at most");
  app.add_option("--min-distance", base.min_distance_px, "minimum feature distance [px]");
  app.add_option("--ransac-threshold", base.ransac_threshold_px, "epipolar threshold [px]");
  app.add_option("--ransac-focal", base.ransac_focal_px, "virtual focal of the threshold [px]");
  app.add_option("--klt-window", base.klt_window_px, "KLT window side [px]");
  app.add_option("--klt-levels", base.klt_pyramid_levels, "KLT pyramid levels above the base");
  app.add_option("--klt-backward", base.klt_backward_max_px,
                 "forward-backward KLT check [px]; 0 = none");
  bool no_equalize = false;
  app.add_flag("--no-equalize", no_equalize, "no CLAHE on the gray image");
  app.add_option("--aop-dop-gain", base.aop_dop_gain,
                 "weight the AoP images by min(1, G·DoP); 0 = unweighted");
  bool no_ransac = false;
  std::string overlay_dir;
  int overlay_every = 50;
  bool true_motion = false;
  auto* no_ransac_flag =
      app.add_flag("--no-ransac", no_ransac, "both modes without the epipolar test");
  bool true_rotation = false;
  auto* true_motion_flag =
      app.add_flag("--true-motion", true_motion,
                   "outliers by the true motion's epipolar lines instead of RANSAC (needs the "
                   "truth)")
          ->excludes(no_ransac_flag);
  app.add_flag("--true-rotation", true_rotation,
               "outliers by the 2-point test with the true rotation alone (a perfect gyro)")
      ->excludes(no_ransac_flag)
      ->excludes(true_motion_flag);
  app.add_option("--overlay", overlay_dir, "write marked polarized frames into this folder");
  app.add_option("--overlay-every", overlay_every, "every N-th frame for --overlay")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (no_ransac) base.ransac = false;
  if (no_equalize) base.equalize_gray = false;

  try {
    const lpvimo::DatasetReader reader(dataset);
    const auto& cam = reader.calib().cam;
    if (!cam || !cam->polarization_mosaic) {
      throw lpvimo::InputError(dataset + ": cam0 is not a polarization mosaic camera");
    }
    if ((true_motion || true_rotation) && reader.ground_truth().empty()) {
      throw lpvimo::InputError(dataset +
                               ": --true-motion / --true-rotation need the dataset's "
                               "ground truth");
    }
    // The polarized images have one pixel per 2×2 superpixel: half the mosaic's intrinsics.
    const lpvimo::PinholeRadtanCamera camera =
        lpvimo::PinholeRadtanCamera::of_front_end_images(*cam);
    lpvimo::PolarizationConfig pol;
    for (int i = 0; i < 4; ++i) {
      pol.pattern.angles_deg[i] = static_cast<int>(cam->polarizer_pattern_deg[i]);
    }

    if (!overlay_dir.empty()) std::filesystem::create_directories(overlay_dir);
    lpvimo::FeatureTrackerConfig gray_cfg = base;
    gray_cfg.use_dop = gray_cfg.use_aop = false;
    lpvimo::FeatureTrackerConfig pol_cfg = base;
    pol_cfg.use_dop = pol_cfg.use_aop = true;
    lpvimo::FeatureTracker gray_tracker(camera, gray_cfg), pol_tracker(camera, pol_cfg);
    ModeStats gray, polarized;
    // True camera poses at the frame stamps, when the dataset has ground truth.
    const lpvimo::SE3 T_b_c = cam->base.T_b_s;
    const auto true_camera_pose = [&](lpvimo::TimeNs t_sensor_ns) -> std::optional<lpvimo::SE3> {
      const auto T_w_b = lpvimo_track::true_body_pose(
          reader.ground_truth(), t_sensor_ns + lpvimo::s_to_ns(cam->base.time_offset_s));
      if (!T_w_b) return std::nullopt;
      return *T_w_b * T_b_c;
    };
    std::optional<lpvimo::SE3> T_w_c_previous, T_w_c_current;
    std::optional<lpvimo::SE3> T_c1_c2;  // true motion from the previous frame to this one
    double dt_s = 0.0;
    const auto record = [&](ModeStats& m, const lpvimo::FeatureFrame& f, bool first) {
      if (!first) m.tracked.push_back(f.tracked_from_previous);
      for (const auto& t : f.features) {
        if (!T_c1_c2 || t.track_length < 2) continue;
        const Eigen::Vector2d x1 = t.xy_norm - t.velocity_norm_s * dt_s;
        if (const auto d = lpvimo::epipolar_distance(*T_c1_c2, x1, t.xy_norm)) {
          m.epipolar_px[static_cast<std::size_t>(t.channel)].push_back(*d * camera.fx);
        }
      }
      if (T_c1_c2 && T_c1_c2->translation().norm() >= kRotationFitMinBaselineM) {
        // The frame step's true rotation in body axes.
        const Eigen::Matrix3d R_b_c = T_b_c.rotation();
        const Eigen::AngleAxisd aa(R_b_c * T_c1_c2->rotation() * R_b_c.transpose());
        const Eigen::Vector3d theta_b = aa.angle() * aa.axis();
        for (std::size_t group = 0; group < m.rotation.size(); ++group) {
          std::vector<Eigen::Vector2d> x1, x2;
          for (const auto& t : f.features) {
            if (t.track_length < 2 || (group > 0 && rotation_group(t.channel) != group)) continue;
            x1.push_back(t.xy_norm - t.velocity_norm_s * dt_s);
            x2.push_back(t.xy_norm);
          }
          const auto d_c =
              lpvimo_track::rotation_error_from_tracks(*T_c1_c2, x1, x2, 2.0 / camera.fx);
          if (!d_c) continue;
          const Eigen::Vector3d d_b = R_b_c * *d_c;
          ModeStats::RotationFit& r = m.rotation[group];
          r.delta_theta += d_b.array() * theta_b.array();
          r.theta_sq += theta_b.array().square();
          r.delta_sum += d_b.array();
          r.dt_s += dt_s;
          ++r.frames;
        }
      }
      m.features.push_back(static_cast<double>(f.features.size()));
      std::map<std::uint64_t, std::pair<int, int>> live;
      for (const auto& t : f.features) {
        m.track_length.push_back(t.track_length);
        const int c = static_cast<int>(t.channel);
        if (t.track_length > 1) ++m.tracked_by_channel[static_cast<std::size_t>(c)];
        live[t.id] = {c, t.track_length};
        if (T_w_c_current) m.views[t.id].push_back({*T_w_c_current, t.xy_norm});
      }
      for (const auto& [id, cl] : m.live) {
        if (live.count(id)) continue;
        m.final_length[static_cast<std::size_t>(cl.first)].push_back(cl.second);
        finish_track(m, id, cl.first);
      }
      m.live.swap(live);
      m.klt_lost += f.klt_lost;
      m.klt_backward += f.klt_backward_rejected;
      m.border += f.border_rejected;
      m.ransac += f.ransac_rejected;
      m.spacing += f.spacing_rejected;
      for (int c = 0; c < lpvimo::kFeatureChannelCount; ++c) {
        m.detected[static_cast<std::size_t>(c)] += f.new_per_channel[static_cast<std::size_t>(c)];
      }
    };
    const std::size_t n = reader.camera_stamps().size();
    if (n == 0) throw lpvimo::InputError(dataset + ": cam0 lists no frames");
    lpvimo::PolarizedImages img;
    for (std::size_t i = 0; i < n; ++i) {
      const lpvimo::CameraFrame frame = reader.camera(i);
      lpvimo::convert_mosaic(frame.image, pol, img);
      T_w_c_current = true_camera_pose(frame.t_ns);
      T_c1_c2.reset();
      if (T_w_c_current && T_w_c_previous) T_c1_c2 = T_w_c_previous->inverse() * *T_w_c_current;
      T_w_c_previous = T_w_c_current;
      if (i > 0) dt_s = lpvimo::ns_to_s(frame.t_ns - reader.camera_stamps()[i - 1]);
      std::optional<lpvimo::CameraMotionPrior> given;
      if (T_c1_c2 && (true_motion || true_rotation)) given = {*T_c1_c2, true_motion};
      record(gray, gray_tracker.track(frame.t_ns, {&img.gray, nullptr, nullptr}, given), i == 0);
      const lpvimo::FeatureFrame pf =
          pol_tracker.track(frame.t_ns, {&img.gray, &img.dop, &img.aop}, given);
      record(polarized, pf, i == 0);
      if (!overlay_dir.empty() && i % static_cast<std::size_t>(overlay_every) == 0) {
        char name[32];
        std::snprintf(name, sizeof name, "/%06zu.png", i);
        lpvimo::write_png(overlay_dir + name, overlay(img.rgb, pf));
      }
      if (i % 200 == 0) std::fprintf(stderr, "\rframe %zu / %zu", i + 1, n);
    }
    std::fprintf(stderr, "\n");
    for (ModeStats* m : {&gray, &polarized}) {
      for (const auto& [id, cl] : m->live) finish_track(*m, id, cl.first);
    }
    std::printf("%zu frames, quality %.2f, max %d features, min distance %.0f px\n", n,
                base.quality_level, base.max_features, base.min_distance_px);
    std::printf("%-10s %22s %16s %20s\n", "mode", "tracked from previous", "features/frame",
                "track length");
    for (const auto& [name, m] : {std::pair{"gray", &gray}, {"polarized", &polarized}}) {
      std::printf("%-10s %22.0f %16.0f %20.0f\n", name, median(m->tracked), median(m->features),
                  median(m->track_length));
    }
    // Where the polarized mode's features come from and how long they live.
    const char* channel_names[] = {"gray", "DoP", "AoP cos", "AoP sin"};
    std::printf("polarized by channel: detected/frame, tracked/frame, median final track length\n");
    for (std::size_t c = 0; c < lpvimo::kFeatureChannelCount; ++c) {
      std::printf("  %-8s %8.2f %8.2f %8.0f\n", channel_names[c],
                  polarized.detected[c] / static_cast<double>(n),
                  polarized.tracked_by_channel[c] / static_cast<double>(n),
                  median(polarized.final_length[c]));
    }
    for (const auto& [name, m] : {std::pair{"gray", &gray}, {"polarized", &polarized}}) {
      std::printf(
          "%s losses per frame: KLT %.2f, KLT backward %.2f, border %.2f, %s %.2f, "
          "spacing %.2f\n",
          name, m->klt_lost / n, m->klt_backward / n, m->border / n,
          true_motion     ? "true epipolar"
          : true_rotation ? "true-rotation 2-point"
                          : "RANSAC",
          m->ransac / n, m->spacing / n);
    }
    if (!reader.ground_truth().empty()) {
      std::printf("distance from the true epipolar line [px], median / 90th percentile / count%s\n",
                  no_ransac ? " (no epipolar test)" : "");
      for (const auto& [name, m] : {std::pair{"gray", &gray}, {"polarized", &polarized}}) {
        for (std::size_t c = 0; c < lpvimo::kFeatureChannelCount; ++c) {
          if (m->epipolar_px[c].empty()) continue;
          std::printf("  %-10s %-8s %8.2f %8.2f %8zu\n", name, channel_names[c],
                      median(m->epipolar_px[c]), percentile(m->epipolar_px[c], 0.9),
                      m->epipolar_px[c].size());
        }
      }
    }
    if (!reader.ground_truth().empty()) {
      // What a VIO could use: tracks of >= kLandmarkViews frames triangulated with the true
      // camera poses (lpvimo/vision/triangulation.hpp, default limits).
      std::printf(
          "landmarks from tracks of >= %zu frames, true poses: ok / low parallax / large "
          "error / behind or too close / too far / degenerate\n",
          kLandmarkViews);
      for (const auto& [name, m] : {std::pair{"gray", &gray}, {"polarized", &polarized}}) {
        int total_ok = 0;
        for (std::size_t c = 0; c < lpvimo::kFeatureChannelCount; ++c) {
          std::map<lpvimo::TriangulationStatus, int> st = m->landmarks[c];
          if (st.empty()) continue;
          using S = lpvimo::TriangulationStatus;
          total_ok += st[S::kOk];
          std::printf("  %-10s %-8s %6d %6d %6d %6d %6d %6d\n", name, channel_names[c], st[S::kOk],
                      st[S::kLowParallax], st[S::kLargeError], st[S::kBehindCamera], st[S::kTooFar],
                      st[S::kDegenerate]);
        }
        std::printf("  %-10s landmarks %d (%.2f per frame)\n", name, total_ok,
                    total_ok / static_cast<double>(n));
      }
    }
    if (!reader.ground_truth().empty()) {
      std::printf(
          "rotation error the tracks imply with the true translation (frames with >= %.2f m "
          "baseline), body x / y / z: per true rotation [-], mean rate [rad/s]\n",
          kRotationFitMinBaselineM);
      static const char* const group_names[4] = {"all", "gray", "DoP", "AoP"};
      for (const auto& [name, m] : {std::pair{"gray", &gray}, {"polarized", &polarized}}) {
        for (std::size_t group = 0; group < 4; ++group) {
          const ModeStats::RotationFit& r = m->rotation[group];
          if (r.frames == 0) continue;
          // An axis the path hardly turned about (a cart's roll) has no slope to give.
          const Eigen::Array3d k =
              (r.theta_sq >= 1e-4).select(r.delta_theta / r.theta_sq.max(1e-300), NAN);
          const Eigen::Array3d rate = r.delta_sum / r.dt_s;
          std::string slopes;
          for (int a = 0; a < 3; ++a) {
            char cell[16] = "     n/a";  // an axis without a slope
            if (!std::isnan(k[a])) std::snprintf(cell, sizeof cell, " %+7.4f", k[a]);
            slopes += cell;
          }
          std::printf("  %-10s %-4s %6d frames %s   %+.5f %+.5f %+.5f\n", name, group_names[group],
                      r.frames, slopes.c_str(), rate.x(), rate.y(), rate.z());
        }
      }
    }
    const double g = median(gray.tracked);
    std::printf("ratio polarized / gray (median tracked): %.2f\n",
                g > 0 ? median(polarized.tracked) / g : 0.0);
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::fprintf(stderr, "lpvimo_track: %s\n", e.what());
    return 1;
  }
  return 0;
}
