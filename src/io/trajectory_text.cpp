// Exact decimal ↔ integer-nanosecond conversions and the format names of trajectory_io.hpp.
#include <cctype>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/trajectory_io.hpp"

namespace lpvimo {

std::optional<std::int64_t> parse_scaled_decimal(std::string_view text, int scale_pow10) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    negative = text[i] == '-';
    ++i;
  }
  // Mantissa digits without the point; `fraction_digits` of them follow the point.
  std::string digits;
  int fraction_digits = 0;
  bool seen_point = false;
  bool seen_digit = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isdigit(static_cast<unsigned char>(c))) {
      seen_digit = true;
      if (seen_point) ++fraction_digits;
      if (!digits.empty() || c != '0') digits.push_back(c);  // leading zeros carry nothing
    } else if (c == '.' && !seen_point) {
      seen_point = true;
    } else {
      break;
    }
  }
  if (!seen_digit) return std::nullopt;
  long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    bool exponent_negative = false;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
      exponent_negative = text[i] == '-';
      ++i;
    }
    bool seen_exponent_digit = false;
    for (; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
      seen_exponent_digit = true;
      if (exponent < 100000) exponent = exponent * 10 + (text[i] - '0');
    }
    if (!seen_exponent_digit) return std::nullopt;
    if (exponent_negative) exponent = -exponent;
  }
  if (i != text.size()) return std::nullopt;
  if (digits.empty()) return std::int64_t{0};  // all zeros

  // value = digits · 10^shift
  const long shift = exponent - fraction_digits + scale_pow10;
  bool round_up = false;
  if (shift >= 0) {
    if (static_cast<long>(digits.size()) + shift > 19) return std::nullopt;
    digits.append(static_cast<std::size_t>(shift), '0');
  } else {
    const std::size_t drop = static_cast<std::size_t>(-shift);
    if (drop > digits.size()) {
      digits.clear();  // |value| < 0.1: rounds to zero
    } else {
      const std::size_t keep = digits.size() - drop;
      round_up = digits[keep] >= '5';
      digits.resize(keep);
    }
  }
  if (digits.size() > 19) return std::nullopt;
  constexpr std::uint64_t kMax =
      static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  std::uint64_t magnitude = 0;
  for (const char c : digits) {
    const auto d = static_cast<std::uint64_t>(c - '0');
    if (magnitude > (kMax - d) / 10) return std::nullopt;  // would pass 2^63 − 1
    magnitude = magnitude * 10 + d;
  }
  if (round_up) {
    if (magnitude == kMax) return std::nullopt;
    ++magnitude;
  }
  const auto value = static_cast<std::int64_t>(magnitude);
  return negative ? -value : value;
}

std::string format_ns_as_seconds(TimeNs t_ns) {
  // Work on the magnitude in unsigned arithmetic so that INT64_MIN does not overflow.
  const bool negative = t_ns < 0;
  const std::uint64_t magnitude =
      negative ? ~static_cast<std::uint64_t>(t_ns) + 1 : static_cast<std::uint64_t>(t_ns);
  std::string fraction = std::to_string(magnitude % 1'000'000'000ULL);
  fraction.insert(0, 9 - fraction.size(), '0');
  return (negative ? "-" : "") + std::to_string(magnitude / 1'000'000'000ULL) + "." + fraction;
}

TrajectoryFormat parse_trajectory_format(std::string_view name) {
  if (name == "auto") return TrajectoryFormat::kAuto;
  if (name == "tum") return TrajectoryFormat::kTum;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "asl" || name == "euroc") return TrajectoryFormat::kAsl;
  throw ConfigError("unknown trajectory format '" + std::string(name) +
                    "' (expected auto, tum, kitti or asl)");
}

std::string to_string(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kAuto:
      return "auto";
    case TrajectoryFormat::kTum:
      return "tum";
    case TrajectoryFormat::kKitti:
      return "kitti";
    case TrajectoryFormat::kAsl:
      return "asl";
  }
  return "unknown";
}

}  // namespace lpvimo
