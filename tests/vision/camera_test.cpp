#include <gtest/gtest.h>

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
