#include "lpvimo/polarization/polarization_converter.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "convert_kernels.hpp"
#include "lpvimo/core/error.hpp"

namespace lpvimo {
namespace {

using polarization_detail::KernelParams;
using polarization_detail::RowOut;

template <typename T>
void check_mosaic(const Image<T>& raw, const char* what) {
  if (raw.empty() || raw.width <= 0 || raw.height <= 0) {
    throw InputError(std::string(what) + ": empty mosaic");
  }
  if (raw.channels != 1) {
    throw InputError(std::string(what) + ": mosaic must have 1 channel, got " +
                     std::to_string(raw.channels));
  }
  if (raw.width % 2 != 0 || raw.height % 2 != 0) {
    throw InputError(std::string(what) + ": mosaic size " + std::to_string(raw.width) + "x" +
                     std::to_string(raw.height) + " is not even (2x2 superpixels)");
  }
  if (raw.data.size() != static_cast<std::size_t>(raw.width) * raw.height) {
    throw InputError(std::string(what) + ": mosaic data size does not match width x height");
  }
}

template <typename T>
void ensure_size(Image<T>& img, int w, int h, int c) {
  if (img.width != w || img.height != h || img.channels != c ||
      img.data.size() != static_cast<std::size_t>(w) * h * c) {
    img = Image<T>(w, h, c);
  }
}

/// Full-scale raw value and the raw → [0, 1] normalisation of one input type.
struct Scaling {
  int max_raw;  ///< full scale after alignment
  int shift;    ///< right shift applied to 16-bit samples (MSB alignment)
};

Scaling scaling_u8() { return {255, 0}; }
Scaling scaling_u16(const PolarizationConfig& cfg) {
  return {(1 << cfg.bit_depth) - 1, cfg.msb_aligned ? 16 - cfg.bit_depth : 0};
}

KernelParams make_params(const PolarizationConfig& cfg, const Scaling& s) {
  cfg.validate();
  KernelParams p;
  const int angles[4] = {0, 45, 90, 135};
  for (int k = 0; k < 4; ++k) p.pos[k] = cfg.pattern.position_of(angles[k]);
  p.dark_s0_u8 = static_cast<float>(cfg.dark_s0 * 255.0);
  // 8-bit: S0 = ΣI/2 in counts, so S0 < 255·dark_s0 ⇔ ΣI < 510·dark_s0 ⇔ ΣI < ⌈510·dark_s0⌉
  // (ΣI an integer), and S0 = 0 ⇔ ΣI < 1 (is_dark): together ΣI < max(1, ⌈510·dark_s0⌉).
  p.dark_sum_u8 = std::max(1, static_cast<int>(std::ceil(cfg.dark_s0 * 510.0 - 1e-9)));
  p.sat_raw = std::max(1, static_cast<int>(std::ceil(cfg.saturation_level * s.max_raw - 1e-9)));
  p.to_u8 = 255.f / static_cast<float>(s.max_raw);
  return p;
}

[[noreturn]] void sample_out_of_range(int raw_value, int x, int y, const Scaling& s) {
  throw InputError("polarization mosaic: sample " + std::to_string(raw_value) + " at (" +
                   std::to_string(x) + ", " + std::to_string(y) + ") exceeds the configured " +
                   std::to_string(s.max_raw) + " full scale (check bit_depth / msb_aligned)");
}

/// Raw sample after alignment; throws when it does not fit the configured bit depth.
template <typename T>
int aligned_sample(const Image<T>& raw, int x, int y, const Scaling& s) {
  const int v = static_cast<int>(raw.at(x, y)) >> s.shift;
  if (v > s.max_raw) sample_out_of_range(raw.at(x, y), x, y, s);
  return v;
}

/// The four aligned samples of superpixel (xs, ys), in the order 0°, 45°, 90°, 135°.
template <typename T>
std::array<int, 4> superpixel_samples(const Image<T>& raw, int xs, int ys, const KernelParams& p,
                                      const Scaling& s) {
  std::array<int, 4> v{};
  for (int k = 0; k < 4; ++k) {
    v[k] = aligned_sample(raw, 2 * xs + p.pos[k] % 2, 2 * ys + p.pos[k] / 2, s);
  }
  return v;
}

void allocate(PolarizedImages& out, int w, int h) {
  ensure_size(out.gray, w, h, 1);
  ensure_size(out.dop, w, h, 1);
  ensure_size(out.aop, w, h, 1);
  ensure_size(out.rgb, w, h, 3);
}

RowOut row_out(PolarizedImages& out, int y) {
  return {out.gray.row(y), out.dop.row(y), out.aop.row(y), out.rgb.row(y)};
}

void fill_rgb(const RowOut& o, int x) {
  o.rgb[3 * x] = o.dop[x];
  o.rgb[3 * x + 1] = o.gray[x];
  o.rgb[3 * x + 2] = o.aop[x];
}

template <typename T>
PolarizationStats stokes_impl(const Image<T>& raw, const PolarizationConfig& cfg, const Scaling& s,
                              StokesImages& out) {
  check_mosaic(raw, "compute_stokes");
  const KernelParams p = make_params(cfg, s);
  const int w = raw.width / 2, h = raw.height / 2;
  for (ImageF* img : {&out.s0, &out.s1, &out.s2, &out.dop, &out.aop_rad}) {
    ensure_size(*img, w, h, 1);
  }
  ensure_size(out.flags, w, h, 1);
  const float norm = 1.f / static_cast<float>(s.max_raw);
  const float dark_s0 = static_cast<float>(cfg.dark_s0);
  PolarizationStats stats;
  stats.superpixels = static_cast<long>(w) * h;
  for (int y = 0; y < h; ++y) {
    const T* rows[2] = {raw.row(2 * y), raw.row(2 * y + 1)};
    float* s0_row = out.s0.row(y);
    float* s1_row = out.s1.row(y);
    float* s2_row = out.s2.row(y);
    float* dop_row = out.dop.row(y);
    float* aop_row = out.aop_rad.row(y);
    std::uint8_t* flag_row = out.flags.row(y);
    for (int x = 0; x < w; ++x) {
      int v[4];  // by angle: 0°, 45°, 90°, 135°
      int vmax = 0;
      for (int k = 0; k < 4; ++k) {
        const int pos = p.pos[k];
        const int raw_value = rows[pos / 2][2 * x + pos % 2];
        v[k] = raw_value >> s.shift;
        if (v[k] > s.max_raw) sample_out_of_range(raw_value, 2 * x + pos % 2, 2 * y + pos / 2, s);
        vmax = std::max(vmax, v[k]);
      }
      const float s0 = 0.5f * static_cast<float>(v[0] + v[1] + v[2] + v[3]) * norm;
      const float s1 = static_cast<float>(v[0] - v[2]) * norm;
      const float s2 = static_cast<float>(v[1] - v[3]) * norm;
      const bool saturated = vmax >= p.sat_raw;
      const bool dark = !saturated && polarization_detail::is_dark(s0, dark_s0);
      s0_row[x] = s0;
      s1_row[x] = s1;
      s2_row[x] = s2;
      stats.saturated += saturated;
      stats.dark += dark;
      if (saturated || dark) {
        flag_row[x] = saturated ? kSuperpixelSaturated : kSuperpixelDark;
        dop_row[x] = 0.f;
        aop_row[x] = 0.f;
        continue;
      }
      flag_row[x] = kSuperpixelValid;
      dop_row[x] = std::min(1.f, std::sqrt(s1 * s1 + s2 * s2) / std::max(s0, 1e-9f));
      // atan2 ∈ (−π, π] keeps the quadrant the paper's plain arctan loses; θ ∈ (−π/2, π/2].
      aop_row[x] = 0.5f * std::atan2(s2, s1);
    }
  }
  return stats;
}

}  // namespace

namespace polarization_detail {

const std::uint8_t* aop_table() {
  static const std::vector<std::uint8_t> table = [] {
    std::vector<std::uint8_t> t(static_cast<std::size_t>(511) * kAopTableStride, 128);
    for (int s1 = -255; s1 <= 255; ++s1) {
      for (int s2 = -255; s2 <= 255; ++s2) {
        // g_θ = (θ + π/2)·255/π with θ = ½·atan2(S2, S1), rounded half up.
        const double g = std::atan2(double(s2), double(s1)) * 255.0 / (2.0 * M_PI) + 128.0;
        t[static_cast<std::size_t>(s1 + 255) * kAopTableStride + (s2 + 255)] =
            static_cast<std::uint8_t>(std::min(255.0, g));
      }
    }
    return t;
  }();
  return table.data();
}

void convert_row_u8_scalar(const std::uint8_t* r0, const std::uint8_t* r1, int x_begin, int x_end,
                           const KernelParams& p, const RowOut& out, PolarizationStats& stats) {
  const std::uint8_t* table = aop_table();
  for (int x = x_begin; x < x_end; ++x) {
    const int px[4] = {r0[2 * x], r0[2 * x + 1], r1[2 * x], r1[2 * x + 1]};
    const int sum = px[0] + px[1] + px[2] + px[3];
    const bool saturated = std::max(std::max(px[0], px[1]), std::max(px[2], px[3])) >= p.sat_raw;
    const bool dark = !saturated && sum < p.dark_sum_u8;
    stats.saturated += saturated;
    stats.dark += dark;
    // Flagged superpixels: S1 = S2 = 0 gives d = 0 and g_θ = 128, as in the SIMD kernel.
    const int s1 = (saturated || dark) ? 0 : px[p.pos[0]] - px[p.pos[2]];
    const int s2 = (saturated || dark) ? 0 : px[p.pos[1]] - px[p.pos[3]];
    out.gray[x] = static_cast<std::uint8_t>(std::min(255, (sum + 1) >> 1));
    const float d = std::fmin(1.f, std::sqrt(float(s1 * s1 + s2 * s2)) /
                                       std::fmax(0.5f * float(sum), polarization_detail::kMinS0));
    out.dop[x] = static_cast<std::uint8_t>(255.f * d * (2.f - d) + 0.5f);
    out.aop[x] = table[(s1 + 255) * kAopTableStride + (s2 + 255)];
    fill_rgb(out, x);
  }
}

}  // namespace polarization_detail

PolarizationStats convert_mosaic(const ImageU8& raw, const PolarizationConfig& cfg,
                                 PolarizedImages& out) {
  check_mosaic(raw, "convert_mosaic");
  const KernelParams p = make_params(cfg, scaling_u8());
  const int w = raw.width / 2, h = raw.height / 2;
  allocate(out, w, h);
  PolarizationStats stats;
  stats.superpixels = static_cast<long>(w) * h;
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* r0 = raw.row(2 * y);
    const std::uint8_t* r1 = raw.row(2 * y + 1);
    const RowOut o = row_out(out, y);
    const int done = polarization_detail::convert_row_u8_simd(r0, r1, w, p, o, stats);
    polarization_detail::convert_row_u8_scalar(r0, r1, done, w, p, o, stats);
  }
  return stats;
}

PolarizationStats convert_mosaic(const ImageU16& raw, const PolarizationConfig& cfg,
                                 PolarizedImages& out) {
  check_mosaic(raw, "convert_mosaic");
  const Scaling s = scaling_u16(cfg);
  const KernelParams p = make_params(cfg, s);
  const int w = raw.width / 2, h = raw.height / 2;
  allocate(out, w, h);
  PolarizationStats stats;
  stats.superpixels = static_cast<long>(w) * h;
  for (int y = 0; y < h; ++y) {
    const RowOut o = row_out(out, y);
    for (int x = 0; x < w; ++x) {
      const std::array<int, 4> v = superpixel_samples(raw, x, y, p, s);
      const bool saturated = *std::max_element(v.begin(), v.end()) >= p.sat_raw;
      polarization_detail::superpixel_to_u8(v[0] * p.to_u8, v[1] * p.to_u8, v[2] * p.to_u8,
                                            v[3] * p.to_u8, saturated, p, o.gray[x], o.dop[x],
                                            o.aop[x], stats);
      fill_rgb(o, x);
    }
  }
  return stats;
}

PolarizationStats compute_stokes(const ImageU8& raw, const PolarizationConfig& cfg,
                                 StokesImages& out) {
  return stokes_impl(raw, cfg, scaling_u8(), out);
}

PolarizationStats compute_stokes(const ImageU16& raw, const PolarizationConfig& cfg,
                                 StokesImages& out) {
  return stokes_impl(raw, cfg, scaling_u16(cfg), out);
}

std::uint8_t dop_to_u8(double dop) {
  const double d = std::clamp(std::isnan(dop) ? 0.0 : dop, 0.0, 1.0);
  return static_cast<std::uint8_t>(std::min(255.0, 255.0 * d * (2.0 - d) + 0.5));
}

double u8_to_dop(std::uint8_t g) { return 1.0 - std::sqrt(1.0 - g / 255.0); }

std::uint8_t aop_to_u8(double aop_rad) {
  const double half_pi = 0.5 * M_PI;
  const double t = std::clamp(std::isnan(aop_rad) ? 0.0 : aop_rad, -half_pi, half_pi);
  return static_cast<std::uint8_t>(std::min(255.0, (t + half_pi) * 255.0 / M_PI + 0.5));
}

double u8_to_aop(std::uint8_t g) { return g * M_PI / 255.0 - 0.5 * M_PI; }

}  // namespace lpvimo
