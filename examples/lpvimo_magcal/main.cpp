// lpvimo_magcal: hard- and soft-iron calibration of a magnetometer from a rotation sequence.
//   lpvimo_magcal --csv mag0/data.csv [--field-uT 53.0]
// Reads a mag0/data.csv (stamp [ns], m_x, m_y, m_z [µT]; docs/dataset-format.md), fits the
// ellipsoid (docs/factors.md §2) and prints the calib.yaml lines and the fit quality.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cstdio>
#include <exception>
#include <vector>

#include "lpvimo/aiding/ellipsoid_fit.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/io/csv_table.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Magnetometer hard/soft-iron calibration from a rotation sequence"};
  app.option_defaults()->always_capture_default();  // --help shows each default
  std::string csv;
  double field_uT = 0.0;
  app.add_option("--csv", csv, "mag0/data.csv: stamp [ns], m_x, m_y, m_z [uT]")->required();
  app.add_option("--field-uT", field_uT,
                 "Earth field magnitude [uT]; 0 = unknown (det S = 1, F reported)");
  CLI11_PARSE(app, argc, argv);
  try {
    const lpvimo::CsvTable t = lpvimo::CsvTable::read(csv);
    t.require_cols({4});
    t.require_increasing_stamps();  // a stamp column that is not one is not this file
    std::vector<Eigen::Vector3d> raw;
    raw.reserve(t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) {
      raw.emplace_back(t.number(r, 1), t.number(r, 2), t.number(r, 3));
    }
    const lpvimo::EllipsoidFit fit = lpvimo::fit_ellipsoid(raw, field_uT);
    const Eigen::Vector3d& h = fit.hard_iron_uT;
    const Eigen::Matrix3d& S = fit.soft_iron;
    std::printf("# lpvimo_magcal: %zu readings from %s\n", fit.samples, csv.c_str());
    std::printf("# | |S^-1(m-h)| - F |: rms %.4f uT, max %.4f uT; normal-equation condition %.3g\n",
                fit.norm_rms_uT, fit.norm_max_uT, fit.condition);
    std::printf("# hard-iron sigma %.4f uT (max %.4f), direction coverage %.4f (min %.4f)\n",
                fit.hard_iron_sigma_uT, lpvimo::kEllipsoidMaxHardIronSigmaOfField * fit.field_uT,
                fit.coverage, lpvimo::kEllipsoidMinCoverage);
    std::printf("hard_iron_uT: [%.6f, %.6f, %.6f]\n", h.x(), h.y(), h.z());
    std::printf("soft_iron: [%.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f, %.6f]\n", S(0, 0),
                S(0, 1), S(0, 2), S(1, 0), S(1, 1), S(1, 2), S(2, 0), S(2, 1), S(2, 2));
    std::printf("field_uT: %.4f\n", fit.field_uT);
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::fprintf(stderr, "lpvimo_magcal: %s\n", e.what());
    return 1;
  }
  return 0;
}
