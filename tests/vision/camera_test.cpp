#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/vision/pinhole_radtan_camera.hpp"
#include "numeric_diff.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

PinholeRadtanCamera euroc_cam0() {
  PinholeRadtanCamera c;
  c.width = 752;
  c.height = 480;
  c.fx = 458.654;
  c.fy = 457.296;
  c.cx = 367.215;
  c.cy = 248.375;
  c.k1 = -0.28340811;
  c.k2 = 0.07395907;
  c.p1 = 0.00019359;
  c.p2 = 1.76187114e-05;
  return c;
}

TEST(PinholeRadtanCamera, DistortionJacobianMatchesNumeric) {
  PinholeRadtanCamera c = euroc_cam0();
  c.p1 = 0.01;  // make the tangential terms visible
  c.p2 = -0.02;
  for (const Eigen::Vector2d& xy :
       {Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(-0.6, 0.4), Eigen::Vector2d(0.01, 0.7)}) {
    Eigen::Matrix2d J;
    c.distort(xy, &J);
    const Eigen::MatrixXd Jn = test::numeric_jacobian(
        [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return c.distort(xy + d); }, 2);
    EXPECT_LT(test::max_relative_error(J, Jn), 1e-8) << J << "\n" << Jn;
  }
}

TEST(PinholeRadtanCamera, UndistortInvertsProjectAndAgreesWithOpenCv) {
  const PinholeRadtanCamera c = euroc_cam0();
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Vec4d dist(c.k1, c.k2, c.p1, c.p2);
  for (int v = 0; v < c.height; v += 40) {
    for (int u = 0; u < c.width; u += 47) {
      Eigen::Vector2d xy;
      ASSERT_TRUE(c.undistort(Eigen::Vector2d(u, v), xy)) << u << "," << v;
      EXPECT_LT((c.project_normalized(xy) - Eigen::Vector2d(u, v)).norm(), 1e-8);
      // OpenCV's fixed-point iteration is an independent inverse (5 iterations by default,
      // so agree to what it reaches, a few 1e-4 at the corners).
      std::vector<cv::Point2d> in{cv::Point2d(u, v)}, out;
      cv::undistortPoints(in, out, K, dist, cv::noArray(), cv::noArray(),
                          cv::TermCriteria(cv::TermCriteria::COUNT, 100, 0));
      EXPECT_NEAR(out[0].x, xy.x(), 1e-6);
      EXPECT_NEAR(out[0].y, xy.y(), 1e-6);
    }
  }
  EXPECT_LT((c.project(Eigen::Vector3d(0.4, -0.2, 2.0)) -
             c.project_normalized(Eigen::Vector2d(0.2, -0.1)))
                .norm(),
            1e-12);
}

// Pure barrel distortion (p1 = p2 = 0): along a ray the distorted radius is
// ρ(r) = r·(1 + k1·r² + k2·r⁴), ρ'(r) = 1 + 3k1·r² + 5k2·r⁴. The physical branch is r ∈ [0, r_f)
// up to the first zero r_f of ρ' (the fold); ρ_max = ρ(r_f) is the largest distorted radius any
// ray reaches there, so a pixel with |x_d| > ρ_max has no physical preimage.
struct Fold {
  double r2;       // r_f²
  double rho_max;  // ρ(r_f)
};
Fold radial_fold(double k1, double k2) {
  // Smallest positive root u = r² of 1 + 3k1·u + 5k2·u² = 0 (k2 = 0: u = −1/(3k1)).
  const double u = k2 == 0.0 ? -1.0 / (3.0 * k1)
                             : (-3.0 * k1 - std::sqrt(9.0 * k1 * k1 - 20.0 * k2)) / (10.0 * k2);
  return {u, std::sqrt(u) * (1.0 + k1 * u + k2 * u * u)};
}

TEST(PinholeRadtanCamera, UndistortRejectsPixelsBeyondTheDistortionFold) {
  // k2 = 0: r_f² = 1/0.9, ρ_max = (2/3)·r_f = 0.703, while the corners have |x_d| ≈ 0.97. The
  // Gauss-Newton iteration from x_d converges there to the root of the cubic with negative r
  // (radial factor 1 + k1·r² < 0: the ray on the opposite side of the optical axis), which
  // reprojects exactly onto the pixel.
  PinholeRadtanCamera c = euroc_cam0();
  c.k1 = -0.30;
  c.k2 = 0.0;
  c.p1 = c.p2 = 0.0;
  const Fold f = radial_fold(c.k1, c.k2);
  ASSERT_NEAR(f.r2, 1.0 / 0.9, 1e-12);
  auto x_d = [&](const Eigen::Vector2d& uv) {
    return Eigen::Vector2d((uv.x() - c.cx) / c.fx, (uv.y() - c.cy) / c.fy);
  };
  int inside = 0, beyond = 0;
  for (int v = 0; v < c.height; v += 8) {
    for (int u = 0; u < c.width; u += 8) {
      const Eigen::Vector2d uv(u, v);
      const double rd = x_d(uv).norm();
      Eigen::Vector2d xy;
      const bool ok = c.undistort(uv, xy);
      if (rd > f.rho_max) {
        ++beyond;
        EXPECT_FALSE(ok) << u << "," << v << " |x_d| " << rd << " > " << f.rho_max << ": xy "
                         << xy.transpose();
      } else if (rd < 0.9 * f.rho_max) {
        ++inside;
        ASSERT_TRUE(ok) << u << "," << v;
      }
      if (ok) {
        EXPECT_LT(xy.squaredNorm(), f.r2) << u << "," << v;
        EXPECT_LT((c.project_normalized(xy) - uv).norm(), 1e-8) << u << "," << v;
      }
    }
  }
  EXPECT_GT(beyond, 500);  // the corners of the image
  EXPECT_GT(inside, 2000);
  Eigen::Vector2d xy;
  EXPECT_FALSE(c.undistort(Eigen::Vector2d(0, 0), xy)) << xy.transpose();
  ASSERT_TRUE(c.undistort(Eigen::Vector2d(100, 100), xy));  // |x_d| = 0.67 < ρ_max
  EXPECT_LT((c.project_normalized(xy) - Eigen::Vector2d(100, 100)).norm(), 1e-8);
  EXPECT_GT(1.0 + c.k1 * xy.squaredNorm(), 0.0);

  // k2 > 0: ρ' = 1 − 0.9u + 0.2u² has zeros at u = 2 and 2.5, so ρ rises again past the fold and
  // the corner (|x_d| = 0.97 > ρ_max = ρ(√2) = 0.79) has a root on that far branch (u ≈ 4.46),
  // where the radial factor, ρ' and det(∂x_d/∂x) are all positive: a test at the root alone
  // cannot tell it from a physical one.
  c.k2 = 0.04;
  const Fold g = radial_fold(c.k1, c.k2);
  ASSERT_NEAR(g.r2, 2.0, 1e-12);
  ASSERT_GT(x_d(Eigen::Vector2d(0, 0)).norm(), g.rho_max);
  EXPECT_FALSE(c.undistort(Eigen::Vector2d(0, 0), xy)) << xy.transpose();
  EXPECT_FALSE(c.undistort(Eigen::Vector2d(751, 479), xy)) << xy.transpose();
  ASSERT_TRUE(c.undistort(Eigen::Vector2d(100, 100), xy));
  EXPECT_LT(xy.squaredNorm(), g.r2);
  EXPECT_LT((c.project_normalized(xy) - Eigen::Vector2d(100, 100)).norm(), 1e-8);

  // Tangential terms fold a ray by themselves where the radial part is close to folding
  // (9k1² − 20k2 = −0.012 < 0: ρ' > 0 everywhere, its minimum 0.02). The root the iteration finds
  // for the corner lies beyond a sign change of det(∂x_d/∂x) on its ray from the optical axis
  // (checked here by sampling), though the determinant is positive at the root itself.
  c.k1 = -0.47;
  c.k2 = 0.1;
  c.p1 = -0.016;
  c.p2 = -0.015;
  const Eigen::Vector2d corner(751, 0);
  EXPECT_FALSE(c.undistort(corner, xy)) << xy.transpose();
  ASSERT_LT((c.distort(xy) - x_d(corner)).norm(), 1e-10);  // the iterate is a root
  double min_det = 1.0;
  for (int k = 1; k <= 1000; ++k) {
    Eigen::Matrix2d J;
    c.distort(k / 1000.0 * xy, &J);
    min_det = std::min(min_det, J.determinant());
  }
  EXPECT_LT(min_det, 0.0);
  ASSERT_TRUE(c.undistort(Eigen::Vector2d(200, 150), xy));
  EXPECT_LT((c.project_normalized(xy) - Eigen::Vector2d(200, 150)).norm(), 1e-8);
}

TEST(PinholeRadtanCamera, LoadsEurocSensorYaml) {
  LPVIMO_REQUIRE_DATA(path, "euroc_v101/mav0/cam0/sensor.yaml");
  const PinholeRadtanCamera c = PinholeRadtanCamera::load(ConfigReader::from_file(path));
  const PinholeRadtanCamera e = euroc_cam0();
  EXPECT_EQ(c.width, e.width);
  EXPECT_EQ(c.height, e.height);
  EXPECT_DOUBLE_EQ(c.fx, e.fx);
  EXPECT_DOUBLE_EQ(c.cy, e.cy);
  EXPECT_DOUBLE_EQ(c.k1, e.k1);
  EXPECT_DOUBLE_EQ(c.p2, e.p2);
}

TEST(PinholeRadtanCamera, LoadRejectsOtherModels) {
  EXPECT_THROW(
      PinholeRadtanCamera::load(ConfigReader::from_string(
          "camera_model: omni\nresolution: [10, 10]\nintrinsics: [1, 1, 5, 5]\n", "c.yaml")),
      ConfigError);
  EXPECT_THROW(PinholeRadtanCamera::load(ConfigReader::from_string(
                   "resolution: [10, 10]\nintrinsics: [1, 1, 5]\n", "c.yaml")),
               ConfigError);
  EXPECT_THROW(PinholeRadtanCamera::load(ConfigReader::from_string(
                   "resolution: [10, 10]\nintrinsics: [-1, 1, 5, 5]\n", "c.yaml")),
               ConfigError);
}

}  // namespace
}  // namespace lpvimo
