#include "lpvimo/core/nav_state.hpp"

#include <cmath>

#include "lpvimo/core/so3.hpp"

namespace lpvimo {

NavState NavState::boxplus(const Vector15d& delta) const {
  NavState out = *this;
  out.p_w_b += delta.segment<3>(0);
  out.q_w_b = (q_w_b * quat_exp(delta.segment<3>(3))).normalized();
  out.v_w += delta.segment<3>(6);
  out.b_a += delta.segment<3>(9);
  out.b_g += delta.segment<3>(12);
  return out;
}

Vector15d NavState::boxminus(const NavState& a, const NavState& b) {
  Vector15d d;
  d.segment<3>(0) = a.p_w_b - b.p_w_b;
  d.segment<3>(3) = quat_log(b.q_w_b.conjugate() * a.q_w_b);
  d.segment<3>(6) = a.v_w - b.v_w;
  d.segment<3>(9) = a.b_a - b.b_a;
  d.segment<3>(12) = a.b_g - b.b_g;
  return d;
}

bool NavState::is_valid() const {
  return q_w_b.coeffs().allFinite() && std::abs(q_w_b.norm() - 1.0) < 1e-6 && p_w_b.allFinite() &&
         v_w.allFinite() && b_a.allFinite() && b_g.allFinite();
}

}  // namespace lpvimo
