// lpvimo_outages: the estimator through sensor outages on the simulator, one run per seed.
//
//   lpvimo_outages --scene a --config configs/lio.yaml --seeds 101-120 --out runs.csv
//   lpvimo_outages --scene b --config configs/liomo.yaml --seeds 201 --imu 12.5,3 --lidar 12,1
//
// Each run simulates the scene for the plan's duration and withholds the IMU samples and LiDAR
// scans of its windows (drawn from the seed, outage_plan.hpp, or given), streams the rest in
// time order into the Estimator and compares its states with the ground truth. It checks what
// a restart must keep: one restart per IMU outage, every message accounted for, finite states,
// and the first-pose-aligned position error. One CSV row per run, and a summary by outage length.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "lpvimo/core/error.hpp"
#include "lpvimo/estimator.hpp"
#include "lpvimo/io/dataset.hpp"
#include "lpvimo/sim/scene_simulator.hpp"
#include "lpvimo/sim/scenes.hpp"
#include "outage_plan.hpp"

namespace {

using lpvimo::outages::TimeWindow;

bool finite(const lpvimo::NavState& s) {
  return s.q_w_b.coeffs().allFinite() && s.p_w_b.allFinite() && s.v_w.allFinite() &&
         s.b_a.allFinite() && s.b_g.allFinite();
}

bool inside(const std::vector<TimeWindow>& windows, lpvimo::TimeNs t_ns) {
  const double t_s = lpvimo::ns_to_s(t_ns);
  return std::any_of(windows.begin(), windows.end(),
                     [t_s](const TimeWindow& w) { return w.contains(t_s); });
}

// Streams the simulator into the estimator, without the messages of the outage windows, and
// keeps the estimates next to the ground truth.
class OutageFeed : public lpvimo::DatasetConsumer {
 public:
  OutageFeed(lpvimo::Estimator& est, const lpvimo::outages::OutagePlan& plan)
      : est_(est), plan_(plan) {
    est_.set_update_callback([this](const lpvimo::StateUpdate& u) {
      updates.push_back(u);
      nonfinite_states += !finite(u.state);
    });
  }
  void on_imu(const lpvimo::ImuSample& s) override {
    if (!inside(plan_.imu, s.t_ns)) timed([&] { est_.add_imu(s); });
  }
  void on_lidar(const lpvimo::LidarScan& s) override {
    if (!inside(plan_.lidar, s.t_ns)) timed([&] { est_.add_lidar_scan(s); });
  }
  void on_mag(const lpvimo::MagSample& m) override {
    timed([&] { est_.add_magnetometer(m); });
  }
  void on_flow(const lpvimo::FlowSample& f) override {
    timed([&] { est_.add_optical_flow(f); });
  }
  void on_range(const lpvimo::RangeSample& r) override {
    timed([&] { est_.add_range(r); });
  }
  void on_camera(const lpvimo::CameraFrame& f) override {
    timed([&] { est_.add_polarization_image(f); });
  }
  void on_ground_truth(const lpvimo::GroundTruthSample& g) override { truth.push_back(g.state); }

  // The ground-truth state nearest to t (truth is in time order and not empty).
  const lpvimo::NavState& truth_at(lpvimo::TimeNs t_ns) const {
    const auto after =
        std::lower_bound(truth.begin(), truth.end(), t_ns,
                         [](const lpvimo::NavState& s, lpvimo::TimeNs t) { return s.t_ns < t; });
    if (after == truth.end()) return truth.back();
    if (after != truth.begin() && t_ns - std::prev(after)->t_ns <= after->t_ns - t_ns) {
      return *std::prev(after);
    }
    return *after;
  }

  std::vector<lpvimo::StateUpdate> updates;
  std::vector<lpvimo::NavState> truth;
  std::size_t nonfinite_states = 0;
  /// The longest single add_* call [ms], wall clock: how long a caller can be held up (the
  /// outage work runs inside one add_imu). A timing report only; nothing depends on it.
  double longest_call_ms = 0.0;

 private:
  template <typename Call>
  void timed(const Call& call) {
    const auto start = std::chrono::steady_clock::now();
    call();
    const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - start;
    longest_call_ms = std::max(longest_call_ms, took.count());
  }

  lpvimo::Estimator& est_;
  const lpvimo::outages::OutagePlan& plan_;
};

struct RunResult {
  std::uint64_t seed = 0;
  lpvimo::outages::OutagePlan plan;
  std::vector<TimeWindow> imu_outages;  ///< the plan's IMU windows, merged
  int expected_restarts = 0;            ///< outages that end ≥ 0.5 s before the run
  std::uint64_t restarts = 0, imu_gaps = 0, states = 0, nonfinite_states = 0;
  std::string unaccounted;  ///< sensors whose counters do not add up to `received`
  double position_rmse_m = NAN, max_position_error_m = NAN, final_velocity_error_mps = NAN;
  double longest_call_ms = NAN;  ///< OutageFeed::longest_call_ms (NaN when the run threw)
  std::string status, last_event, error;

  double longest_imu_outage_s() const {
    double longest = 0.0;
    for (const TimeWindow& w : imu_outages) longest = std::max(longest, w.length_s);
    return longest;
  }
  /// Threw, left no state, produced a non-finite one, or lost track of a message.
  bool failed() const {
    return !error.empty() || states == 0 || nonfinite_states > 0 || !unaccounted.empty();
  }
};

// IMU windows less than a sweep and a scan period apart (10 Hz) leave no complete sweep between
// them to restart at: the estimator restarts once, after the second.
constexpr double kImuWindowMergeGapS = 0.2;
// An outage this close to the end may not have been followed by a restart yet.
constexpr double kRestartMarginS = 0.5;

void compare_with_truth(const OutageFeed& feed, RunResult& r) {
  r.states = feed.updates.size();
  if (feed.updates.empty() || feed.truth.empty()) return;
  const lpvimo::StateUpdate& first = feed.updates.front();
  const lpvimo::SE3 align = feed.truth_at(first.t_ns).T_w_b() * first.T_w_b.inverse();
  double sum_sq = 0.0;
  r.max_position_error_m = 0.0;
  for (const lpvimo::StateUpdate& u : feed.updates) {
    const double e = ((align * u.T_w_b).translation() - feed.truth_at(u.t_ns).p_w_b).norm();
    sum_sq += e * e;
    r.max_position_error_m = std::max(r.max_position_error_m, e);
  }
  r.position_rmse_m = std::sqrt(sum_sq / static_cast<double>(feed.updates.size()));
  const lpvimo::StateUpdate& last = feed.updates.back();
  r.final_velocity_error_mps =
      (align.rotation() * last.state.v_w - feed.truth_at(last.t_ns).v_w).norm();
}

RunResult run_one(char scene, const lpvimo::EstimatorConfig& config, std::uint64_t seed,
                  lpvimo::outages::OutagePlan plan) {
  RunResult r;
  r.seed = seed;
  r.plan = std::move(plan);
  r.imu_outages = lpvimo::outages::merged(r.plan.imu, kImuWindowMergeGapS);
  for (const TimeWindow& w : r.imu_outages) {
    r.expected_restarts += w.end_s() < r.plan.duration_s - kRestartMarginS;
  }
  try {
    lpvimo::SimulationConfig sim = lpvimo::SimulationConfig::defaults();
    sim.seed = seed;
    sim.duration_s = r.plan.duration_s;
    sim.camera = config.use_camera;  // the images cost most of the simulation
    const lpvimo::SceneSimulator simulator(lpvimo::make_scene(scene), sim);
    lpvimo::Estimator est(config, simulator.calib());
    OutageFeed feed(est, r.plan);
    simulator.run(feed);
    est.flush();
    const lpvimo::Health& h = est.health();
    r.restarts = h.reinitializations;
    r.imu_gaps = h.imu_gaps;
    r.nonfinite_states = feed.nonfinite_states;
    r.longest_call_ms = feed.longest_call_ms;
    r.status = lpvimo::to_string(h.estimator);
    r.last_event = h.last_event;
    const std::pair<const char*, const lpvimo::SensorHealth*> sensors[] = {
        {"imu", &h.imu},   {"lidar", &h.lidar}, {"mag", &h.mag},
        {"flow", &h.flow}, {"range", &h.range}, {"camera", &h.camera}};
    for (const auto& [name, s] : sensors) {
      // After flush() nothing may still be pending.
      if (s->accounted() != s->received || s->pending != 0) {
        r.unaccounted += std::string(r.unaccounted.empty() ? "" : " ") + name;
      }
    }
    compare_with_truth(feed, r);
  } catch (const std::exception& e) {  // a finding of the run, not a reason to stop the others
    r.error = e.what();
  }
  return r;
}

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void write_csv(const std::string& path, char scene, const std::string& config_path,
               const std::vector<RunResult>& runs) {
  std::ofstream out(path);
  if (!out) throw lpvimo::InputError("cannot write " + path);
  out << "scene,config,seed,duration_s,imu_windows,lidar_windows,imu_outages,expected_restarts,"
         "restarts,imu_gaps,states,nonfinite_states,unaccounted,position_rmse_m,"
         "max_position_error_m,final_velocity_error_mps,status,last_event,error,longest_call_ms\n";
  for (const RunResult& r : runs) {
    out << scene << ',' << csv_quoted(config_path) << ',' << r.seed << ',' << r.plan.duration_s
        << ',' << csv_quoted(lpvimo::outages::format_windows(r.plan.imu)) << ','
        << csv_quoted(lpvimo::outages::format_windows(r.plan.lidar)) << ',' << r.imu_outages.size()
        << ',' << r.expected_restarts << ',' << r.restarts << ',' << r.imu_gaps << ',' << r.states
        << ',' << r.nonfinite_states << ',' << csv_quoted(r.unaccounted) << ',' << r.position_rmse_m
        << ',' << r.max_position_error_m << ',' << r.final_velocity_error_mps << ',' << r.status
        << ',' << csv_quoted(r.last_event) << ',' << csv_quoted(r.error) << ',' << r.longest_call_ms
        << '\n';
  }
  if (!out) throw lpvimo::InputError("error while writing " + path);
}

void print_summary(const std::vector<RunResult>& runs, double rmse_limit_m) {
  std::size_t failed = 0, as_expected = 0;
  std::string more;
  for (const RunResult& r : runs) {
    failed += r.failed();
    if (r.restarts == static_cast<std::uint64_t>(r.expected_restarts)) {
      ++as_expected;
    } else {
      more += " " + std::to_string(r.seed) + " (" + std::to_string(r.restarts) + " for " +
              std::to_string(r.expected_restarts) + ")";
    }
  }
  std::printf(
      "%zu runs; failed (exception, no state, non-finite state, message unaccounted): %zu\n",
      runs.size(), failed);
  std::printf("one restart per IMU outage: %zu of %zu%s%s\n", as_expected, runs.size(),
              more.empty() ? "" : "; otherwise seeds", more.c_str());
  std::vector<double> calls_ms;
  for (const RunResult& r : runs) {
    if (std::isfinite(r.longest_call_ms)) calls_ms.push_back(r.longest_call_ms);
  }
  std::sort(calls_ms.begin(), calls_ms.end());
  if (!calls_ms.empty()) {
    std::printf("longest estimator call per run (wall clock): median %.0f ms, max %.0f ms\n",
                calls_ms[calls_ms.size() / 2], calls_ms.back());
  }
  std::printf("longest IMU outage   runs   position RMSE > %.2f m   worst RMSE [m]\n",
              rmse_limit_m);
  const double bins_s[] = {0.0, 1.0, 2.0, 3.0, 4.0, 1e9};
  for (std::size_t b = 0; b + 1 < std::size(bins_s); ++b) {
    std::size_t n = 0, over = 0;
    double worst = 0.0;
    std::string seeds;
    for (const RunResult& r : runs) {
      const double longest = r.longest_imu_outage_s();
      if (r.imu_outages.empty() || longest < bins_s[b] || longest >= bins_s[b + 1]) continue;
      ++n;
      if (!std::isfinite(r.position_rmse_m)) continue;
      worst = std::max(worst, r.position_rmse_m);
      if (r.position_rmse_m > rmse_limit_m) {
        ++over;
        seeds += " " + std::to_string(r.seed);
      }
    }
    const std::string label =
        b + 2 < std::size(bins_s)
            ? std::to_string(int(bins_s[b])) + "-" + std::to_string(int(bins_s[b + 1])) + " s"
            : ">= " + std::to_string(int(bins_s[b])) + " s";
    std::printf("%-18s %6zu   %6zu%s%s   %.3f\n", label.c_str(), n, over,
                seeds.empty() ? "" : ", seeds", seeds.c_str(), worst);
  }
}

// "A" or "A-B" (decimal, A ≤ B, at most 100 000 seeds) → the seeds A..B.
std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  const auto decimal = [](const std::string& s) {
    return !s.empty() && s.size() <= 18 &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  const std::size_t dash = text.find('-');
  const std::string first_text = text.substr(0, dash);
  const std::string last_text = dash == std::string::npos ? first_text : text.substr(dash + 1);
  if (decimal(first_text) && decimal(last_text)) {
    const std::uint64_t first = std::stoull(first_text), last = std::stoull(last_text);
    if (first <= last && last - first < 100000) {
      std::vector<std::uint64_t> seeds;
      for (std::uint64_t s = first; s <= last; ++s) seeds.push_back(s);
      return seeds;
    }
  }
  throw lpvimo::InputError("--seeds: '" + text +
                           "' is not N or FIRST-LAST (decimal, FIRST ≤ LAST, ≤ 100000 seeds)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The estimator through simulated IMU outages and LiDAR drops, one run per seed"};
  app.option_defaults()->always_capture_default();
  std::string scene = "a", config_path, seeds_text = "1", imu_text, lidar_text, out_path;
  double duration_s = 0.0, rmse_limit_m = 0.1;
  app.add_option("--scene", scene, "simulated scene")
      ->check(CLI::IsMember({"a", "b", "c", "d", "e", "f", "g"}));
  app.add_option("--config", config_path, "estimator configuration (YAML)")->required();
  app.add_option("--seeds", seeds_text, "N or FIRST-LAST: one run per seed (noise and plan)");
  app.add_option("--imu", imu_text, "IMU outages S,L[;S,L...] [s] instead of the drawn ones");
  app.add_option("--lidar", lidar_text, "LiDAR drops S,L[;S,L...] [s] instead of the drawn ones");
  app.add_option("--duration", duration_s, "simulated seconds instead of the drawn duration")
      ->check(CLI::PositiveNumber);
  app.add_option("--rmse-limit", rmse_limit_m, "the summary counts runs beyond this RMSE [m]")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_path, "CSV file with one row per run");
  CLI11_PARSE(app, argc, argv);
  try {
    const lpvimo::EstimatorConfig config = lpvimo::EstimatorConfig::load_file(config_path);
    const std::vector<std::uint64_t> seeds = parse_seeds(seeds_text);
    std::vector<RunResult> runs;
    for (const std::uint64_t seed : seeds) {
      lpvimo::outages::OutagePlan plan = lpvimo::outages::draw_outage_plan(seed);
      if (app.count("--imu")) plan.imu = lpvimo::outages::parse_windows(imu_text, "--imu");
      if (app.count("--lidar")) plan.lidar = lpvimo::outages::parse_windows(lidar_text, "--lidar");
      if (duration_s > 0.0) plan.duration_s = duration_s;
      plan = lpvimo::outages::clipped(std::move(plan));
      runs.push_back(run_one(scene[0], config, seed, std::move(plan)));
      const RunResult& r = runs.back();
      std::printf(
          "seed %llu: %.1f s, IMU out %s, LiDAR out %s: %llu restarts for %d, RMSE %.3f m, longest "
          "call %.0f ms%s%s\n",
          static_cast<unsigned long long>(seed), r.plan.duration_s,
          lpvimo::outages::format_windows(r.plan.imu).c_str(),
          lpvimo::outages::format_windows(r.plan.lidar).c_str(),
          static_cast<unsigned long long>(r.restarts), r.expected_restarts, r.position_rmse_m,
          r.longest_call_ms, r.error.empty() ? "" : ", error: ", r.error.c_str());
      std::fflush(stdout);
    }
    if (!out_path.empty()) write_csv(out_path, scene[0], config_path, runs);
    print_summary(runs, rmse_limit_m);
    const auto failed =
        std::count_if(runs.begin(), runs.end(), [](const RunResult& r) { return r.failed(); });
    if (failed > 0) {
      std::fprintf(stderr, "lpvimo_outages: %td of %zu runs failed (see above)\n", failed,
                   runs.size());
      return 2;
    }
    return 0;
  } catch (const std::exception& e) {  // lpvimo::Error, and std::filesystem errors etc.
    std::fprintf(stderr, "lpvimo_outages: %s\n", e.what());
    return 1;
  }
}
