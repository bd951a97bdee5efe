#include "lpvimo/vision/feature_tracker_config.hpp"

#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {
namespace {

void require_range(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("feature tracker: " + what);
}

}  // namespace

void FeatureTrackerConfig::validate() const {
  require_range(max_features > 0, "max_features must be > 0");
  require_range(min_distance_px >= 0.0, "min_distance_px must be >= 0");
  require_range(quality_level > 0.0 && quality_level <= 1.0, "quality_level must be in (0, 1]");
  require_range(aop_min_dop >= 0.0 && aop_min_dop <= 1.0, "aop_min_dop must be in [0, 1]");
  require_range(aop_dop_gain >= 0.0, "aop_dop_gain must be >= 0");
  require_range(klt_window_px >= 3 && klt_window_px % 2 == 1, "klt_window_px must be odd >= 3");
  require_range(klt_pyramid_levels >= 0, "klt_pyramid_levels must be >= 0");
  require_range(klt_max_iterations > 0 && klt_epsilon > 0.0, "KLT criteria must be positive");
  require_range(klt_backward_max_px >= 0.0, "klt_backward_max_px must be >= 0");
  require_range(border_px >= 0, "border_px must be >= 0");
  require_range(ransac_threshold_px > 0.0, "ransac_threshold_px must be > 0");
  require_range(ransac_confidence > 0.0 && ransac_confidence < 1.0,
                "ransac_confidence must be in (0, 1)");
  require_range(ransac_focal_px > 0.0, "ransac_focal_px must be > 0");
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
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(r.where("") + ": " + e.what());
  }
  return c;
}

}  // namespace lpvimo
