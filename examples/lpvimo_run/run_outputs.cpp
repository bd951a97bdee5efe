#include "run_outputs.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "lpvimo/core/error.hpp"
#include "lpvimo/io/trajectory_io.hpp"

namespace lpvimo::run {
namespace {
std::ofstream open_or_throw(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open for writing");
  out << std::setprecision(6) << std::fixed;
  return out;
}
}  // namespace

TimingCsv::TimingCsv(const std::string& path) : out_(open_or_throw(path)) {
  out_ << "#timestamp [ns],preprocess [ms],deskew [ms],features [ms],registration [ms],"
          "optimization [ms],marginalization [ms],map_update [ms],total [ms],solver_iterations\n";
}

void TimingCsv::write(const StateUpdate& r) {
  const ScanTiming& t = r.timing;
  out_ << r.t_ns << ',' << t.preprocess_ms << ',' << t.deskew_ms << ',' << t.features_ms << ','
       << t.registration_ms << ',' << t.optimization_ms << ',' << t.marginalization_ms << ','
       << t.map_update_ms << ',' << t.total_ms << ',' << r.solver_iterations << '\n';
}

HealthCsv::HealthCsv(const std::string& path) : out_(open_or_throw(path)) {
  out_ << "#timestamp [ns],estimator,imu,lidar,registered,degenerate,keyframe,"
          "num_degenerate_directions,min_normalized_eigenvalue,reinitializations,"
          "registrations_failed,imu_gaps,acc_fault_statistic,acc_fault_active,"
          "camera,camera_features,camera_tracked_from_previous,landmarks_in_window,"
          "landmarks_created,triangulation_failed\n";
}

void HealthCsv::write(const StateUpdate& r, const Health& h) {
  out_ << r.t_ns << ',' << to_string(h.estimator) << ',' << to_string(h.imu.status) << ','
       << to_string(h.lidar.status) << ',' << r.registered << ',' << r.degenerate << ','
       << r.keyframe << ',' << h.lidar_frontend.last_num_degenerate << ','
       << h.lidar_frontend.last_min_normalized_eigenvalue << ',' << h.reinitializations << ','
       << h.lidar_frontend.registrations_failed << ',' << h.imu_gaps << ',' << h.acc_fault_statistic
       << ',' << h.acc_fault_active << ',' << to_string(h.camera.status) << ','
       << h.vision.last_features << ',' << h.vision.last_tracked_from_previous << ','
       << h.vision.active_landmarks << ',' << h.vision.landmarks_created << ','
       << h.vision.triangulation_failed << '\n';
}

StatesCsv::StatesCsv(const std::string& path) : out_(open_or_throw(path)) {
  out_ << std::setprecision(9);  // biases of 1e-5 rad/s need more than the default 6 decimals
  out_ << "#timestamp [ns],v_w_x [m/s],v_w_y [m/s],v_w_z [m/s],b_a_x [m/s^2],b_a_y [m/s^2],"
          "b_a_z [m/s^2],b_g_x [rad/s],b_g_y [rad/s],b_g_z [rad/s]\n";
}

void StatesCsv::write(const StateUpdate& r) {
  const NavState& s = r.state;
  out_ << r.t_ns;
  for (const Eigen::Vector3d* v : {&s.v_w, &s.b_a, &s.b_g}) {
    out_ << ',' << v->x() << ',' << v->y() << ',' << v->z();
  }
  out_ << '\n';
}

MagnetometerCsv::MagnetometerCsv(const std::string& path) : out_(open_or_throw(path)) {
  out_ << "#timestamp [ns],accepted,norm_ok,dip_ok,heading_ok,norm_deviation [uT],"
          "dip_deviation [deg],yaw_error [deg]\n";
}

void MagnetometerCsv::write(const MagnetometerDecision& d) {
  constexpr double kDeg = 180.0 / M_PI;
  const MagnetometerGateResult& g = d.result;
  out_ << d.t_ns << ',' << g.accepted() << ',' << g.norm_ok << ',' << g.dip_ok << ','
       << g.heading_ok << ',' << g.norm_deviation_uT << ',' << g.dip_deviation_rad * kDeg << ','
       << g.yaw_error_rad * kDeg << '\n';
}

std::string health_summary(const Health& h) {
  std::ostringstream s;
  const auto sensor = [&s](const char* name, const SensorHealth& x) {
    s << "  " << name << ": status " << to_string(x.status) << ", received " << x.received
      << ", used " << x.used << ", invalid " << x.rejected_invalid << ", out of order "
      << x.rejected_order << ", late " << x.rejected_late << ", before init " << x.skipped
      << ", unprocessed " << x.unprocessed << ", not configured " << x.ignored << ", superseded "
      << x.superseded << ", gated " << x.gated;
    if (!x.last_error.empty()) s << " (last: " << x.last_error << ")";
    s << '\n';
  };
  s << "estimator: " << to_string(h.estimator)
    << (h.initialized ? ", initialized" : ", NOT initialized") << ", reinitializations "
    << h.reinitializations << ", init attempts " << h.init_attempts << '\n';
  if (!h.last_event.empty()) s << "  last event: " << h.last_event << '\n';
  // The static checks of the (last) initialisation, one indented line each.
  std::istringstream init(h.init_report);
  for (std::string line; std::getline(init, line);) s << "  " << line << '\n';
  sensor("imu", h.imu);
  s << "  imu gaps: " << h.imu_gaps << '\n';
  const AccFaultCounts& a = h.acc_fault;
  s << "  accelerometer fault test: tested " << a.tested << ", onsets " << a.onsets
    << ", states in fault " << a.in_fault << ", max T " << a.max_statistic << ", first onset "
    << a.first_onset_ns << " ns" << (h.acc_fault_active ? " (declared now)" : "") << '\n';
  sensor("lidar", h.lidar);
  const LidarHealth& l = h.lidar_frontend;
  s << "  lidar registrations: ok " << l.registrations_ok << ", failed " << l.registrations_failed
    << ", degenerate " << l.degenerate_scans << ", points dropped " << l.points_dropped
    << ", scans without time " << l.scans_without_time << '\n';
  sensor("mag", h.mag);
  const MagnetometerGateCounts& m = h.mag_gates;
  s << "  magnetometer gates: evaluated " << m.evaluated << ", accepted " << m.accepted
    << ", rejected by norm " << m.rejected_norm << ", dip " << m.rejected_dip << ", heading "
    << m.rejected_heading << '\n';
  sensor("flow", h.flow);
  const FlowGateCounts& f = h.flow_gates;
  s << "  flow gates: evaluated " << f.evaluated << ", accepted " << f.accepted << ", quality "
    << f.quality << ", magnitude " << f.magnitude << ", distance " << f.distance << ", tilt "
    << f.tilt << ", after dropped frames " << h.flow_after_dropped_frames
    << (h.flow_frame_period_mismatch
            ? " (optical_flow.frame_period_s does not fit the readings: rescaling off)"
            : "")
    << (h.flow.status == SubsystemStatus::kUnused ? ""
        : h.flow_noise_from_calibration           ? ", noise from the calibration"
                                                  : ", noise from the config")
    << '\n';
  sensor("range", h.range);
  const GroundLevelCounts& g = h.ground;
  s << "  height: fused " << g.fused << ", held " << g.held << ", discarded " << g.discarded
    << ", ground-level changes " << g.reanchors << ", fused after a long hold " << g.forced << '\n';
  if (h.non_holonomic_constraints > 0) {
    s << "  non-holonomic constraints: " << h.non_holonomic_constraints << '\n';
  }
  sensor("camera", h.camera);
  const VisionHealth& v = h.vision;
  s << "  vision: frames tracked " << v.frames_tracked << ", unattached " << v.frames_unattached
    << ", observations " << v.observations << ", landmarks created " << v.landmarks_created
    << ", not triangulated " << v.triangulation_failed << " (low parallax "
    << v.triangulation_low_parallax << ", large error " << v.triangulation_large_error
    << "), outliers " << v.landmarks_outliers << ", marginalized " << v.landmarks_marginalized
    << ", dropped " << v.landmarks_dropped << ", at the cap " << v.landmark_cap_reached
    << ", reprojection factors " << v.factors_added << ", in the window now " << v.active_landmarks
    << ", zero-velocity updates " << v.zero_velocity_updates << ", blind " << v.blind_episodes
    << " times for " << v.blind_s << " s, velocity checks " << v.velocity_checks << ", corrections "
    << v.velocity_corrections << " (the last " << v.last_velocity_correction_mps << " m/s)\n";
  return s.str();
}

}  // namespace lpvimo::run
