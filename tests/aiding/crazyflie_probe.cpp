// Development probe (not a test): runs the Estimator over one Crazyflie flight and prints the
// ATE next to the dead-reckoning baselines; optionally writes the per-state estimate (position,
// velocity, biases) next to the mocap as CSV.
//   crazyflie_probe FLIGHT CONFIG [STATES.csv]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>

#include "crazyflie_run.hpp"
#include "lpvimo/io/dataset_reader.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: crazyflie_probe FLIGHT CONFIG [STATES.csv]\n");
    return 2;
  }
  try {
    using namespace lpvimo;
    const std::string root = argv[1];
    const EstimatorConfig cfg = EstimatorConfig::load_file(argv[2]);
    const test::FlightRun run = test::run_flight(root, cfg);
    const double ate = test::ate_origin_m(root, run.trajectory);
    const double dr_gap = test::ate_origin_m(
        root, test::dead_reckoning(root, cfg.range.offset_m, test::DeadReckoningDt::kGap));
    const double dr_frame = test::ate_origin_m(
        root, test::dead_reckoning(root, cfg.range.offset_m, test::DeadReckoningDt::kFrame));
    const double dr_rescaled = test::ate_origin_m(
        root, test::dead_reckoning(root, cfg.range.offset_m, test::DeadReckoningDt::kRescaled));
    std::printf(
        "%s: ATE %.4f m, dead reckoning %.4f (gap dt) / %.4f (frame dt) / %.4f (rescaled after "
        "dropped frames), reinit %llu, states %zu, last event: %s\n",
        root.c_str(), ate, dr_gap, dr_frame, dr_rescaled,
        static_cast<unsigned long long>(run.health.reinitializations), run.states.size(),
        run.health.last_event.c_str());
    const auto& af = run.health.acc_fault;
    const auto& g = run.health.ground;
    std::printf(
        "  acc fault: tested %zu, in fault %zu, onsets %zu, max T %.1f, first onset %.2f s; "
        "height: fused %zu, held %zu, discarded %zu, re-anchors %zu\n",
        af.tested, af.in_fault, af.onsets, af.max_statistic,
        af.first_onset_ns ? ns_to_s(af.first_onset_ns - run.states.front().t_ns) : -1.0, g.fused,
        g.held, g.discarded, g.reanchors);
    if (argc > 3) {
      const DatasetReader reader(root);
      const auto& gt = reader.ground_truth();
      std::ofstream out(argv[3]);
      out << "t,px,py,pz,gx,gy,gz,yaw_err_deg,tilt_err_deg,vx,vy,vz,gvx,gvy,gvz,bax,bay,baz,bgx,"
             "bgy,bgz\n";
      std::size_t j = 0;
      const NavState& s0 = run.states.front();
      while (j + 1 < gt.size() && gt[j].state.t_ns < s0.t_ns) ++j;
      const SE3 T_align = gt[j].state.T_w_b() * s0.T_w_b().inverse();
      for (const NavState& s : run.states) {
        while (j + 1 < gt.size() && gt[j].state.t_ns < s.t_ns) ++j;
        std::size_t jm = j, jp = j;
        while (jm > 0 && gt[jm].state.t_ns > s.t_ns - s_to_ns(0.05)) --jm;
        while (jp + 1 < gt.size() && gt[jp].state.t_ns < s.t_ns + s_to_ns(0.05)) ++jp;
        const Eigen::Vector3d gv = (gt[jp].state.p_w_b - gt[jm].state.p_w_b) /
                                   ns_to_s(gt[jp].state.t_ns - gt[jm].state.t_ns);
        const SE3 T = T_align * s.T_w_b();
        const Eigen::Vector3d v = T_align.rotation() * s.v_w;
        const Eigen::Matrix3d dR = gt[j].state.R_w_b().transpose() * T.rotation();
        const double yaw_err = std::atan2(dR(1, 0), dR(0, 0)) * 180.0 / M_PI;
        // Tilt error: angle between the estimated and the true body z axes.
        const double tilt_err = std::acos(std::clamp(dR(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
        const Eigen::Vector3d& p = T.translation();
        const Eigen::Vector3d& g = gt[j].state.p_w_b;
        char line[512];
        std::snprintf(
            line, sizeof line,
            "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.2f,%.2f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
            "%.3f,%.3f,%.5f,%.5f,%.5f\n",
            ns_to_s(s.t_ns - s0.t_ns), p.x(), p.y(), p.z(), g.x(), g.y(), g.z(), yaw_err, tilt_err,
            v.x(), v.y(), v.z(), gv.x(), gv.y(), gv.z(), s.b_a.x(), s.b_a.y(), s.b_a.z(), s.b_g.x(),
            s.b_g.y(), s.b_g.z());
        out << line;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crazyflie_probe: %s\n", e.what());
    return 1;
  }
  return 0;
}
