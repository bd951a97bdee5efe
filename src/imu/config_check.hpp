// Reading a numeric config value with its range check (internal header).
#pragma once

#include <cmath>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo::imu_detail {

/// cfg.get(key, out) (absent: default kept), then ConfigError naming the key unless `out` is
/// finite and > 0 (≥ 0 with allow_zero).
inline void get_checked(const ConfigReader& cfg, const char* key, double& out,
                        bool allow_zero = false) {
  cfg.get(key, out);
  if (!std::isfinite(out) || out < 0.0 || (!allow_zero && out == 0.0)) {
    throw ConfigError(cfg.where(key) + ": must be finite and " + (allow_zero ? ">= 0" : "> 0") +
                      ", got " + std::to_string(out));
  }
}

}  // namespace lpvimo::imu_detail
