// The robust loss an aiding factor is added with (docs/factors.md §8): residuals are already
// whitened (divided by σ), so the scale is in units of σ.
#pragma once

#include <memory>
#include <string>

namespace ceres {
class LossFunction;
}

namespace lpvimo {

class ConfigReader;

struct RobustLossConfig {
  std::string kind = "huber";  ///< "huber", "cauchy" or "none"
  double scale_sigma = 1.5;    ///< where the loss turns robust, in σ of the whitened residual
  /// Reads `kind` / `scale_sigma`; throws ConfigError for an unknown kind or scale ≤ 0.
  static RobustLossConfig load(const ConfigReader& section);
};

/// A new loss (null for "none"), shared like the smoother's Factor::loss
/// (backend/factor.hpp); add it to a ceres::Problem that does not take loss ownership.
std::shared_ptr<ceres::LossFunction> make_robust_loss(const RobustLossConfig& config);

}  // namespace lpvimo
