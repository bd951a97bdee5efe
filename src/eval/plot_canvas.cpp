// Panel drawing with OpenCV (see plot_canvas.hpp).
#include "plot_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace lpvimo::plot {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(228, 228, 228);
constexpr double kTickScale = 0.55;
constexpr double kLabelScale = 0.65;
constexpr int kMarginLeft = 100;  // tick values + vertical y label
constexpr int kMarginBottom = 62;
constexpr int kMarginTop = 8;
constexpr int kMarginRight = 24;

/// Tick label with as many decimals as the step needs ("-0" printed as "0").
std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  if (std::abs(value) < 1e-9 * step) value = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

double tick_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  // Shrink the step through the 1-2-5 ladder until at least three ticks fall inside.
  double step = tick_step(lo, hi, target);
  for (int attempt = 0; attempt < 6; ++attempt) {
    ticks.clear();
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
      ticks.push_back(k * step);
    }
    if (ticks.size() >= 3) break;
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    step *= mantissa < 3.0 ? 0.5 : 0.4;  // 1 → 0.5, 2 → 1, 5 → 2
  }
  return ticks;
}

cv::Scalar series_color(std::size_t i) {
  static const cv::Scalar kColors[] = {{180, 119, 31},  {14, 127, 255},  {44, 160, 44},
                                       {40, 39, 214},   {189, 103, 148}, {75, 86, 140},
                                       {194, 119, 227}, {34, 189, 188},  {207, 190, 23}};
  return kColors[i % (sizeof(kColors) / sizeof(kColors[0]))];
}

Panel::Panel(cv::Mat& image, const cv::Rect& area)
    : image_(image),
      box_(area.x + kMarginLeft, area.y + kMarginTop, area.width - kMarginLeft - kMarginRight,
           area.height - kMarginTop - kMarginBottom) {}

void Panel::set_range(double x_lo, double x_hi, double y_lo, double y_hi, bool equal_scale) {
  // Degenerate ranges (a constant series) get a unit-wide window so ticks stay meaningful.
  if (!(x_hi > x_lo)) {
    x_lo -= 0.5;
    x_hi += 0.5;
  }
  if (!(y_hi > y_lo)) {
    y_lo -= 0.5;
    y_hi += 0.5;
  }
  if (equal_scale) {
    const double px_per_unit = std::min(box_.width / (x_hi - x_lo), box_.height / (y_hi - y_lo));
    const double x_mid = 0.5 * (x_lo + x_hi);
    const double y_mid = 0.5 * (y_lo + y_hi);
    const double half_w = 0.5 * box_.width / px_per_unit;
    const double half_h = 0.5 * box_.height / px_per_unit;
    x_lo = x_mid - half_w;
    x_hi = x_mid + half_w;
    y_lo = y_mid - half_h;
    y_hi = y_mid + half_h;
  }
  x_lo_ = x_lo;
  x_hi_ = x_hi;
  y_lo_ = y_lo;
  y_hi_ = y_hi;
}

cv::Point2d Panel::to_pixel(double x, double y) const {
  return {box_.x + (x - x_lo_) / (x_hi_ - x_lo_) * box_.width,
          box_.y + box_.height - (y - y_lo_) / (y_hi_ - y_lo_) * box_.height};
}

void Panel::draw_axes(const std::string& x_label, const std::string& y_label, bool show_x_ticks) {
  const int target_x = std::max(3, box_.width / 110);
  const int target_y = std::max(4, box_.height / 45);
  const std::vector<double> xt = nice_ticks(x_lo_, x_hi_, target_x);
  const std::vector<double> yt = nice_ticks(y_lo_, y_hi_, target_y);
  const double x_step = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double y_step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (const double v : xt) {
    const int px = static_cast<int>(std::lround(to_pixel(v, 0).x));
    cv::line(image_, {px, box_.y}, {px, box_.y + box_.height}, kGrid, 1);
    cv::line(image_, {px, box_.y + box_.height}, {px, box_.y + box_.height + 6}, kInk, 1);
    if (show_x_ticks) {
      draw_text_centered(image_, tick_label(v, x_step), px, box_.y + box_.height + 24, kTickScale,
                         1);
    }
  }
  for (const double v : yt) {
    const int py = static_cast<int>(std::lround(to_pixel(0, v).y));
    cv::line(image_, {box_.x, py}, {box_.x + box_.width, py}, kGrid, 1);
    cv::line(image_, {box_.x - 6, py}, {box_.x, py}, kInk, 1);
    const std::string label = tick_label(v, y_step);
    int base = 0;
    const cv::Size s = cv::getTextSize(label, kFont, kTickScale, 1, &base);
    cv::putText(image_, label, {box_.x - 10 - s.width, py + s.height / 2}, kFont, kTickScale, kInk,
                1, cv::LINE_AA);
  }
  cv::rectangle(image_, box_, kInk, 1);
  if (!x_label.empty()) {
    draw_text_centered(image_, x_label, box_.x + box_.width / 2,
                       box_.y + box_.height + (show_x_ticks ? 52 : 30), kLabelScale, 1);
  }
  if (!y_label.empty()) {
    // Render horizontally, rotate a quarter turn counter-clockwise, darken into place.
    int base = 0;
    const cv::Size s = cv::getTextSize(y_label, kFont, kLabelScale, 1, &base);
    cv::Mat text(s.height + base + 6, s.width + 6, image_.type(), cv::Scalar::all(255));
    cv::putText(text, y_label, {3, s.height + 3}, kFont, kLabelScale, kInk, 1, cv::LINE_AA);
    cv::Mat vertical;
    cv::rotate(text, vertical, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x0 = std::max(0, box_.x - kMarginLeft + 6);
    const int y0 = std::max(0, box_.y + (box_.height - vertical.rows) / 2);
    const cv::Rect roi(x0, y0, std::min(vertical.cols, image_.cols - x0),
                       std::min(vertical.rows, image_.rows - y0));
    cv::Mat target = image_(roi);
    cv::min(target, vertical(cv::Rect(0, 0, roi.width, roi.height)), target);
  }
}

void Panel::draw_curve(const std::vector<double>& x, const std::vector<double>& y,
                       const cv::Scalar& color, int thickness) {
  constexpr int kShift = 4;  // 4 fractional bits: sub-pixel anti-aliased lines
  std::vector<cv::Point> points;
  points.reserve(x.size());
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    const cv::Point2d p = to_pixel(x[i], y[i]);
    drawn_.push_back(p);
    points.emplace_back(static_cast<int>(std::lround(p.x * (1 << kShift))),
                        static_cast<int>(std::lround(p.y * (1 << kShift))));
  }
  if (points.size() >= 2) {
    cv::polylines(image_, points, false, color, thickness, cv::LINE_AA, kShift);
  }
}

void Panel::draw_dashed_curve(const std::vector<double>& x, const std::vector<double>& y,
                              const cv::Scalar& color, int thickness) {
  // Dashes of kDash px with kGap px gaps, measured along the curve on screen.
  constexpr double kDash = 12.0;
  constexpr double kGap = 7.0;
  std::vector<double> dx, dy;
  double phase = 0.0;  // position within the current dash+gap period [px]
  const auto flush = [&]() {
    if (dx.size() >= 2) draw_curve(dx, dy, color, thickness);
    dx.clear();
    dy.clear();
  };
  for (std::size_t i = 0; i + 1 < x.size() && i + 1 < y.size(); ++i) {
    const cv::Point2d a = to_pixel(x[i], y[i]);
    const cv::Point2d b = to_pixel(x[i + 1], y[i + 1]);
    const double len = cv::norm(b - a);
    double s = 0.0;
    while (s < len) {
      const bool in_dash = phase < kDash;
      const double step = std::min(len - s, (in_dash ? kDash : kDash + kGap) - phase);
      const double f0 = s / len;
      const double f1 = (s + step) / len;
      if (in_dash) {
        if (dx.empty()) {
          dx.push_back(x[i] + f0 * (x[i + 1] - x[i]));
          dy.push_back(y[i] + f0 * (y[i + 1] - y[i]));
        }
        dx.push_back(x[i] + f1 * (x[i + 1] - x[i]));
        dy.push_back(y[i] + f1 * (y[i + 1] - y[i]));
      }
      s += step;
      phase += step;
      if (in_dash && phase >= kDash) flush();
      if (phase >= kDash + kGap) phase = 0.0;
    }
  }
  flush();
}

void Panel::draw_marker(double x, double y, const cv::Scalar& color, int radius_px) {
  const cv::Point2d p = to_pixel(x, y);
  cv::circle(image_, {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))},
             radius_px, color, cv::FILLED, cv::LINE_AA);
}

void Panel::draw_legend(const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  int width = 0;
  int base = 0;
  int row = 0;
  for (const LegendEntry& entry : entries) {
    const cv::Size s = cv::getTextSize(entry.label, kFont, kLabelScale, 1, &base);
    width = std::max(width, s.width);
    row = std::max(row, s.height + base + 10);
  }
  const int line_len = 40;
  const int w = width + line_len + 24;
  const int h = row * static_cast<int>(entries.size()) + 10;
  cv::Rect frame;
  std::size_t least = std::numeric_limits<std::size_t>::max();
  for (const cv::Point corner :
       {cv::Point(box_.x + box_.width - w - 10, box_.y + 10), cv::Point(box_.x + 10, box_.y + 10),
        cv::Point(box_.x + box_.width - w - 10, box_.y + box_.height - h - 10),
        cv::Point(box_.x + 10, box_.y + box_.height - h - 10)}) {
    const cv::Rect candidate(corner.x, corner.y, w, h);
    const std::size_t covered = static_cast<std::size_t>(
        std::count_if(drawn_.begin(), drawn_.end(), [&](const cv::Point2d& p) {
          return candidate.contains(cv::Point(static_cast<int>(p.x), static_cast<int>(p.y)));
        }));
    if (covered < least) {
      least = covered;
      frame = candidate;
    }
  }
  cv::rectangle(image_, frame, cv::Scalar::all(255), cv::FILLED);
  cv::rectangle(image_, frame, cv::Scalar::all(160), 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const int y = frame.y + 5 + row * static_cast<int>(i) + row / 2;
    const int x0 = frame.x + 8;
    if (e.style == LegendEntry::kMarker) {
      cv::circle(image_, {x0 + line_len / 2, y}, 6, e.color, cv::FILLED, cv::LINE_AA);
    } else if (e.style == LegendEntry::kDashed) {
      cv::line(image_, {x0, y}, {x0 + 14, y}, e.color, 2, cv::LINE_AA);
      cv::line(image_, {x0 + 24, y}, {x0 + line_len, y}, e.color, 2, cv::LINE_AA);
    } else {
      cv::line(image_, {x0, y}, {x0 + line_len, y}, e.color, 3, cv::LINE_AA);
    }
    cv::putText(image_, e.label, {frame.x + 16 + line_len, y + 7}, kFont, kLabelScale, kInk, 1,
                cv::LINE_AA);
  }
}

void draw_legend_row(cv::Mat& image, const std::vector<LegendEntry>& entries, int center_y) {
  constexpr int kLine = 40;
  constexpr int kSpacing = 36;
  int base = 0;
  int total = 0;
  std::vector<int> widths;
  for (const LegendEntry& e : entries) {
    widths.push_back(cv::getTextSize(e.label, kFont, kLabelScale, 1, &base).width);
    total += kLine + 8 + widths.back() + kSpacing;
  }
  int x = (image.cols - total + kSpacing) / 2;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    cv::line(image, {x, center_y}, {x + kLine, center_y}, entries[i].color, 3, cv::LINE_AA);
    cv::putText(image, entries[i].label, {x + kLine + 8, center_y + 7}, kFont, kLabelScale, kInk, 1,
                cv::LINE_AA);
    x += kLine + 8 + widths[i] + kSpacing;
  }
}

void draw_text_centered(cv::Mat& image, const std::string& text, int center_x, int baseline_y,
                        double scale, int thickness) {
  int base = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, thickness, &base);
  cv::putText(image, text, {center_x - s.width / 2, baseline_y}, kFont, scale, kInk, thickness,
              cv::LINE_AA);
}

}  // namespace lpvimo::plot
