#include "lpvimo/sim/surface_panel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/polarization_camera.hpp"

namespace lpvimo {
namespace {

// A uniform coated floor laid in 1 m panels (tilt up to tilt_deg, index 1.5 ± index_spread) and
// one panelled box; no panels when index_spread and tilt_deg are 0.
World panelled_world(double tilt_deg, double index_spread) {
  const bool panels = tilt_deg > 0 || index_spread > 0;
  World w;
  Material m;
  m.albedo = 0.35;
  m.specular = 0.15;
  m.refractive_index = 1.5;
  if (panels) {
    m.panel_size_m = 1.0;
    m.panel_tilt_rad = tilt_deg * M_PI / 180.0;
    m.panel_index_spread = index_spread;
  }
  w.materials = {m};
  Primitive box;
  box.center = Eigen::Vector3d(0, 20, 1.5);
  box.half_extent = Eigen::Vector3d(3, 0.5, 1.5);
  box.yaw_rad = 0.3;
  w.primitives.push_back(box);
  w.finalize();
  return w;
}

TEST(SurfacePanel, FixedOnTheSurfaceWithinTheLayingTolerances) {
  const World w = panelled_world(0.5, 0.1);
  const double tilt = w.materials[0].panel_tilt_rad;
  int joints = 0;
  for (const Eigen::Vector3d& target :
       {Eigen::Vector3d(0.3, 4.6, 0.0), Eigen::Vector3d(-2.2, 7.1, 0.0),
        // on the box's face towards −y (its own −y face after the yaw)
        Eigen::Vector3d(w.primitives[0].center +
                        w.primitives[0].R_w_p * Eigen::Vector3d(1.3, -0.5, 0.4))}) {
    // The same surface point seen from two places is on the same panel.
    RayHit h1, h2;
    const Eigen::Vector3d o1(0, 0, 1.2), o2(1.5, 2.0, 0.8);
    ASSERT_TRUE(w.cast(o1, (target - o1).normalized(), 100, 0, h1));
    ASSERT_TRUE(w.cast(o2, (target - o2).normalized(), 100, 0, h2));
    ASSERT_LT((h1.point - target).norm(), 1e-6);
    ASSERT_LT((h2.point - target).norm(), 1e-6);
    const SurfacePanel p1 = surface_panel(w, h1, 0), p2 = surface_panel(w, h2, 0);
    EXPECT_EQ(p1.id, p2.id);
    EXPECT_LT((p1.normal_w - p2.normal_w).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(p1.refractive_index, p2.refractive_index);
    // Within the tolerances: tilt ≤ atan(√2·tan 0.5°) from the geometric normal, |Δη| ≤ 0.1.
    EXPECT_LE(std::acos(std::min(1.0, p1.normal_w.dot(h1.normal))),
              std::atan(std::sqrt(2.0) * std::tan(tilt)) + 1e-12);
    EXPECT_LE(std::abs(p1.refractive_index - 1.5), 0.1);
    // 1.1 m along a panel axis of the face (x), across a joint, the panel changes.
    const Eigen::Vector3d t =
        h1.primitive < 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d(w.primitives[0].R_w_p.col(0));
    for (double step : {1.0, -1.0}) {
      RayHit h3;
      const Eigen::Vector3d q = target + step * 1.1 * t;
      ASSERT_TRUE(w.cast(o1, (q - o1).normalized(), 100, 0, h3));
      joints += surface_panel(w, h3, 0).id != p1.id ? 1 : 0;
    }
  }
  EXPECT_EQ(joints, 6);  // 1.1 m always crosses a joint of 1 m panels
}

// The noise-free render of the panelled floor seen from camera pose T_w_c, sampled at world
// points on the ground (superpixel of each point's projection).
struct Sample {
  double s0, dop, aop;
};
std::vector<Sample> sample(const World& w, const SE3& T_w_c,
                           const std::vector<Eigen::Vector3d>& p_w, PolarizationRender& r) {
  PolarizationCameraConfig cfg;
  cfg.noise = false;
  const PolarizationCamera cam(cfg);
  std::mt19937_64 rng(1);
  cam.capture(w, T_w_c, 0.0, rng, &r);
  const double f = cfg.fx(), cx = 0.5 * cfg.width - 0.5, cy = 0.5 * cfg.height - 0.5;
  std::vector<Sample> out;
  for (const Eigen::Vector3d& p : p_w) {
    const Eigen::Vector3d c = T_w_c.inverse() * p;
    const int i = static_cast<int>(std::lround((f * c.x() / c.z() + cx - 0.5) / 2));
    const int j = static_cast<int>(std::lround((f * c.y() / c.z() + cy - 0.5) / 2));
    EXPECT_TRUE(c.z() > 0 && i >= 0 && j >= 0 && i < r.s0.width && j < r.s0.height);
    out.push_back({r.s0.at(i, j), r.dop.at(i, j), r.aop.at(i, j)});
  }
  return out;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(PolarizationCamera, PanelJointsShowInPolarizationNotInIntensityAndStayOnTheSurface) {
  // Camera 1.05 m above the floor looking along +y, 20° down; the second view 0.25 m further
  // and turned 3° (one frame of a walking rig is ≈ 0.12 m).
  const auto pose = [](double y, double yaw) {
    Eigen::Matrix3d R_w_c;  // camera x = w x, y = −w z, z = w y
    R_w_c << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    return SE3(rotation_from_rpy(0, 0, yaw) * R_w_c * rotation_from_rpy(-20 * M_PI / 180, 0, 0),
               Eigen::Vector3d(0, y, 1.05));
  };
  // Pairs of points 0.2 m on either side of the joints x = k between panels, 3-8 m ahead.
  std::vector<Eigen::Vector3d> pts;
  for (int k = -2; k <= 2; ++k) {
    for (double y = 3.5; y <= 8.0; y += 0.5) {
      pts.emplace_back(k - 0.2, y + 0.3, 0);
      pts.emplace_back(k + 0.2, y + 0.3, 0);
    }
  }
  PolarizationRender r;
  // The scenes' court floor: index 1.5 ± 0.1, no tilt.
  const World panelled = panelled_world(0.0, 0.1), plain = panelled_world(0.0, 0.0);
  const std::vector<Sample> a = sample(panelled, pose(0, 0), pts, r);
  const std::vector<Sample> b = sample(panelled, pose(0.25, 0.05), pts, r);
  const std::vector<Sample> c = sample(plain, pose(0, 0), pts, r);
  std::vector<double> joint_dop, joint_s0, plain_dop, views_dop;
  for (std::size_t i = 0; i + 1 < pts.size(); i += 2) {
    joint_dop.push_back(std::abs(a[i].dop - a[i + 1].dop));
    joint_s0.push_back(std::abs(a[i].s0 / a[i + 1].s0 - 1));
    plain_dop.push_back(std::abs(c[i].dop - c[i + 1].dop));
    // The step at the joint, seen from the second view: fixed on the surface.
    views_dop.push_back(std::abs((a[i].dop - a[i + 1].dop) - (b[i].dop - b[i + 1].dop)));
  }
  // At a joint the DoP steps by about the camera's DoP noise of one superpixel (≈ 0.013 at this
  // brightness, S0 ≈ 160 DN), the intensity by much less than its shot noise (0.9 %) and the
  // albedo texture of the scenes' low-texture materials (±1.2-1.5 %): measured 0.016 and 0.32 %
  // (medians), 1.35 % at most (grazing views, where the index changes the sky reflection).
  EXPECT_GT(median(joint_dop), 0.012);
  EXPECT_GT(median(joint_dop), 10 * median(plain_dop));
  EXPECT_LT(median(joint_s0), 0.006);
  EXPECT_LT(*std::max_element(joint_s0.begin(), joint_s0.end()), 0.02);
  EXPECT_GT(median(joint_dop), 3 * median(joint_s0));
  // The same steps from the second view.
  EXPECT_LT(median(views_dop), 0.25 * median(joint_dop));
  std::printf(
      "joint DoP step median %.4f (plain %.4f), S0 step median %.4f max %.4f, change "
      "between views %.4f\n",
      median(joint_dop), median(plain_dop), median(joint_s0),
      *std::max_element(joint_s0.begin(), joint_s0.end()), median(views_dop));
}

}  // namespace
}  // namespace lpvimo
