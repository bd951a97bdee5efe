#include "positive_on_unit_interval.hpp"

#include <gtest/gtest.h>

namespace lpvimo::vision_detail {
namespace {

TEST(PositiveOnUnitInterval, CertifiesTheSignOfPolynomialsOnZeroOne) {
  // (t − ½)² + ε = ε + ¼ − t + t²: positive for ε > 0, a zero inside for ε ≤ 0, though the
  // monomial coefficients and the end values are the same sign in both.
  EXPECT_TRUE(positive_on_unit_interval(std::array<double, 3>{0.25 + 1e-4, -1.0, 1.0}));
  EXPECT_FALSE(positive_on_unit_interval(std::array<double, 3>{0.25 - 1e-4, -1.0, 1.0}));
  EXPECT_FALSE(positive_on_unit_interval(std::array<double, 3>{0.25, -1.0, 1.0}));
  // 1 − 2t has its zero at ½; 1 − t at the end point 1 (not positive on [0, 1]); 1 − t/1.01 not.
  EXPECT_FALSE(positive_on_unit_interval(std::array<double, 2>{1.0, -2.0}));
  EXPECT_FALSE(positive_on_unit_interval(std::array<double, 2>{1.0, -1.0}));
  EXPECT_TRUE(positive_on_unit_interval(std::array<double, 2>{1.0, -1.0 / 1.01}));
  // Degree 8 with all but the constant Bernstein coefficient of mixed sign: 1 − 3.9t² + 4t⁴
  // = (2t² − 0.975)² + 0.049375 > 0, while 1 − 4.1t² + 4t⁴ = (2t² − 1.025)² − 0.050625 has
  // zeros at t² = (1.025 ± 0.225)/2.
  EXPECT_TRUE(positive_on_unit_interval(std::array<double, 9>{1.0, 0, -3.9, 0, 4.0, 0, 0, 0, 0}));
  EXPECT_FALSE(positive_on_unit_interval(std::array<double, 9>{1.0, 0, -4.1, 0, 4.0, 0, 0, 0, 0}));
  EXPECT_TRUE(positive_on_unit_interval(std::array<double, 1>{2.0}));
  EXPECT_FALSE(positive_on_unit_interval(std::array<double, 1>{0.0}));
}

}  // namespace
}  // namespace lpvimo::vision_detail
