// lpvimo_track: runs the feature front end over a dataset's polarization camera twice — gray
// only (the LVI-SAM baseline) and polarized (gray + DoP + AoP) — and prints, per mode, the median
// number of features tracked from the previous frame, the median feature count and the median
// track length over the whole sequence; then, for the polarized mode, where its features come
// from (detections and tracked features per frame by channel, median final track length) and,
// for both modes, why tracks end (KLT lost, image border, epipolar outlier, spacing).
//
//   lpvimo_track --dataset DIR [--quality 0.9] [--max-features 150] [--min-distance 20]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/dataset_reader.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"
#include "lpvimo/vision/feature_tracker.hpp"
#include "lpvimo/vision/feature_tracker_config.hpp"
#include "lpvimo/vision/pinhole_radtan_camera.hpp"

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
  double klt_lost = 0, border = 0, ransac = 0, spacing = 0;  // losses summed over the sequence
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lpvimo_track: gray-only vs polarized feature tracking over a dataset"};
  std::string dataset;
  lpvimo::FeatureTrackerConfig base;
  base.quality_level = 0.9;  // the paper's "Harsh" corner quality
  app.add_option("--dataset", dataset, "dataset folder with a polarization cam0")->required();
  app.add_option("--quality", base.quality_level, "Shi-Tomasi quality level");
  app.add_option("--max-features", base.max_features, "features per frame at most");
  app.add_option("--min-distance", base.min_distance_px, "minimum feature distance [px]");
  CLI11_PARSE(app, argc, argv);

  try {
    const lpvimo::DatasetReader reader(dataset);
    const auto& cam = reader.calib().cam;
    if (!cam || !cam->polarization_mosaic) {
      throw lpvimo::InputError(dataset + ": cam0 is not a polarization mosaic camera");
    }
    // The polarized images have one pixel per 2×2 superpixel: half the mosaic's intrinsics.
    lpvimo::PinholeRadtanCamera camera;
    camera.width = cam->width / 2;
    camera.height = cam->height / 2;
    camera.fx = cam->intrinsics[0] / 2.0;
    camera.fy = cam->intrinsics[1] / 2.0;
    camera.cx = (cam->intrinsics[2] + 0.5) / 2.0 - 0.5;
    camera.cy = (cam->intrinsics[3] + 0.5) / 2.0 - 0.5;
    if (cam->distortion.size() == 4) {
      camera.k1 = cam->distortion[0];
      camera.k2 = cam->distortion[1];
      camera.p1 = cam->distortion[2];
      camera.p2 = cam->distortion[3];
    }
    lpvimo::PolarizationConfig pol;
    for (int i = 0; i < 4; ++i) {
      pol.pattern.angles_deg[i] = static_cast<int>(cam->polarizer_pattern_deg[i]);
    }

    lpvimo::FeatureTrackerConfig gray_cfg = base;
    gray_cfg.use_dop = gray_cfg.use_aop = false;
    lpvimo::FeatureTrackerConfig pol_cfg = base;
    pol_cfg.use_dop = pol_cfg.use_aop = true;
    lpvimo::FeatureTracker gray_tracker(camera, gray_cfg), pol_tracker(camera, pol_cfg);
    ModeStats gray, polarized;
    const auto record = [](ModeStats& m, const lpvimo::FeatureFrame& f, bool first) {
      if (!first) m.tracked.push_back(f.tracked_from_previous);
      m.features.push_back(static_cast<double>(f.features.size()));
      std::map<std::uint64_t, std::pair<int, int>> live;
      for (const auto& t : f.features) {
        m.track_length.push_back(t.track_length);
        const int c = static_cast<int>(t.channel);
        if (t.track_length > 1) ++m.tracked_by_channel[static_cast<std::size_t>(c)];
        live[t.id] = {c, t.track_length};
      }
      for (const auto& [id, cl] : m.live) {
        if (!live.count(id))
          m.final_length[static_cast<std::size_t>(cl.first)].push_back(cl.second);
      }
      m.live.swap(live);
      m.klt_lost += f.klt_lost;
      m.border += f.border_rejected;
      m.ransac += f.ransac_rejected;
      m.spacing += f.spacing_rejected;
      for (int c = 0; c < lpvimo::kFeatureChannelCount; ++c) {
        m.detected[static_cast<std::size_t>(c)] += f.new_per_channel[static_cast<std::size_t>(c)];
      }
    };
    const std::size_t n = reader.camera_stamps().size();
    lpvimo::PolarizedImages img;
    for (std::size_t i = 0; i < n; ++i) {
      const lpvimo::CameraFrame frame = reader.camera(i);
      lpvimo::convert_mosaic(frame.image, pol, img);
      record(gray, gray_tracker.track(frame.t_ns, {&img.gray, nullptr, nullptr}), i == 0);
      record(polarized, pol_tracker.track(frame.t_ns, {&img.gray, &img.dop, &img.aop}), i == 0);
      if (i % 200 == 0) std::fprintf(stderr, "\rframe %zu / %zu", i + 1, n);
    }
    std::fprintf(stderr, "\n");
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
      std::printf("%s losses per frame: KLT %.2f, border %.2f, RANSAC %.2f, spacing %.2f\n", name,
                  m->klt_lost / n, m->border / n, m->ransac / n, m->spacing / n);
    }
    const double g = median(gray.tracked);
    std::printf("ratio polarized / gray (median tracked): %.2f\n",
                g > 0 ? median(polarized.tracked) / g : 0.0);
  } catch (const lpvimo::Error& e) {
    std::fprintf(stderr, "lpvimo_track: %s\n", e.what());
    return 1;
  }
  return 0;
}
