// Reading an optional config value that must be positive (shared by the aiding configs).
#pragma once

#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo {

/// `out` keeps its default when `key` is absent; a value ≤ 0 (or NaN) is a ConfigError.
template <typename T>
void read_positive(const ConfigReader& s, const std::string& key, T& out) {
  s.get(key, out);
  if (!(out > 0)) throw ConfigError(s.where(key) + ": must be > 0");
}

/// As read_positive, but 0 is allowed.
template <typename T>
void read_non_negative(const ConfigReader& s, const std::string& key, T& out) {
  s.get(key, out);
  if (!(out >= 0)) throw ConfigError(s.where(key) + ": must be ≥ 0");
}

}  // namespace lpvimo
