// lpvimo_magzones: where the estimator's magnetometer gates said no, on a simulated dataset.
//   lpvimo_magzones --dataset DIR --decisions OUT/magnetometer.csv [--inside-uT 1]
// Rebuilds the scene's world from DIR/scene_stats.yaml, takes the magnetometer's position at
// each evaluated reading from the ground truth and the calibration's extrinsic, and splits the
// verdicts of lpvimo_run's magnetometer.csv into readings inside a disturbance zone (the zones'
// extra field |ΔB| at the sensor above --inside-uT) and outside, and the strongly disturbed ones
// (above --strong-uT) among the inside ones.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/eval/pose_trajectory.hpp"
#include "lpvimo/io/config_reader.hpp"
#include "lpvimo/io/csv_table.hpp"
#include "lpvimo/io/dataset_calib.hpp"
#include "lpvimo/io/trajectory_io.hpp"
#include "lpvimo/sim/scenes.hpp"

namespace {

struct Counts {
  std::size_t readings = 0, accepted = 0, norm = 0, dip = 0, heading = 0;
  void add(bool accepted_, bool norm_ok, bool dip_ok, bool heading_ok) {
    ++readings;
    accepted += accepted_;
    norm += !norm_ok;
    dip += !dip_ok;
    heading += !heading_ok;
  }
  void print(const char* name) const {
    std::printf(
        "%-8s readings %6zu  accepted %6zu  rejected by norm %6zu  dip %6zu  heading %6zu\n", name,
        readings, accepted, norm, dip, heading);
  }
};

// Index of the ground-truth pose nearest to t (stamps ascending).
std::size_t nearest(const lpvimo::PoseTrajectory& gt, lpvimo::TimeNs t) {
  const auto it = std::lower_bound(gt.t_ns.begin(), gt.t_ns.end(), t);
  std::size_t i = static_cast<std::size_t>(it - gt.t_ns.begin());
  if (i == gt.size()) return i - 1;
  if (i > 0 && t - gt.t_ns[i - 1] < gt.t_ns[i] - t) --i;
  return i;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Magnetometer gate verdicts inside and outside the simulator's disturbance zones"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string dataset, decisions;
  double inside_uT = 1.0, strong_uT = 8.0;
  app.add_option("--dataset", dataset, "simulated dataset folder (lpvimo_sim --out)")->required();
  app.add_option("--decisions", decisions, "magnetometer.csv written by lpvimo_run")->required();
  app.add_option("--inside-uT", inside_uT, "|dB| at the sensor above which a reading is inside")
      ->check(CLI::PositiveNumber);
  app.add_option("--strong-uT", strong_uT,
                 "|dB| above which an inside reading is strongly disturbed")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const lpvimo::ConfigReader stats =
        lpvimo::ConfigReader::from_file(dataset + "/scene_stats.yaml");
    std::string scene;
    stats.require("scene", scene);
    if (scene.size() != 1) throw lpvimo::InputError(stats.where("scene") + ": not a scene id");
    const lpvimo::Scene world_scene = lpvimo::make_scene(scene[0]);
    const lpvimo::DatasetCalib calib =
        lpvimo::DatasetCalib::load(lpvimo::ConfigReader::from_file(dataset + "/calib.yaml"));
    if (!calib.mag) throw lpvimo::InputError(dataset + "/calib.yaml has no mag0 sensor");
    const lpvimo::PoseTrajectory gt =
        lpvimo::read_trajectory(dataset + "/state_groundtruth_estimate0/data.csv");
    if (!gt.has_stamps() || gt.empty()) throw lpvimo::InputError("ground truth without stamps");

    const lpvimo::CsvTable t = lpvimo::CsvTable::read(decisions);
    t.require_cols({8});
    t.require_increasing_stamps();
    Counts inside, outside, strong;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const lpvimo::TimeNs stamp = t.stamp(r);
      const std::size_t i = nearest(gt, stamp);
      const Eigen::Vector3d p_w_m =
          gt.rotation(i) * calib.mag->base.T_b_s.translation() + gt.position(i);
      const double dB_uT = world_scene.world.disturbance_uT(p_w_m).norm();
      const bool ok[4] = {t.number(r, 1) != 0, t.number(r, 2) != 0, t.number(r, 3) != 0,
                          t.number(r, 4) != 0};
      (dB_uT > inside_uT ? inside : outside).add(ok[0], ok[1], ok[2], ok[3]);
      if (dB_uT > strong_uT) strong.add(ok[0], ok[1], ok[2], ok[3]);
    }
    std::printf("scene %s, %zu evaluated readings, inside = |dB| > %.2f uT at the sensor\n",
                scene.c_str(), t.rows(), inside_uT);
    inside.print("inside");
    outside.print("outside");
    strong.print("strong");
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::fprintf(stderr, "lpvimo_magzones: %s\n", e.what());
    return 1;
  }
  return 0;
}
