// PNG plots are written at the requested size with every series drawn; the JSON and the table
// carry the statistics at full precision.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "lpvimo/core/error.hpp"
#include "lpvimo/eval/metrics.hpp"
#include "lpvimo/eval/plot.hpp"
#include "lpvimo/eval/report.hpp"
#include "test_trajectories.hpp"

namespace lpvimo {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

/// Pixels of `image` within ±12 of a BGR colour.
int count_color(const cv::Mat& image, const cv::Vec3b& color) {
  int n = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      if (std::abs(p[0] - color[0]) < 12 && std::abs(p[1] - color[1]) < 12 &&
          std::abs(p[2] - color[2]) < 12) {
        ++n;
      }
    }
  }
  return n;
}

const cv::Vec3b kBlue(180, 119, 31);    // first estimate (tab10 blue, BGR)
const cv::Vec3b kOrange(14, 127, 255);  // second estimate

TEST(Plots, TopViewAndApeCurvesAreWrittenAtSizeWithEverySeries) {
  const PoseTrajectory ref = test::random_walk(200, 21);
  PoseTrajectory a = test::transformed(ref, Eigen::Matrix3d::Identity(), {3, 0, 0});
  PoseTrajectory b = test::transformed(ref, Eigen::Matrix3d::Identity(), {0, -3, 0});
  a.name = "A";
  b.name = "B";
  const std::string top = ::testing::TempDir() + "lpvimo_top.png";
  write_top_view_png(top, ref, {a, b}, PlotPlane::kAuto, "title");
  const cv::Mat image = cv::imread(top, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1200);
  EXPECT_EQ(image.rows, 900);
  EXPECT_GT(count_color(image, kBlue), 500);
  EXPECT_GT(count_color(image, kOrange), 500);
  EXPECT_LT(std::filesystem::file_size(top), 300u * 1024u);

  std::vector<ApeCurve> curves(2);
  for (std::size_t k = 0; k < 2; ++k) {
    const ApeResult ape = compute_ape(ref, k ? b : a);
    curves[k].name = k ? "B" : "A";
    curves[k].time = ref.time_axis();
    curves[k].error_xyz_m = ape.translation_xyz_m;
  }
  const std::string errors = ::testing::TempDir() + "lpvimo_ape.png";
  write_ape_png(errors, curves, "time [s]", "", {1000, 800});
  const cv::Mat e = cv::imread(errors, cv::IMREAD_COLOR);
  EXPECT_EQ(e.cols, 1000);
  EXPECT_EQ(e.rows, 800);
  EXPECT_GT(count_color(e, kBlue), 1000);
  EXPECT_GT(count_color(e, kOrange), 1000);

  EXPECT_THROW(write_top_view_png(::testing::TempDir() + "no/such/dir/x.png", ref, {a}),
               InputError);
  EXPECT_THROW(write_ape_png(errors, curves, "t", "", {100, 100}), InputError);
  EXPECT_EQ(parse_plot_plane("xz"), PlotPlane::kXZ);
  EXPECT_THROW(parse_plot_plane("top"), ConfigError);
}

TEST(Report, JsonAndTableCarryFullPrecision) {
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(1.3034497145650266), "1.3034497145650266");
  EvalReport report;
  report.ref_path = "gt \"quoted\".txt";
  EstimateReport e;
  e.name = "ORB";
  const PoseTrajectory ref = test::random_walk(20, 22);
  const PoseTrajectory est = test::transformed(ref, Eigen::Matrix3d::Identity(), {0.1, 0, 0});
  e.ape = compute_ape(ref, est);
  e.rpe = compute_rpe(ref, est, {});
  report.estimates.push_back(e);
  const std::string json = to_json(report);
  EXPECT_THAT(json, HasSubstr("\"reference\": \"gt \\\"quoted\\\".txt\""));
  EXPECT_THAT(json, HasSubstr("\"rmse\": " + format_double(e.ape.translation.rmse)));
  EXPECT_THAT(json, HasSubstr("\"count\": 20"));
  EXPECT_THAT(format_table(report, 0), HasSubstr(format_double(e.ape.translation.rmse)));
  EXPECT_THAT(format_table(report, 3), HasSubstr("APE translation [m]     0.1 "));
  EXPECT_THAT(json, HasSubstr("\"ape_translation_axis_rmse_m\": [" +
                              format_double(e.ape.translation_axis_rmse_m.x()) + ", 0, 0]"));
  EXPECT_THAT(format_table(report, 3), HasSubstr("per axis [m]: x 0.1, y 0, z 0"));
  // The alignment's rotation is reported as tilt and yaw.
  report.align = AlignMode::kOrigin;
  report.estimates[0].alignment.R =
      Eigen::AngleAxisd(0.0057, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_THAT(format_table(report, 0), HasSubstr("alignment rotation: tilt 5.7 mrad, yaw 0 mrad"));
  report.align = AlignMode::kNone;
  EXPECT_THAT(format_table(report, 0), Not(HasSubstr("alignment rotation")));
}

}  // namespace
}  // namespace lpvimo
