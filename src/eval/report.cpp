// Text table and JSON of an evaluation (see report.hpp). The JSON writer is deliberately tiny:
// objects of strings, numbers and number arrays, nothing else is needed.
#include "lpvimo/eval/report.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace lpvimo {
namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04x", c);
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

/// JSON has no NaN/Inf: those become null.
std::string json_number(double v) { return std::isfinite(v) ? format_double(v) : "null"; }

std::string stats_json(const ErrorStats& s, const std::string& indent) {
  std::ostringstream o;
  o << "{\n"
    << indent << "  \"rmse\": " << json_number(s.rmse) << ",\n"
    << indent << "  \"mean\": " << json_number(s.mean) << ",\n"
    << indent << "  \"median\": " << json_number(s.median) << ",\n"
    << indent << "  \"std\": " << json_number(s.stddev) << ",\n"
    << indent << "  \"min\": " << json_number(s.min) << ",\n"
    << indent << "  \"max\": " << json_number(s.max) << ",\n"
    << indent << "  \"sse\": " << json_number(s.sse) << ",\n"
    << indent << "  \"count\": " << s.count << "\n"
    << indent << "}";
  return o.str();
}

std::string alignment_json(const Alignment& a, const std::string& indent) {
  std::ostringstream o;
  o << "{\n" << indent << "  \"R\": [";
  for (int k = 0; k < 9; ++k) o << (k ? ", " : "") << json_number(a.R(k / 3, k % 3));
  o << "],\n" << indent << "  \"t_m\": [";
  for (int k = 0; k < 3; ++k) o << (k ? ", " : "") << json_number(a.t(k));
  o << "],\n" << indent << "  \"scale\": " << json_number(a.scale) << "\n" << indent << "}";
  return o.str();
}

std::string fixed_width(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string number_text(double v, int precision) {
  if (precision <= 0) return format_double(v);
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
  return buffer;
}

}  // namespace

std::string format_double(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

std::string to_json(const EvalReport& report) {
  std::ostringstream o;
  o << "{\n"
    << "  \"reference\": " << json_string(report.ref_path) << ",\n"
    << "  \"align\": " << json_string(to_string(report.align)) << ",\n"
    << "  \"t_max_diff_s\": " << json_number(report.association.max_diff_s) << ",\n"
    << "  \"t_offset_s\": " << json_number(report.association.offset_s) << ",\n"
    << "  \"rpe_delta\": " << json_number(report.rpe.delta) << ",\n"
    << "  \"rpe_unit\": " << json_string(report.rpe.unit == RpeUnit::kFrames ? "f" : "m") << ",\n"
    << "  \"rpe_pairs\": "
    << json_string(report.rpe.pairs_from == RpePairsFrom::kEstimate ? "estimate" : "reference")
    << ",\n"
    << "  \"rpe_all_pairs\": " << (report.rpe.all_pairs ? "true" : "false") << ",\n"
    << "  \"estimates\": [";
  for (std::size_t k = 0; k < report.estimates.size(); ++k) {
    const EstimateReport& e = report.estimates[k];
    const std::string in = "      ";
    o << (k ? "," : "") << "\n    {\n"
      << in << "\"name\": " << json_string(e.name) << ",\n"
      << in << "\"file\": " << json_string(e.path) << ",\n"
      << in << "\"matched_poses\": " << e.matched << ",\n"
      << in << "\"reference_poses\": " << e.ref_total << ",\n"
      << in << "\"estimate_poses\": " << e.est_total << ",\n"
      << in << "\"alignment\": " << alignment_json(e.alignment, in) << ",\n"
      << in << "\"ape_translation_m\": " << stats_json(e.ape.translation, in) << ",\n"
      << in << "\"ape_translation_axis_rmse_m\": ["
      << json_number(e.ape.translation_axis_rmse_m.x()) << ", "
      << json_number(e.ape.translation_axis_rmse_m.y()) << ", "
      << json_number(e.ape.translation_axis_rmse_m.z()) << "],\n"
      << in << "\"ape_rotation_rad\": " << stats_json(e.ape.rotation, in) << ",\n"
      << in << "\"rpe_translation_m\": " << stats_json(e.rpe.translation, in) << ",\n"
      << in << "\"rpe_rotation_rad\": " << stats_json(e.rpe.rotation, in) << "\n    }";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

std::string format_table(const EvalReport& report, int precision) {
  std::ostringstream o;
  const std::size_t w = precision <= 0 ? 24 : static_cast<std::size_t>(precision) + 8;
  const char* delta_unit = report.rpe.unit == RpeUnit::kFrames ? " frames" : " m";
  for (const EstimateReport& e : report.estimates) {
    o << e.name << "  (" << e.matched << " of " << e.est_total << " estimate poses matched to "
      << e.ref_total << " reference poses; align " << to_string(report.align) << "; RPE delta "
      << format_double(report.rpe.delta) << delta_unit << ", pairs from "
      << (report.rpe.pairs_from == RpePairsFrom::kEstimate ? "estimate" : "reference") << ", "
      << e.rpe.pairs.size() << " pairs)\n";
    o << "  " << fixed_width("metric", 24);
    for (const char* h : {"rmse", "mean", "median", "std", "min", "max"}) o << fixed_width(h, w);
    o << "\n";
    const auto row = [&](const char* label, const ErrorStats& s) {
      o << "  " << fixed_width(label, 24);
      for (const double v : {s.rmse, s.mean, s.median, s.stddev, s.min, s.max}) {
        o << fixed_width(number_text(v, precision), w);
      }
      o << "\n";
    };
    row("APE translation [m]", e.ape.translation);
    row("APE rotation [rad]", e.ape.rotation);
    row("RPE translation [m]", e.rpe.translation);
    row("RPE rotation [rad]", e.rpe.rotation);
    const Eigen::Vector3d& axes = e.ape.translation_axis_rmse_m;
    o << "  APE translation RMSE per axis [m]: x " << number_text(axes.x(), precision) << ", y "
      << number_text(axes.y(), precision) << ", z " << number_text(axes.z(), precision) << "\n";
    if (report.align == AlignMode::kSim3)
      o << "  Sim(3) scale " << format_double(e.alignment.scale) << "\n";
    if (report.align != AlignMode::kNone) {
      const AlignmentAngles a = alignment_angles(e.alignment);
      o << "  alignment rotation: tilt " << number_text(a.tilt_rad * 1e3, 4) << " mrad, yaw "
        << number_text(a.yaw_rad * 1e3, 4) << " mrad\n";
    }
  }
  return o.str();
}

}  // namespace lpvimo
