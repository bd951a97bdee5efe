#include "lpvimo/vision/feature_tracker_config.hpp"

#include <functional>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {

// Throws ConfigError naming the key through `where`. The upper bounds are far beyond any
// camera's use; above them the detection's grid or the KLT's pyramid overflow or exhaust memory.
void check(const FeatureTrackerConfig& c,
           const std::function<std::string(const std::string&)>& where) {
  const auto require = [&where](bool ok, const char* key, const char* rule) {
    if (!ok) throw ConfigError(where(key) + " must be " + rule);
  };
  require(c.max_features > 0 && c.max_features <= 100000, "max_features", "in [1, 10^5]");
  require(c.min_distance_px >= 0.0 && c.min_distance_px <= 1e4, "min_distance_px",
          "in [0, 10^4] px");
  require(c.quality_level > 0.0 && c.quality_level <= 1.0, "quality_level", "in (0, 1]");
  require(c.aop_min_dop >= 0.0 && c.aop_min_dop <= 1.0, "aop_min_dop", "in [0, 1]");
  require(c.aop_dop_gain >= 0.0 && c.aop_dop_gain <= 1e6, "aop_dop_gain", "in [0, 10^6]");
  require(c.klt_window_px >= 3 && c.klt_window_px <= 255 && c.klt_window_px % 2 == 1,
          "klt_window_px", "odd, in [3, 255] px");
  require(c.klt_pyramid_levels >= 0 && c.klt_pyramid_levels <= 10, "klt_pyramid_levels",
          "in [0, 10]");
  require(c.klt_max_iterations > 0 && c.klt_max_iterations <= 10000, "klt_max_iterations",
          "in [1, 10^4]");
  require(c.klt_epsilon > 0.0 && c.klt_epsilon <= 1e3, "klt_epsilon", "in (0, 10^3] px");
  require(c.klt_backward_max_px >= 0.0 && c.klt_backward_max_px <= 1e4, "klt_backward_max_px",
          "in [0, 10^4] px");
  require(c.border_px >= 0 && c.border_px <= 10000, "border_px", "in [0, 10^4] px");
  require(c.ransac_threshold_px > 0.0 && c.ransac_threshold_px <= 1e4, "ransac_threshold_px",
          "in (0, 10^4] px");
  require(c.ransac_confidence > 0.0 && c.ransac_confidence < 1.0, "ransac_confidence", "in (0, 1)");
  require(c.ransac_focal_px > 0.0 && c.ransac_focal_px <= 1e6, "ransac_focal_px",
          "in (0, 10^6] px");
}

}  // namespace

void FeatureTrackerConfig::validate() const {
  check(*this, [](const std::string& key) { return "feature tracker: " + key; });
}

FeatureTrackerConfig FeatureTrackerConfig::load(const ConfigReader& r) {
  FeatureTrackerConfig c;
  r.get("max_features", c.max_features);
  r.get("min_distance_px", c.min_distance_px);
  r.get("quality_level", c.quality_level);
  r.get("use_dop", c.use_dop);
  r.get("use_aop", c.use_aop);
  r.get("aop_min_dop", c.aop_min_dop);
  r.get("aop_dop_gain", c.aop_dop_gain);
  r.get("equalize_gray", c.equalize_gray);
  r.get("klt_window_px", c.klt_window_px);
  r.get("klt_with_gray", c.klt_with_gray);
  r.get("klt_pyramid_levels", c.klt_pyramid_levels);
  r.get("klt_max_iterations", c.klt_max_iterations);
  r.get("klt_epsilon", c.klt_epsilon);
  r.get("klt_backward_max_px", c.klt_backward_max_px);
  r.get("border_px", c.border_px);
  r.get("ransac", c.ransac);
  r.get("ransac_threshold_px", c.ransac_threshold_px);
  r.get("ransac_confidence", c.ransac_confidence);
  r.get("ransac_focal_px", c.ransac_focal_px);
  check(c, [&r](const std::string& key) { return r.where(key); });
  return c;
}

}  // namespace lpvimo
