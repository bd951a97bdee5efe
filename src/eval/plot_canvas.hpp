// Private drawing helper of the eval plots: one panel with axes, ticks, labels, curves, legend.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace lpvimo::plot {

/// Ticks at 1·10^k, 2·10^k or 5·10^k steps covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target);

/// Colour of the i-th series (BGR), after matplotlib's "tab10".
cv::Scalar series_color(std::size_t i);

/// One line of a legend.
struct LegendEntry {
  enum Style { kLine, kDashed, kMarker };
  std::string label;
  cv::Scalar color;
  Style style = kLine;
};

/// An axes box inside `area` of a white image; data coordinates map linearly onto it.
class Panel {
 public:
  Panel(cv::Mat& image, const cv::Rect& area);

  /// Data range; with equal_scale one metre is as many pixels along x as along y (the smaller
  /// range is widened around its centre).
  void set_range(double x_lo, double x_hi, double y_lo, double y_hi, bool equal_scale);

  /// Frame, grid, tick values and axis labels (the y label is written vertically).
  void draw_axes(const std::string& x_label, const std::string& y_label, bool show_x_ticks = true);

  /// A curve in data coordinates (anti-aliased, sub-pixel precision).
  void draw_curve(const std::vector<double>& x, const std::vector<double>& y,
                  const cv::Scalar& color, int thickness);

  /// The same curve dashed (dashes measured in pixels along the curve).
  void draw_dashed_curve(const std::vector<double>& x, const std::vector<double>& y,
                         const cv::Scalar& color, int thickness);

  /// A filled circle marker in data coordinates.
  void draw_marker(double x, double y, const cv::Scalar& color, int radius_px);

  /// Legend box in the corner of the axes box that covers the fewest drawn curve points.
  void draw_legend(const std::vector<LegendEntry>& entries);

  const cv::Rect& box() const { return box_; }

 private:
  cv::Point2d to_pixel(double x, double y) const;

  cv::Mat& image_;
  cv::Rect box_;  // the axes box itself (area minus label margins)
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
  std::vector<cv::Point2d> drawn_;  // pixel positions of every curve vertex, for the legend
};

/// A one-row legend centred horizontally on the image at height `center_y` (outside any axes).
void draw_legend_row(cv::Mat& image, const std::vector<LegendEntry>& entries, int center_y);

/// Text centred horizontally on `center_x` with its baseline at `baseline_y`.
void draw_text_centered(cv::Mat& image, const std::string& text, int center_x, int baseline_y,
                        double scale, int thickness);

}  // namespace lpvimo::plot
