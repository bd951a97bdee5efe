#include "lpvimo/core/nav_state.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {
namespace {

TEST(NavState, BoxplusAndBoxminusAreInverse) {
  NavState s;
  s.q_w_b = quat_exp(Eigen::Vector3d(0.3, -0.1, 1.2));
  s.p_w_b = {1, 2, 3};
  s.v_w = {0.5, -0.5, 0.1};
  s.b_a = {0.01, 0.02, -0.03};
  s.b_g = {1e-3, -2e-3, 3e-3};
  Vector15d d;
  for (int i = 0; i < 15; ++i) d(i) = 0.01 * (i + 1) * (i % 2 ? -1 : 1);
  const NavState t = s.boxplus(d);
  EXPECT_LT((NavState::boxminus(t, s) - d).norm(), 1e-12);
  // The rotation part is a right perturbation: R_t = R_s·Exp(δθ).
  EXPECT_TRUE(t.R_w_b().isApprox(s.R_w_b() * so3_exp(d.segment<3>(3)), 1e-12));
  EXPECT_TRUE(t.is_valid());
}

TEST(NavState, InvalidWhenNotFinite) {
  NavState s;
  EXPECT_TRUE(s.is_valid());
  s.v_w.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.is_valid());
}

TEST(Time, NanosecondRoundTrip) {
  EXPECT_EQ(s_to_ns(1.5), 1'500'000'000);
  EXPECT_EQ(s_to_ns(ns_to_s(123'456'789)), 123'456'789);
  EXPECT_EQ(s_to_ns(-0.25), -250'000'000);
  // Absolute epoch stamps do not survive a double round trip (53-bit mantissa): this is why
  // interfaces carry int64_t nanoseconds and the math works on differences.
  EXPECT_NE(s_to_ns(ns_to_s(1403715273262142977)), 1403715273262142977);
}

}  // namespace
}  // namespace lpvimo
