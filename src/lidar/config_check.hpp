// Internal: runs a config struct's validate() and prefixes its message with the YAML location.
#pragma once

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo::detail {

template <typename Config>
void validate_loaded(const ConfigReader& reader, const Config& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(reader.where("") + ": " + e.what());
  }
}

}  // namespace lpvimo::detail
