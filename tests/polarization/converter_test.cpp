#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lpvimo/core/error.hpp"
#include "lpvimo/polarization/polarization_converter.hpp"
#include "malus_render.hpp"

namespace lpvimo {
namespace {

/// Independent per-superpixel computation of eq. 1-5 in double precision (default thresholds:
/// dark when S0 < 4 counts, saturated when a sample is 255).
struct Expected {
  int gray, dop, aop;
};
Expected expected_u8(const ImageU8& raw, const MosaicPattern& pattern, int x, int y) {
  int i[4];  // by angle 0, 45, 90, 135
  int vmax = 0;
  for (int k = 0; k < 4; ++k) {
    const int v = raw.at(2 * x + k % 2, 2 * y + k / 2);
    i[pattern.angles_deg[k] / 45] = v;
    vmax = std::max(vmax, v);
  }
  const double s0 = 0.5 * (i[0] + i[1] + i[2] + i[3]);
  const double s1 = i[0] - i[2], s2 = i[1] - i[3];
  Expected e;
  e.gray = static_cast<int>(std::min(255.0, std::floor(s0 + 0.5)));
  if (vmax >= 255 || s0 < 4.0) {
    e.dop = 0;
    e.aop = 128;
    return e;
  }
  const double d = std::min(1.0, std::hypot(s1, s2) / s0);
  e.dop = static_cast<int>(std::floor(255.0 * (2.0 * d - d * d) + 0.5));
  const double theta = 0.5 * std::atan2(s2, s1);
  e.aop = static_cast<int>(std::min(255.0, std::floor((theta + M_PI / 2) * 255.0 / M_PI + 0.5)));
  return e;
}

/// Compares every output pixel with the independent computation; DoP may differ by one level
/// at exact rounding ties of the float kernel (counted, must be rare), gray and AoP are exact.
void expect_matches_reference(const ImageU8& raw, const PolarizationConfig& cfg) {
  PolarizedImages out;
  convert_mosaic(raw, cfg, out);
  ASSERT_EQ(out.gray.width, raw.width / 2);
  ASSERT_EQ(out.rgb.channels, 3);
  long dop_off_by_one = 0;
  for (int y = 0; y < out.gray.height; ++y) {
    for (int x = 0; x < out.gray.width; ++x) {
      const Expected e = expected_u8(raw, cfg.pattern, x, y);
      ASSERT_EQ(out.gray.at(x, y), e.gray) << "gray at " << x << "," << y;
      ASSERT_EQ(out.aop.at(x, y), e.aop) << "aop at " << x << "," << y;
      ASSERT_LE(std::abs(out.dop.at(x, y) - e.dop), 1) << "dop at " << x << "," << y;
      dop_off_by_one += out.dop.at(x, y) != e.dop;
      ASSERT_EQ(out.rgb.at(x, y, 0), out.dop.at(x, y));
      ASSERT_EQ(out.rgb.at(x, y, 1), out.gray.at(x, y));
      ASSERT_EQ(out.rgb.at(x, y, 2), out.aop.at(x, y));
    }
  }
  EXPECT_LE(dop_off_by_one, 1e-4 * out.gray.width * out.gray.height + 1);
}

ImageU8 random_mosaic(int w, int h, unsigned seed) {
  ImageU8 raw(w, h);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(0, 255);
  for (auto& v : raw.data) v = static_cast<std::uint8_t>(u(rng));
  return raw;
}

TEST(PolarizationConverter, MatchesIndependentComputationOnRandomMosaics) {
  // 2·(16·3 + 5) columns: SIMD blocks plus a scalar tail in every row.
  expect_matches_reference(random_mosaic(106, 40, 1), PolarizationConfig{});
  PolarizationConfig other;
  other.pattern = MosaicPattern::parse("0,45,135,90");
  expect_matches_reference(random_mosaic(64, 8, 2), other);
  // Every (S1, S2) combination near the axes and the ±π wrap: small random values.
  ImageU8 low(96, 96);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 12);
  for (auto& v : low.data) v = static_cast<std::uint8_t>(u(rng));
  expect_matches_reference(low, PolarizationConfig{});
}

TEST(PolarizationConverter, RecoversMalusScene8Bit) {
  // Each superpixel: d and θ on a grid, intensity mid-range; θ covers (−π/2, π/2].
  const MosaicPattern pattern;
  auto scene = [](int x, int y) {
    return test::LightState{0.8, 0.05 + 0.9 * x / 63.0, -M_PI / 2 + M_PI * (y + 1) / 64.0};
  };
  const ImageU8 raw = test::render_mosaic<std::uint8_t>(64, 64, pattern, 255, scene);
  PolarizationConfig cfg;
  StokesImages st;
  const PolarizationStats stats = compute_stokes(raw, cfg, st);
  EXPECT_EQ(stats.dark + stats.saturated, 0);
  PolarizedImages out;
  convert_mosaic(raw, cfg, out);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const test::LightState l = scene(x, y);
      // 8-bit quantisation of the samples: ±0.5/255 on each → DoP and AoP errors of ~1/(S0·255).
      EXPECT_NEAR(st.dop.at(x, y), l.dop, (std::sqrt(2.0) + l.dop) / (255.0 * l.s0));
      EXPECT_NEAR(st.s0.at(x, y), l.s0, 0.01);
      const double dphi = std::remainder(2.0 * (st.aop_rad.at(x, y) - l.aop_rad), 2.0 * M_PI);
      EXPECT_NEAR(dphi, 0.0, std::sqrt(2.0) / (255.0 * l.s0 * l.dop)) << x << "," << y;
      // Error bounds from ±0.5-count sample rounding: |δS1|, |δS2| ≤ 1/255, |δS0| ≤ 1/255, so
      // δd ≤ (√2 + d)/(255·S0) and δφ ≤ √2/(255·S0·d); plus one level of output rounding.
      const double dd = (std::sqrt(2.0) + l.dop) / (255.0 * l.s0);
      const double dphi_max = std::sqrt(2.0) / (255.0 * l.s0 * l.dop);
      EXPECT_LE(std::abs(out.dop.at(x, y) - dop_to_u8(l.dop)), 510.0 * (1.0 - l.dop) * dd + 1.0);
      const int da = std::abs(out.aop.at(x, y) - aop_to_u8(l.aop_rad));
      EXPECT_LE(std::min(da, 255 - da), dphi_max * 255.0 / (2.0 * M_PI) + 1.0)
          << "circular: 0 and 255 are neighbours";
    }
  }
}

TEST(PolarizationConverter, RecoversMalusScene12BitBothAlignments) {
  PolarizationConfig cfg;
  cfg.bit_depth = 12;
  auto scene = [](int x, int y) {
    return test::LightState{0.3 + 0.02 * y, 0.02 * x, -1.5 + 0.1 * y};
  };
  const ImageU16 lsb = test::render_mosaic<std::uint16_t>(40, 30, cfg.pattern, 4095, scene);
  ImageU16 msb = lsb;
  for (auto& v : msb.data) v = static_cast<std::uint16_t>(v << 4);
  StokesImages a, b;
  compute_stokes(lsb, cfg, a);
  cfg.msb_aligned = true;
  compute_stokes(msb, cfg, b);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      const test::LightState l = scene(x, y);
      EXPECT_FLOAT_EQ(a.dop.at(x, y), b.dop.at(x, y));
      EXPECT_NEAR(a.dop.at(x, y), l.dop, 2e-3);
      EXPECT_NEAR(a.s0.at(x, y), l.s0, 1e-3);
      if (l.dop > 0.1) {
        EXPECT_NEAR(std::remainder(2.0 * (a.aop_rad.at(x, y) - l.aop_rad), 2 * M_PI), 0.0, 0.02);
      }
    }
  }
  PolarizedImages out8;
  convert_mosaic(msb, cfg, out8);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      // ≤ 1: the 8-bit and float paths round in a different order at exact ties.
      EXPECT_LE(std::abs(out8.gray.at(x, y) - std::floor(b.s0.at(x, y) * 255.0 + 0.5)), 1);
      EXPECT_LE(std::abs(out8.dop.at(x, y) - dop_to_u8(b.dop.at(x, y))), 1);
    }
  }
  // An LSB-aligned 12-bit mosaic with a 13-bit value is a configuration error, not clipped.
  ImageU16 bad = lsb;
  bad.at(3, 4) = 5000;
  cfg.msb_aligned = false;
  EXPECT_THROW(convert_mosaic(bad, cfg, out8), InputError);
}

TEST(PolarizationConverter, SixteenBitPathAgreesWithEightBit) {
  // v·257 in 16 bits is exactly v/255 of full scale: both paths must give the same images.
  const ImageU8 raw8 = random_mosaic(70, 24, 9);
  ImageU16 raw16(raw8.width, raw8.height);
  for (std::size_t i = 0; i < raw8.data.size(); ++i)
    raw16.data[i] = static_cast<std::uint16_t>(raw8.data[i] * 257);
  PolarizationConfig cfg;
  PolarizedImages a, b;
  const PolarizationStats sa = convert_mosaic(raw8, cfg, a);
  cfg.bit_depth = 16;
  const PolarizationStats sb = convert_mosaic(raw16, cfg, b);
  EXPECT_EQ(sa.dark, sb.dark);
  EXPECT_EQ(sa.saturated, sb.saturated);
  for (std::size_t i = 0; i < a.gray.data.size(); ++i) {
    EXPECT_LE(std::abs(a.gray.data[i] - b.gray.data[i]), 1);
    EXPECT_LE(std::abs(a.dop.data[i] - b.dop.data[i]), 1);
    const int da = std::abs(a.aop.data[i] - b.aop.data[i]);
    EXPECT_LE(std::min(da, 255 - da), 1);
  }
}

TEST(PolarizationConverter, DarkAndSaturatedNeverNaN) {
  ImageU8 raw(36, 4, 1, 0);                         // all dark
  for (int x = 0; x < 36; ++x) raw.at(x, 2) = 255;  // third row saturated
  PolarizationConfig cfg;
  PolarizedImages out;
  const PolarizationStats s = convert_mosaic(raw, cfg, out);
  EXPECT_EQ(s.superpixels, 36);
  EXPECT_EQ(s.saturated, 18);
  EXPECT_EQ(s.dark, 18);
  for (int x = 0; x < 18; ++x) {
    EXPECT_EQ(out.dop.at(x, 0), 0);
    EXPECT_EQ(out.aop.at(x, 0), 128);  // θ = 0
    EXPECT_EQ(out.dop.at(x, 1), 0);
  }
  StokesImages st;
  const PolarizationStats sf = compute_stokes(raw, cfg, st);
  EXPECT_EQ(sf.saturated, 18);
  EXPECT_EQ(sf.dark, 18);
  for (int x = 0; x < 18; ++x) {
    EXPECT_EQ(st.flags.at(x, 0), kSuperpixelDark);
    EXPECT_EQ(st.flags.at(x, 1), kSuperpixelSaturated);
    EXPECT_FALSE(std::isnan(st.dop.at(x, 0)));
    EXPECT_FALSE(std::isnan(st.aop_rad.at(x, 0)));
  }
  cfg.dark_s0 = 0.0;  // no dark threshold: a black superpixel still gives 0, not NaN
  compute_stokes(raw, cfg, st);
  convert_mosaic(raw, cfg, out);
  EXPECT_EQ(st.dop.at(0, 0), 0.f);
  EXPECT_EQ(out.dop.at(0, 0), 0);
  EXPECT_EQ(out.aop.at(0, 0), 128);
}

TEST(PolarizationConverter, DarkS0ZeroFlagsExactlyTheAllBlackSuperpixels) {
  // docs/polarization.md: "with dark_s0 = 0 only an all-black superpixel is dark" (S0 = 0, where
  // DoP and AoP are 0/0). Widths of 16 superpixels (the SSE2 kernel alone on x86-64), 3 (the
  // scalar kernel alone) and 18 (both); in each a superpixel with one sample at 1 count is not
  // all black and stays valid.
  PolarizationConfig cfg;
  cfg.dark_s0 = 0.0;
  for (const int w : {32, 6, 36}) {
    ImageU8 raw(w, 4, 1, 0);
    raw.at(w - 1, 3) = 1;  // superpixel (w/2 − 1, 1): S0 = 0.5 counts
    const long black = (w / 2) * 2 - 1;
    ImageU16 raw16(w, 4);
    for (std::size_t i = 0; i < raw.data.size(); ++i) {
      raw16.data[i] = static_cast<std::uint16_t>(raw.data[i] * 257);
    }
    PolarizationConfig cfg16 = cfg;
    cfg16.bit_depth = 16;
    PolarizedImages out, out16;
    StokesImages st, st16;
    const PolarizationStats s8 = convert_mosaic(raw, cfg, out);
    const PolarizationStats s16 = convert_mosaic(raw16, cfg16, out16);
    const PolarizationStats f8 = compute_stokes(raw, cfg, st);
    const PolarizationStats f16 = compute_stokes(raw16, cfg16, st16);
    EXPECT_EQ(s8.dark, black) << "8-bit convert_mosaic, width " << w;
    EXPECT_EQ(s16.dark, black) << "16-bit convert_mosaic, width " << w;
    EXPECT_EQ(f8.dark, black) << "8-bit compute_stokes, width " << w;
    EXPECT_EQ(f16.dark, black) << "16-bit compute_stokes, width " << w;
    for (const PolarizationStats& s : {s8, s16, f8, f16}) EXPECT_EQ(s.saturated, 0);
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < w / 2; ++x) {
        const bool is_black = !(x == w / 2 - 1 && y == 1);
        const std::uint8_t flag = is_black ? kSuperpixelDark : kSuperpixelValid;
        EXPECT_EQ(st.flags.at(x, y), flag) << x << "," << y << " width " << w;
        EXPECT_EQ(st16.flags.at(x, y), flag) << x << "," << y << " width " << w;
        if (!is_black) continue;
        EXPECT_EQ(out.dop.at(x, y), 0);
        EXPECT_EQ(out.aop.at(x, y), 128);
        EXPECT_EQ(out16.dop.at(x, y), 0);
        EXPECT_EQ(out16.aop.at(x, y), 128);
        EXPECT_EQ(st.dop.at(x, y), 0.f);
        EXPECT_EQ(st.aop_rad.at(x, y), 0.f);
      }
    }
  }
  // dark_s0 = 0 is the limit dark_s0 → 0⁺ (any threshold below the smallest non-zero S0, half a
  // count of 16 bits): the same images, flags and counts, on a mosaic of mostly 0 and 1 counts.
  ImageU8 raw(106, 40);
  std::mt19937 rng(11);
  std::bernoulli_distribution one(0.2);
  for (auto& v : raw.data) v = one(rng) ? 1 : 0;
  PolarizationConfig limit = cfg;
  limit.dark_s0 = 1e-9;
  PolarizedImages a, b;
  StokesImages sa, sb;
  const PolarizationStats na = convert_mosaic(raw, cfg, a), nb = convert_mosaic(raw, limit, b);
  const PolarizationStats fa = compute_stokes(raw, cfg, sa), fb = compute_stokes(raw, limit, sb);
  EXPECT_GT(nb.dark, 300);  // ≈ 0.8⁴ of 1060 superpixels
  EXPECT_EQ(na.dark, nb.dark);
  EXPECT_EQ(fa.dark, fb.dark);
  EXPECT_EQ(fa.dark, nb.dark);
  EXPECT_EQ(a.rgb.data, b.rgb.data);
  EXPECT_EQ(sa.flags.data, sb.flags.data);
  EXPECT_EQ(sa.dop.data, sb.dop.data);
  EXPECT_EQ(sa.aop_rad.data, sb.aop_rad.data);
}

TEST(PolarizationConverter, RejectsBadMosaics) {
  PolarizedImages out;
  const PolarizationConfig cfg;
  EXPECT_THROW(convert_mosaic(ImageU8{}, cfg, out), InputError);
  EXPECT_THROW(convert_mosaic(ImageU8(5, 4), cfg, out), InputError);
  EXPECT_THROW(convert_mosaic(ImageU8(4, 4, 3), cfg, out), InputError);
}

TEST(PolarizationConverter, MappingsAreEq3AndEq5) {
  EXPECT_EQ(dop_to_u8(0.0), 0);
  EXPECT_EQ(dop_to_u8(1.0), 255);
  EXPECT_EQ(dop_to_u8(0.5), 191);  // 255·(1 − 0.25) = 191.25
  EXPECT_EQ(aop_to_u8(-M_PI / 2), 0);
  EXPECT_EQ(aop_to_u8(0.0), 128);
  EXPECT_EQ(aop_to_u8(M_PI / 2), 255);
  for (int g = 0; g < 256; ++g) {
    EXPECT_EQ(dop_to_u8(u8_to_dop(static_cast<std::uint8_t>(g))), g);
    EXPECT_EQ(aop_to_u8(u8_to_aop(static_cast<std::uint8_t>(g))), g);
  }
}

}  // namespace
}  // namespace lpvimo
