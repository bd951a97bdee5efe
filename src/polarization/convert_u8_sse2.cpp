// SSE2 kernel of the 8-bit mosaic conversion: 16 superpixels (2 × 32 raw bytes) per step.
// Integer arithmetic for the sums and differences, float (an rsqrt estimate refined by one
// Newton step) for the DoP quotient, and the exact AoP from a table over (S1, S2).
// SSE2 is part of baseline x86-64: no -march flag and no runtime dispatch needed.
#include "convert_kernels.hpp"

#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lpvimo::polarization_detail {

#if defined(__SSE2__)
namespace {

/// g_d (eq. 2-3) of four superpixels from q = S1² + S2² and the sum ΣI = 2·S0 (int32 lanes):
///   d = sqrt(q)/S0 = 2q / (ΣI·sqrt(q)) = 2q·rsqrt(q·ΣI²)
/// — one reciprocal square root (estimate + one Newton step, relative error ~2e-7) replaces
/// sqrt and divide, which share one slow unit. q = 0 gives d = 0 (dark, flagged, unpolarized).
inline __m128i dop_ps(__m128i q_i32, __m128i sum_i32) {
  const __m128 q = _mm_cvtepi32_ps(q_i32);
  const __m128 sum = _mm_cvtepi32_ps(sum_i32);
  const __m128 x = _mm_max_ps(_mm_mul_ps(q, _mm_mul_ps(sum, sum)), _mm_set1_ps(1e-30f));
  const __m128 y = _mm_rsqrt_ps(x);
  // One Newton step y' = ½·y·(3 − x·y²), so d = 2q·y' = q·y·(3 − x·y²).
  const __m128 newton = _mm_sub_ps(_mm_set1_ps(3.f), _mm_mul_ps(x, _mm_mul_ps(y, y)));
  const __m128 d = _mm_min_ps(_mm_mul_ps(_mm_mul_ps(q, y), newton), _mm_set1_ps(1.f));
  const __m128 g = _mm_mul_ps(_mm_mul_ps(d, _mm_set1_ps(255.f)), _mm_sub_ps(_mm_set1_ps(2.f), d));
  return _mm_cvttps_epi32(_mm_add_ps(g, _mm_set1_ps(0.5f)));
}

/// Per-lane counts of flagged superpixels (int16 lanes, summed once per row).
struct FlagCounts {
  __m128i saturated = _mm_setzero_si128();
  __m128i dark = _mm_setzero_si128();
};

inline long horizontal_sum_i16(__m128i v) {
  alignas(16) std::int16_t lanes[8];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), v);
  long total = 0;
  for (const std::int16_t n : lanes) total += n;
  return total;
}

/// Compile-time layout (the IMX250MZR default, positions of 0°, 45°, 90°, 135°) keeps the four
/// sample vectors in registers; GenericLayout (-1) reads the run-time positions from KernelParams.
template <int kPos0, int kPos45, int kPos90, int kPos135>
struct Layout {};
using GenericLayout = Layout<-1, -1, -1, -1>;
using Imx250mzrLayout = Layout<3, 1, 0, 2>;

template <int a, int b, int c, int d>
inline void select_samples(Layout<a, b, c, d>, const __m128i (&px)[4], const KernelParams& p,
                           __m128i (&i)[4]) {
  if constexpr (a < 0) {
    for (int k = 0; k < 4; ++k) i[k] = px[p.pos[k]];
  } else {
    i[0] = px[a];
    i[1] = px[b];
    i[2] = px[c];
    i[3] = px[d];
  }
}

/// Thresholds broadcast once per row (byte stores could alias KernelParams, so the compiler
/// would otherwise reload and re-broadcast them every block).
struct Thresholds {
  __m128i sat_minus_1;  ///< a sample > this is saturated
  __m128i dark_sum;     ///< ΣI < this is dark
};

/// 8 superpixels from 16 raw bytes of each row: gray and g_d as int16 lanes; the AoP table
/// indices go to `aop_index`. Flagged superpixels get S1 = S2 = 0, which the equations turn into
/// d = 0 and θ = 0 (g_θ = 128) with no extra blend.
template <class L>
__attribute__((always_inline)) inline void block8(L layout, const std::uint8_t* r0,
                                                  const std::uint8_t* r1, const KernelParams& p,
                                                  const Thresholds thr, FlagCounts& counts,
                                                  __m128i& gray, __m128i& dop,
                                                  std::int32_t* aop_index) {
  const __m128i low = _mm_set1_epi16(0x00FF);
  const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r0));
  const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r1));
  const __m128i px[4] = {_mm_and_si128(a, low), _mm_srli_epi16(a, 8), _mm_and_si128(b, low),
                         _mm_srli_epi16(b, 8)};
  __m128i by_angle[4];
  select_samples(layout, px, p, by_angle);
  const __m128i i0 = by_angle[0], i45 = by_angle[1], i90 = by_angle[2], i135 = by_angle[3];
  const __m128i sum = _mm_add_epi16(_mm_add_epi16(i0, i45), _mm_add_epi16(i90, i135));
  const __m128i vmax = _mm_max_epi16(_mm_max_epi16(px[0], px[1]), _mm_max_epi16(px[2], px[3]));
  const __m128i sat = _mm_cmpgt_epi16(vmax, thr.sat_minus_1);
  const __m128i dark = _mm_andnot_si128(sat, _mm_cmplt_epi16(sum, thr.dark_sum));
  const __m128i bad = _mm_or_si128(sat, dark);
  counts.saturated = _mm_sub_epi16(counts.saturated, sat);  // mask lanes are −1
  counts.dark = _mm_sub_epi16(counts.dark, dark);
  const __m128i s1 = _mm_andnot_si128(bad, _mm_sub_epi16(i0, i90));
  const __m128i s2 = _mm_andnot_si128(bad, _mm_sub_epi16(i45, i135));

  const __m128i zero = _mm_setzero_si128();
  const __m128i s12_lo = _mm_unpacklo_epi16(s1, s2), s12_hi = _mm_unpackhi_epi16(s1, s2);
  dop = _mm_packs_epi32(dop_ps(_mm_madd_epi16(s12_lo, s12_lo), _mm_unpacklo_epi16(sum, zero)),
                        dop_ps(_mm_madd_epi16(s12_hi, s12_hi), _mm_unpackhi_epi16(sum, zero)));
  gray = _mm_srli_epi16(_mm_add_epi16(sum, _mm_set1_epi16(1)), 1);  // ≤ 510; packus clips

  // Table index (S1 + 255)·512 + (S2 + 255) in int32 lanes via one multiply-add per 4 lanes.
  const __m128i off = _mm_set1_epi16(255);
  const __m128i j1 = _mm_add_epi16(s1, off), j2 = _mm_add_epi16(s2, off);
  const __m128i weights = _mm_set1_epi32(1 | (kAopTableStride << 16));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(aop_index),
                   _mm_madd_epi16(_mm_unpacklo_epi16(j2, j1), weights));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(aop_index + 4),
                   _mm_madd_epi16(_mm_unpackhi_epi16(j2, j1), weights));
}

/// Four RGB0 pixels (one per 32-bit lane) → 12 packed bytes in lanes' bytes 0..11.
inline __m128i pack_rgb12(__m128i q) {
  const __m128i m_lo = _mm_set_epi32(0, 0x00FFFFFF, 0, 0x00FFFFFF);
  const __m128i m_mid = _mm_set_epi32(0x0000FFFF, static_cast<int>(0xFF000000u), 0x0000FFFF,
                                      static_cast<int>(0xFF000000u));
  const __m128i x =
      _mm_or_si128(_mm_and_si128(q, m_lo), _mm_and_si128(_mm_srli_epi64(q, 8), m_mid));
  const __m128i m_first6 = _mm_set_epi32(0, 0, 0x0000FFFF, -1);
  const __m128i m_next6 = _mm_set_epi32(0, -1, static_cast<int>(0xFFFF0000u), 0);
  return _mm_or_si128(_mm_and_si128(x, m_first6), _mm_and_si128(_mm_srli_si128(x, 2), m_next6));
}

/// 16 pixels of R, G, B → 48 interleaved bytes at dst (writes exactly 48 bytes).
inline void store_rgb48(std::uint8_t* dst, __m128i r, __m128i g, __m128i b) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i rg_lo = _mm_unpacklo_epi8(r, g), rg_hi = _mm_unpackhi_epi8(r, g);
  const __m128i b_lo = _mm_unpacklo_epi8(b, zero), b_hi = _mm_unpackhi_epi8(b, zero);
  const __m128i q0 = pack_rgb12(_mm_unpacklo_epi16(rg_lo, b_lo));
  const __m128i q1 = pack_rgb12(_mm_unpackhi_epi16(rg_lo, b_lo));
  const __m128i q2 = pack_rgb12(_mm_unpacklo_epi16(rg_hi, b_hi));
  const __m128i q3 = pack_rgb12(_mm_unpackhi_epi16(rg_hi, b_hi));
  // Each 16-byte store's 4 junk bytes are overwritten by the next; the last writes 12 exactly.
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), q0);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 12), q1);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 24), q2);
  _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + 36), q3);
  const int tail = _mm_cvtsi128_si32(_mm_srli_si128(q3, 8));
  __builtin_memcpy(dst + 44, &tail, 4);
}

template <class L>
int convert_row(L layout, const std::uint8_t* r0, const std::uint8_t* r1, int width_sp,
                const KernelParams& params, const RowOut& out, PolarizationStats& stats) {
  const KernelParams p = params;  // a local copy: the byte stores below cannot alias it
  const int n = width_sp / 16 * 16;
  // Pass 1: gray, DoP and the AoP table indices; pass 2: AoP by table look-up (exact eq. 4-5,
  // no vector atan2 needed); pass 3: interleave the polarized RGB row while it is in L1.
  thread_local std::vector<std::int32_t> index_buffer;
  if (index_buffer.size() < static_cast<std::size_t>(n)) index_buffer.resize(n);
  std::int32_t* const index = index_buffer.data();
  std::uint8_t* const gray_row = out.gray;
  std::uint8_t* const dop_row = out.dop;
  std::uint8_t* const aop_row = out.aop;
  FlagCounts counts;
  const Thresholds thr{_mm_set1_epi16(static_cast<short>(p.sat_raw - 1)),
                       _mm_set1_epi16(static_cast<short>(p.dark_sum_u8))};
  for (int x = 0; x < n; x += 16) {
    __m128i gray_a, dop_a, gray_b, dop_b;
    block8(layout, r0 + 2 * x, r1 + 2 * x, p, thr, counts, gray_a, dop_a, index + x);
    block8(layout, r0 + 2 * x + 16, r1 + 2 * x + 16, p, thr, counts, gray_b, dop_b, index + x + 8);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(gray_row + x), _mm_packus_epi16(gray_a, gray_b));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dop_row + x), _mm_packus_epi16(dop_a, dop_b));
  }
  stats.saturated += horizontal_sum_i16(counts.saturated);
  stats.dark += horizontal_sum_i16(counts.dark);

  const std::uint8_t* const table = aop_table();
#pragma GCC unroll 8
  for (int x = 0; x < n; ++x) aop_row[x] = table[index[x]];

  for (int x = 0; x < n; x += 16) {
    const __m128i gray = _mm_loadu_si128(reinterpret_cast<const __m128i*>(gray_row + x));
    const __m128i dop = _mm_loadu_si128(reinterpret_cast<const __m128i*>(dop_row + x));
    const __m128i aop = _mm_loadu_si128(reinterpret_cast<const __m128i*>(aop_row + x));
    store_rgb48(out.rgb + 3 * x, dop, gray, aop);
  }
  return n;
}

}  // namespace

int convert_row_u8_simd(const std::uint8_t* r0, const std::uint8_t* r1, int width_sp,
                        const KernelParams& p, const RowOut& out, PolarizationStats& stats) {
  if (p.pos == std::array<int, 4>{3, 1, 0, 2}) {
    return convert_row(Imx250mzrLayout{}, r0, r1, width_sp, p, out, stats);
  }
  return convert_row(GenericLayout{}, r0, r1, width_sp, p, out, stats);
}

#else

int convert_row_u8_simd(const std::uint8_t*, const std::uint8_t*, int, const KernelParams&,
                        const RowOut&, PolarizationStats&) {
  return 0;
}

#endif

}  // namespace lpvimo::polarization_detail
