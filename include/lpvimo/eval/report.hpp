// The outcome of evaluating one or more estimates against a reference: a text table for the
// console and a JSON document (stats.json) with every statistic at full double precision.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lpvimo/eval/align.hpp"
#include "lpvimo/eval/associate.hpp"
#include "lpvimo/eval/metrics.hpp"

namespace lpvimo {

/// Results of one estimate.
struct EstimateReport {
  std::string name;           ///< label (legend, table)
  std::string path;           ///< file it came from
  std::size_t matched = 0;    ///< associated pose pairs
  std::size_t ref_total = 0;  ///< poses in the reference
  std::size_t est_total = 0;  ///< poses in the estimate
  Alignment alignment;
  ApeResult ape;
  RpeResult rpe;
};

/// Settings and results of one evaluation run.
struct EvalReport {
  std::string ref_path;
  AlignMode align = AlignMode::kSe3;
  AssociationOptions association;
  RpeOptions rpe;
  std::vector<EstimateReport> estimates;
};

/// Shortest decimal text that reads back to the same double (as Python's repr).
std::string format_double(double value);

/// JSON object with the settings and, per estimate, the alignment and the ErrorStats of APE and
/// RPE (translation [m], rotation [rad]); keys follow evo's stats.json (rmse, mean, median, std,
/// min, max, sse) plus "count".
std::string to_json(const EvalReport& report);

/// Console table, one row per estimate and statistic. precision 0 = shortest round-trip text,
/// otherwise that many significant digits.
std::string format_table(const EvalReport& report, int precision = 0);

}  // namespace lpvimo
