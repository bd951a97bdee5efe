#include "lpvimo/polarization/mosaic_pattern.hpp"

#include <algorithm>
#include <sstream>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/polarization/polarization_config.hpp"

namespace lpvimo {

void MosaicPattern::validate() const {
  std::array<int, 4> sorted = angles_deg;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != std::array<int, 4>{0, 45, 90, 135}) {
    throw ConfigError("mosaic pattern '" + to_string() +
                      "': the four angles must be a permutation of 0,45,90,135");
  }
}

int MosaicPattern::position_of(int angle_deg) const {
  for (int i = 0; i < 4; ++i) {
    if (angles_deg[i] == angle_deg) return i;
  }
  throw ConfigError("mosaic pattern '" + to_string() + "' has no " + std::to_string(angle_deg) +
                    "° polarizer");
}

MosaicPattern MosaicPattern::parse(const std::string& text) {
  MosaicPattern p;
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n == 4) throw ConfigError("mosaic pattern '" + text + "': more than four angles");
    std::size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    const bool trailing_ok = item.find_first_not_of(" \t", used) == std::string::npos;
    if (used == 0 || !trailing_ok) {
      throw ConfigError("mosaic pattern '" + text + "': '" + item + "' is not an integer angle");
    }
    p.angles_deg[n++] = value;
  }
  if (n != 4)
    throw ConfigError("mosaic pattern '" + text + "': expected four angles like 90,45,135,0");
  p.validate();
  return p;
}

std::string MosaicPattern::to_string() const {
  return std::to_string(angles_deg[0]) + "," + std::to_string(angles_deg[1]) + "," +
         std::to_string(angles_deg[2]) + "," + std::to_string(angles_deg[3]);
}

void PolarizationConfig::validate() const {
  pattern.validate();
  if (bit_depth < 8 || bit_depth > 16) {
    throw ConfigError("polarization bit_depth " + std::to_string(bit_depth) + " not in [8, 16]");
  }
  if (!(dark_s0 >= 0.0 && dark_s0 <= 2.0)) {
    throw ConfigError("polarization dark_s0 " + message_number(dark_s0) + " not in [0, 2]");
  }
  if (!(saturation_level > 0.0 && saturation_level <= 1.0)) {
    throw ConfigError("polarization saturation_level " + message_number(saturation_level) +
                      " not in (0, 1]");
  }
}

PolarizationConfig PolarizationConfig::load(const ConfigReader& reader) {
  PolarizationConfig cfg;
  std::string pattern = cfg.pattern.to_string();
  reader.get("pattern", pattern);
  try {
    cfg.pattern = MosaicPattern::parse(pattern);
  } catch (const ConfigError& e) {
    throw ConfigError(reader.where("pattern") + ": " + e.what());
  }
  reader.get("bit_depth", cfg.bit_depth);
  reader.get("msb_aligned", cfg.msb_aligned);
  reader.get("dark_s0", cfg.dark_s0);
  reader.get("saturation_level", cfg.saturation_level);
  try {
    cfg.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(reader.where("") + ": " + e.what());
  }
  return cfg;
}

}  // namespace lpvimo
