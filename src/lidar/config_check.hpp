// Internal: runs a config struct's validate() and puts the YAML location in front of its message.
// validate() messages start with the offending key ("knn must be >= 3"), so the result reads
// "lidar.yaml: key 'registration.knn' must be >= 3".
#pragma once

#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"

namespace lpvimo::detail {

template <typename Config>
void validate_loaded(const ConfigReader& reader, const Config& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    const std::string key = message.substr(0, message.find_first_of(" ,"));
    throw ConfigError(reader.where(key) + message.substr(key.size()));
  }
}

}  // namespace lpvimo::detail
