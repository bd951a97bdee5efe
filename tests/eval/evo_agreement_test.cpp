// lpvimo's APE and RPE reproduce evo's stored results for KITTI 00 (../shared/data/evo/res_files:
// stats.json of orb_ape, sptam_ape, orb_rpe, sptam_rpe) to 1e-9 relative.
#include <gtest/gtest.h>

#include <string>

#include "lpvimo/eval/align.hpp"
#include "lpvimo/eval/associate.hpp"
#include "lpvimo/eval/metrics.hpp"
#include "lpvimo/io/trajectory_io.hpp"
#include "test_data.hpp"

namespace lpvimo {
namespace {

struct EvoCase {
  const char* estimate;
  double ape_se3_rmse;  // evo_ape kitti gt est -a (translation part)
  double ape_se3_mean;  // same result's mean, max (and count) as cross-checks
  double ape_se3_max;
  double rpe_10m_rmse;  // evo_rpe kitti gt est --delta 10 --delta_unit m (not aligned)
  double rpe_10m_sse;
};

// Numbers copied from evo's stats.json files (res_files/{orb,sptam}_{ape,rpe}.zip).
const EvoCase kCases[] = {
    {"evo/KITTI_00_ORB.txt", 1.3034497145650266, 1.1569971285389768, 3.587949120678954,
     0.22626134329310163, 18.07155100048597},
    {"evo/KITTI_00_SPTAM.txt", 3.738487907582613, 3.4909766330848684, 7.7689774065713175,
     0.27607109043606004, 27.05641267596711},
};

constexpr double kRelTol = 1e-9;

void expect_relative(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, kRelTol * std::abs(expected)) << what;
}

class EvoAgreement : public ::testing::TestWithParam<EvoCase> {};

TEST_P(EvoAgreement, ApeSe3TranslationMatchesEvo) {
  LPVIMO_REQUIRE_DATA(gt_path, "evo/KITTI_00_gt.txt");
  LPVIMO_REQUIRE_DATA(est_path, GetParam().estimate);
  const Association a = associate(read_trajectory(gt_path), read_trajectory(est_path));
  ASSERT_EQ(a.ref.size(), 4541u);
  const PoseTrajectory aligned = apply_alignment(align(a.ref, a.est, AlignMode::kSe3), a.est);
  const ApeResult ape = compute_ape(a.ref, aligned);
  expect_relative(ape.translation.rmse, GetParam().ape_se3_rmse, "rmse");
  expect_relative(ape.translation.mean, GetParam().ape_se3_mean, "mean");
  expect_relative(ape.translation.max, GetParam().ape_se3_max, "max");
}

TEST_P(EvoAgreement, Rpe10mTranslationMatchesEvo) {
  LPVIMO_REQUIRE_DATA(gt_path, "evo/KITTI_00_gt.txt");
  LPVIMO_REQUIRE_DATA(est_path, GetParam().estimate);
  const Association a = associate(read_trajectory(gt_path), read_trajectory(est_path));
  RpeOptions options;
  options.delta = 10.0;
  options.unit = RpeUnit::kMeters;
  options.pairs_from = RpePairsFrom::kEstimate;
  const RpeResult rpe = compute_rpe(a.ref, a.est, options);
  expect_relative(rpe.translation.rmse, GetParam().rpe_10m_rmse, "rmse");
  expect_relative(rpe.translation.sse, GetParam().rpe_10m_sse, "sse");
}

// Named by the estimate (ORB, SPTAM), and printed by its file: gtest's default printed the
// struct's bytes, which ctest's test names then carried.
void PrintTo(const EvoCase& c, std::ostream* os) { *os << c.estimate; }
std::string case_name(const ::testing::TestParamInfo<EvoCase>& info) {
  const std::string path = info.param.estimate;
  const std::size_t begin = path.rfind('_') + 1;
  return path.substr(begin, path.rfind('.') - begin);
}

INSTANTIATE_TEST_SUITE_P(Kitti00, EvoAgreement, ::testing::ValuesIn(kCases), case_name);

}  // namespace
}  // namespace lpvimo
