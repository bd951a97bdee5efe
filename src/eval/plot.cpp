// Top-view and APE-against-time plots (see plot.hpp).
#include "lpvimo/eval/plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lpvimo/core/error.hpp"
#include "plot_canvas.hpp"

namespace lpvimo {
namespace {

const cv::Scalar kReferenceColor(30, 30, 30);
constexpr int kTitleHeight = 44;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  /// Widened by `fraction` of its width on both sides.
  Range padded(double fraction) const {
    const double pad = (hi > lo ? hi - lo : 1.0) * fraction;
    return {lo - pad, hi + pad};
  }
};

cv::Mat blank(const PlotSize& size) {
  if (size.width_px < 400 || size.height_px < 300) {
    throw InputError("plot size " + std::to_string(size.width_px) + "x" +
                     std::to_string(size.height_px) + " px is too small (at least 400x300)");
  }
  return cv::Mat(size.height_px, size.width_px, CV_8UC3, cv::Scalar::all(255));
}

void save(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 9});
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw InputError(path + ": cannot write PNG");
}

void draw_title(cv::Mat& image, const std::string& title) {
  if (!title.empty()) plot::draw_text_centered(image, title, image.cols / 2, 30, 0.8, 2);
}

std::array<int, 2> plane_axes(PlotPlane plane, const PoseTrajectory& ref) {
  switch (plane) {
    case PlotPlane::kXY:
      return {0, 1};
    case PlotPlane::kXZ:
      return {0, 2};
    case PlotPlane::kYZ:
      return {1, 2};
    case PlotPlane::kAuto:
      break;
  }
  std::array<double, 3> extent{};
  for (int k = 0; k < 3; ++k) {
    Range r;
    for (std::size_t i = 0; i < ref.size(); ++i) r.add(ref.position(i)(k));
    extent[static_cast<std::size_t>(k)] = ref.empty() ? 0.0 : r.hi - r.lo;
  }
  const int smallest =
      static_cast<int>(std::min_element(extent.begin(), extent.end()) - extent.begin());
  if (smallest == 0) return {1, 2};
  if (smallest == 1) return {0, 2};
  return {0, 1};
}

}  // namespace

PlotPlane parse_plot_plane(std::string_view name) {
  if (name == "auto") return PlotPlane::kAuto;
  if (name == "xy") return PlotPlane::kXY;
  if (name == "xz") return PlotPlane::kXZ;
  if (name == "yz") return PlotPlane::kYZ;
  throw ConfigError("unknown plot plane '" + std::string(name) + "' (expected auto, xy, xz, yz)");
}

void write_top_view_png(const std::string& png_path, const PoseTrajectory& ref,
                        const std::vector<PoseTrajectory>& estimates, PlotPlane plane,
                        const std::string& title, const PlotSize& size) {
  cv::Mat image = blank(size);
  draw_title(image, title);
  const auto [a, b] = plane_axes(plane, ref);
  std::vector<const PoseTrajectory*> all{&ref};
  for (const PoseTrajectory& e : estimates) all.push_back(&e);
  Range ra, rb;
  std::vector<std::vector<double>> xs, ys;
  for (const PoseTrajectory* t : all) {
    xs.emplace_back();
    ys.emplace_back();
    for (std::size_t i = 0; i < t->size(); ++i) {
      xs.back().push_back(t->position(i)(a));
      ys.back().push_back(t->position(i)(b));
      ra.add(xs.back().back());
      rb.add(ys.back().back());
    }
  }
  plot::Panel panel(image, {0, kTitleHeight, image.cols, image.rows - kTitleHeight});
  const Range pa = ra.padded(0.04), pb = rb.padded(0.04);
  panel.set_range(pa.lo, pa.hi, pb.lo, pb.hi, /*equal_scale=*/true);
  const char* names = "xyz";
  panel.draw_axes(std::string(1, names[a]) + " [m]", std::string(1, names[b]) + " [m]");
  // Estimates first, the reference dashed on top so that it stays visible where they overlap.
  std::vector<plot::LegendEntry> legend{
      {ref.name.empty() ? "reference" : ref.name, kReferenceColor, plot::LegendEntry::kDashed}};
  for (std::size_t k = 1; k < all.size(); ++k) {
    panel.draw_curve(xs[k], ys[k], plot::series_color(k - 1), 2);
    legend.push_back({all[k]->name, plot::series_color(k - 1)});
  }
  panel.draw_dashed_curve(xs[0], ys[0], kReferenceColor, 2);
  if (!ref.empty()) {
    panel.draw_marker(xs[0].front(), ys[0].front(), cv::Scalar(0, 0, 0), 6);
    legend.push_back({"start", cv::Scalar(0, 0, 0), plot::LegendEntry::kMarker});
  }
  panel.draw_legend(legend);
  save(png_path, image);
}

void write_ape_png(const std::string& png_path, const std::vector<ApeCurve>& curves,
                   const std::string& time_label, const std::string& title, const PlotSize& size) {
  cv::Mat image = blank(size);
  draw_title(image, title);
  const char* labels[4] = {"x error [m]", "y error [m]", "z error [m]", "3-D error [m]"};
  Range rt;
  for (const ApeCurve& c : curves) {
    for (const double t : c.time) rt.add(t);
  }
  constexpr int kLegendRow = 30;  // the legend sits under the title, clear of every curve
  const int top = kTitleHeight + kLegendRow;
  const int panel_h = (image.rows - top - 24) / 4;
  for (int k = 0; k < 4; ++k) {
    // Only the bottom panel carries the time label; every panel keeps its tick values.
    const bool bottom = k == 3;
    const int h = bottom ? image.rows - top - 3 * panel_h : panel_h;
    plot::Panel panel(image, {0, top + k * panel_h, image.cols, h + (bottom ? 0 : 30)});
    std::vector<std::vector<double>> ys;
    Range ry;
    for (const ApeCurve& c : curves) {
      ys.emplace_back();
      for (const Eigen::Vector3d& e : c.error_xyz_m) {
        ys.back().push_back(k < 3 ? e(k) : e.norm());
        ry.add(ys.back().back());
      }
    }
    if (k == 3) ry.lo = 0.0;  // a distance: show it from zero
    const Range py = ry.padded(0.06);
    panel.set_range(rt.lo, rt.hi, k == 3 ? 0.0 : py.lo, py.hi, false);
    panel.draw_axes(bottom ? time_label : "", labels[k]);
    for (std::size_t s = 0; s < curves.size(); ++s) {
      panel.draw_curve(curves[s].time, ys[s], plot::series_color(s), 2);
    }
  }
  std::vector<plot::LegendEntry> legend;
  for (std::size_t s = 0; s < curves.size(); ++s) {
    legend.push_back({curves[s].name, plot::series_color(s)});
  }
  plot::draw_legend_row(image, legend, kTitleHeight + kLegendRow / 2);
  save(png_path, image);
}

}  // namespace lpvimo
