#include "outage_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <utility>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/csv_table.hpp"

namespace lpvimo::outages {

OutagePlan draw_outage_plan(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  OutagePlan plan;
  plan.duration_s = std::round(uniform(20.0, 40.0) * 10.0) / 10.0;
  const int imu_outages = uniform(0.0, 1.0) < 0.5 ? 1 : 2;
  for (int i = 0; i < imu_outages; ++i) {
    const double start_s = uniform(4.0, plan.duration_s - 4.0);
    plan.imu.push_back({start_s, uniform(0.2, 5.0)});
  }
  if (uniform(0.0, 1.0) < 0.5) {
    const bool overlaps_imu = uniform(0.0, 1.0) < 0.5;
    const double length_s = uniform(0.2, 5.0);
    const TimeWindow& imu = plan.imu.front();
    const double start_s = overlaps_imu
                               ? std::max(0.5, uniform(imu.start_s - length_s, imu.end_s()))
                               : uniform(4.0, plan.duration_s - 4.0);
    plan.lidar.push_back({start_s, length_s});
  }
  return plan;
}

std::vector<TimeWindow> merged(std::vector<TimeWindow> windows, double min_gap_s) {
  std::sort(windows.begin(), windows.end(),
            [](const TimeWindow& a, const TimeWindow& b) { return a.start_s < b.start_s; });
  std::vector<TimeWindow> out;
  for (const TimeWindow& w : windows) {
    if (!out.empty() && w.start_s <= out.back().end_s() + min_gap_s) {
      out.back().length_s = std::max(out.back().end_s(), w.end_s()) - out.back().start_s;
    } else {
      out.push_back(w);
    }
  }
  return out;
}

OutagePlan clipped(OutagePlan plan) {
  for (std::vector<TimeWindow>* windows : {&plan.imu, &plan.lidar}) {
    std::vector<TimeWindow> kept;
    for (const TimeWindow& w : *windows) {
      const double end_s = std::min(w.end_s(), plan.duration_s);
      if (w.start_s < end_s) kept.push_back({w.start_s, end_s - w.start_s});
    }
    *windows = std::move(kept);
  }
  return plan;
}

std::vector<TimeWindow> parse_windows(const std::string& text, const std::string& option) {
  std::vector<TimeWindow> windows;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(';', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    const std::size_t comma = item.find(',');
    const auto start_s = parse_finite_decimal(item.substr(0, comma));
    const auto length_s =
        comma == std::string::npos ? std::nullopt : parse_finite_decimal(item.substr(comma + 1));
    if (!start_s || !length_s || *start_s < 0.0 || *length_s <= 0.0) {
      throw InputError(option + ": '" + item +
                       "' is not START,LENGTH in seconds (start ≥ 0, length > 0)");
    }
    windows.push_back({*start_s, *length_s});
    begin = end + 1;
  }
  return windows;
}

std::string format_windows(const std::vector<TimeWindow>& windows) {
  std::string out;
  for (const TimeWindow& w : windows) {
    char item[64];
    std::snprintf(item, sizeof item, "%s%.3f,%.3f", out.empty() ? "" : ";", w.start_s, w.length_s);
    out += item;
  }
  return out;
}

}  // namespace lpvimo::outages
