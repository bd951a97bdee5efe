#include "lpvimo/aiding/robust_loss.hpp"

#include <ceres/loss_function.h>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "positive_key.hpp"

namespace lpvimo {

RobustLossConfig RobustLossConfig::load(const ConfigReader& s) {
  RobustLossConfig c;
  s.get("kind", c.kind);
  if (c.kind != "huber" && c.kind != "cauchy" && c.kind != "none") {
    throw ConfigError(s.where("kind") + ": 'huber', 'cauchy' or 'none' expected, got '" + c.kind +
                      "'");
  }
  read_positive(s, "scale_sigma", c.scale_sigma);
  return c;
}

std::shared_ptr<ceres::LossFunction> make_robust_loss(const RobustLossConfig& c) {
  if (c.kind == "huber") return std::make_shared<ceres::HuberLoss>(c.scale_sigma);
  if (c.kind == "cauchy") return std::make_shared<ceres::CauchyLoss>(c.scale_sigma);
  if (c.kind == "none") return nullptr;
  throw ConfigError("robust loss: unknown kind '" + c.kind + "'");
}

}  // namespace lpvimo
