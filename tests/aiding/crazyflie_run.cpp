#include "crazyflie_run.hpp"

#include <algorithm>
#include <cmath>

#include "lpvimo/aiding/aiding_config.hpp"
#include "lpvimo/aiding/flow_dropped_frames.hpp"
#include "lpvimo/core/error.hpp"
#include "lpvimo/core/so3.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/eval/align.hpp"
#include "lpvimo/eval/associate.hpp"
#include "lpvimo/eval/metrics.hpp"
#include "lpvimo/io/csv_table.hpp"
#include "lpvimo/io/dataset_reader.hpp"

namespace lpvimo::test {
namespace {

// Feeds every message of the flight to the estimator.
class Feeder : public DatasetConsumer {
 public:
  explicit Feeder(Estimator& est) : est_(est) {}
  void on_imu(const ImuSample& s) override { est_.add_imu(s); }
  void on_mag(const MagSample& s) override { est_.add_magnetometer(s); }
  void on_flow(const FlowSample& s) override { est_.add_optical_flow(s); }
  void on_range(const RangeSample& s) override { est_.add_range(s); }

 private:
  Estimator& est_;
};

template <typename V, typename F>
std::size_t first_not_before(const V& v, TimeNs t, F stamp) {
  return static_cast<std::size_t>(
      std::partition_point(v.begin(), v.end(), [&](const auto& s) { return stamp(s) < t; }) -
      v.begin());
}

}  // namespace

FlightRun run_flight(const std::string& root, const EstimatorConfig& config) {
  const DatasetReader reader(root);
  Estimator est(config, reader.calib());
  FlightRun run;
  run.trajectory.name = "lpvimo";
  est.set_update_callback([&run](const StateUpdate& u) {
    run.trajectory.push_back(u.t_ns, u.T_w_b);
    run.states.push_back(u.state);
  });
  Feeder feeder(est);
  reader.replay(feeder);
  est.flush();
  run.health = est.health();
  return run;
}

PoseTrajectory dead_reckoning(const std::string& root, double range_offset_m,
                              DeadReckoningDt dt_rule) {
  const DatasetReader reader(root);
  const auto& imu = reader.imu();
  const auto& flow = reader.flow();
  const auto& range = reader.range();
  const auto& gt = reader.ground_truth();
  if (imu.size() < 2 || flow.empty() || range.empty() || gt.empty()) {
    throw InputError("dead_reckoning: " + root + " lacks imu0, flow0, range0 or the mocap");
  }
  std::vector<double> frame_dt_s;  // raw_counts.csv: dt_used [ns], row by row with flow0
  if (dt_rule != DeadReckoningDt::kGap) {
    const CsvTable raw = CsvTable::read(reader.sensor_root() + "/flow0/raw_counts.csv");
    if (raw.rows() != flow.size()) throw InputError("dead_reckoning: raw_counts.csv rows differ");
    for (std::size_t i = 0; i < raw.rows(); ++i) frame_dt_s.push_back(1e-9 * raw.number(i, 4));
  }
  const auto imu_t = [](const ImuSample& s) { return s.t_ns; };
  const auto range_t = [](const RangeSample& s) { return s.t_ns; };
  // Gyro attitude at every IMU stamp (midpoint rule), from the mocap attitude at the start.
  std::size_t g0 = first_not_before(gt, imu.front().t_ns,
                                    [](const GroundTruthSample& s) { return s.state.t_ns; });
  g0 = std::min(g0, gt.size() - 1);
  std::vector<Eigen::Quaterniond> q(imu.size());
  q[0] = gt[g0].state.q_w_b;
  for (std::size_t i = 1; i < imu.size(); ++i) {
    const double dt = ns_to_s(imu[i].t_ns - imu[i - 1].t_ns);
    const Eigen::Vector3d w = 0.5 * (imu[i].gyro_radps + imu[i - 1].gyro_radps);
    q[i] = (q[i - 1] * quat_exp(w * dt)).normalized();
  }
  const auto attitude_at = [&](TimeNs t) {
    return std::min(first_not_before(imu, t, imu_t), imu.size() - 1);
  };
  // Horizontal position at each flow stamp.
  Eigen::Vector2d p_xy = gt[g0].state.p_w_b.head<2>();
  std::vector<TimeNs> t_xy = {flow.front().t_ns};
  std::vector<Eigen::Vector2d> xy = {p_xy};
  for (std::size_t n = 1; n < flow.size(); ++n) {
    const FlowSample& f = flow[n];
    const double gap_s = ns_to_s(f.t_ns - flow[n - 1].t_ns);
    double dt = gap_s;
    if (dt_rule == DeadReckoningDt::kFrame) dt = frame_dt_s[n];
    if (dt_rule == DeadReckoningDt::kRescaled) {
      dt *= flow_dropped_frames(gap_s, frame_dt_s[n], FlowAidingConfig{}.max_dropped_frames)
                .rate_gain;
    }
    const std::size_t r = first_not_before(range, f.t_ns, range_t);
    const std::size_t i = attitude_at(f.t_ns);
    if (r > 0 && ns_to_s(f.t_ns - range[r - 1].t_ns) < 0.2) {
      const double d = range[r - 1].range_m + range_offset_m;
      if (d >= 0.1) {
        const Eigen::Vector3d& w = imu[i].gyro_radps;
        const Eigen::Vector3d v_b(d * (f.flow_x_radps + w.y()), d * (f.flow_y_radps - w.x()), 0);
        p_xy += (q[i] * v_b).head<2>() * dt;
      }
    }
    t_xy.push_back(f.t_ns);
    xy.push_back(p_xy);
  }
  // Output every 50 ms over the flow's span.
  PoseTrajectory out;
  out.name = "dead reckoning";
  for (TimeNs t = flow.front().t_ns; t <= flow.back().t_ns; t += s_to_ns(0.05)) {
    const std::size_t k =
        std::min(first_not_before(t_xy, t, [](TimeNs s) { return s; }), t_xy.size() - 1);
    const std::size_t i = attitude_at(t);
    const std::size_t r = first_not_before(range, t, range_t);
    const Eigen::Matrix3d R = q[i].toRotationMatrix();
    const double rho = range[r == 0 ? 0 : r - 1].range_m + range_offset_m;
    const Eigen::Vector3d p(xy[k].x(), xy[k].y(), rho * R(2, 2));
    out.push_back(t, SE3(q[i], p));
  }
  return out;
}

double ate_origin_m(const std::string& root, const PoseTrajectory& est) {
  const DatasetReader reader(root);
  PoseTrajectory ref;
  ref.name = "mocap";
  for (const auto& g : reader.ground_truth()) ref.push_back(g.state.t_ns, g.state.T_w_b());
  const Association a = associate(ref, est);
  const PoseTrajectory aligned = apply_alignment(align(a.ref, a.est, AlignMode::kOrigin), a.est);
  return compute_ape(a.ref, aligned).translation.rmse;
}

}  // namespace lpvimo::test
