// Internal: certified sign of a polynomial on [0, 1] by Bernstein subdivision.
//
// p(t) = Σ c_j·t^j of degree n is Σ b_i·B_i,n(t) in the Bernstein basis B_i,n =
// C(n,i)·t^i·(1−t)^(n−i) with b_i = Σ_{j≤i} C(i,j)/C(n,j)·c_j. The B_i,n are ≥ 0 and sum to 1, so
// min b_i ≤ p(t) on [0, 1] (all b_i > 0 ⇒ p > 0), and b_0 = p(0), b_n = p(1). De Casteljau at ½
// gives the Bernstein coefficients of each half; they converge to p's values as the halves shrink,
// so a polynomial that is positive on [0, 1] is certified after finitely many halvings.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

namespace lpvimo::vision_detail {

namespace positive_detail {

template <std::size_t N>
bool bernstein_positive(const std::array<double, N>& b, int depth) {
  if (!(b.front() > 0.0 && b.back() > 0.0)) return false;  // p(0) or p(1) ≤ 0 (or NaN)
  if (*std::min_element(b.begin(), b.end()) > 0.0) return true;
  if (depth == 0) return false;  // within 2^-depth of a zero: not certified positive
  // De Casteljau at ½: the left half's coefficients are the first entries of each level, the
  // right half's the last ones.
  std::array<double, N> left{}, right{}, w = b;
  for (std::size_t level = 0; level < N; ++level) {
    left[level] = w[0];
    right[N - 1 - level] = w[N - 1 - level];
    for (std::size_t i = 0; i + 1 < N - level; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
  }
  return bernstein_positive(left, depth - 1) && bernstein_positive(right, depth - 1);
}

}  // namespace positive_detail

/// Whether p(t) = Σ c[j]·t^j > 0 for every t ∈ [0, 1]. False when p has a zero there or comes
/// within 2^-max_halvings (in t) of one without being certified positive.
template <std::size_t N>
bool positive_on_unit_interval(const std::array<double, N>& c, int max_halvings = 20) {
  static_assert(N >= 1);
  constexpr std::size_t n = N - 1;  // degree
  // C(k, j) for k ≤ n by Pascal's triangle.
  std::array<std::array<double, N>, N> binom{};
  for (std::size_t k = 0; k < N; ++k) {
    binom[k][0] = binom[k][k] = 1.0;
    for (std::size_t j = 1; j < k; ++j) binom[k][j] = binom[k - 1][j - 1] + binom[k - 1][j];
  }
  std::array<double, N> b{};
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j <= i; ++j) b[i] += binom[i][j] / binom[n][j] * c[j];
  }
  return positive_detail::bernstein_positive(b, max_halvings);
}

}  // namespace lpvimo::vision_detail
