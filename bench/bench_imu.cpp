// Cost per IMU sample of the preintegration (mean, 15×15 covariance, 9×6 bias Jacobians):
// the block-structured ImuPreintegration next to the dense F·P·Fᵀ reference in the same binary.
// items_per_second = IMU samples per second; the ratio is printed as a counter on the block case.
#include <benchmark/benchmark.h>

#include <time.h>

#include <vector>

#include "lpvimo/imu/preintegration.hpp"
#include "lpvimo/imu/preintegration_reference.hpp"
#include "lpvimo/sim/imu_simulator.hpp"
#include "lpvimo/sim/smooth_random_trajectory.hpp"

namespace {

constexpr int kSamples = 200;  // one 1 s keyframe interval at 200 Hz

const std::vector<lpvimo::ImuSample>& bench_samples() {
  static const std::vector<lpvimo::ImuSample> samples = [] {
    lpvimo::SmoothRandomTrajectoryConfig c;
    c.duration_s = 1.0;
    c.seed = 3;
    const lpvimo::SmoothRandomTrajectory traj(c);
    return lpvimo::ImuSimulator(lpvimo::ImuSimulatorConfig{}).simulate(traj).noisy;
  }();
  return samples;
}

// One keyframe interval: kSamples steps with mean, covariance and bias Jacobians.
template <typename Integrator>
void integrate_interval() {
  const auto& samples = bench_samples();
  const lpvimo::PreintegrationParams params;
  const Eigen::Vector3d b_a(0.01, -0.02, 0.03), b_g(0.001, 0.002, -0.001);
  Integrator pim(params, b_a, b_g);
  for (int k = 0; k <= kSamples; ++k) pim.add(samples[k]);
  benchmark::DoNotOptimize(pim.covariance().data());
  benchmark::ClobberMemory();
}

template <typename Integrator>
void run(benchmark::State& state) {
  for (auto _ : state) integrate_interval<Integrator>();
  state.SetItemsProcessed(state.iterations() * kSamples);
}

void BM_PreintegrationBlockStructured(benchmark::State& state) {
  run<lpvimo::ImuPreintegration>(state);
}
void BM_PreintegrationDenseReference(benchmark::State& state) {
  run<lpvimo::DensePreintegrationReference>(state);
}
// This thread's CPU time [ns]: what the other jobs of a shared machine do not inflate.
double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e9 * static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec);
}

// Both in alternation, each timed on this thread's CPU clock: counters block_ns_per_sample,
// dense_ns_per_sample and ratio = block / dense.
void BM_PreintegrationBlockToDenseRatio(benchmark::State& state) {
  double block_ns = 0.0, dense_ns = 0.0;
  for (auto _ : state) {
    const double t0 = thread_cpu_ns();
    integrate_interval<lpvimo::ImuPreintegration>();
    const double t1 = thread_cpu_ns();
    integrate_interval<lpvimo::DensePreintegrationReference>();
    const double t2 = thread_cpu_ns();
    block_ns += t1 - t0;
    dense_ns += t2 - t1;
  }
  const double n = static_cast<double>(state.iterations()) * kSamples;
  state.counters["block_ns_per_sample"] = block_ns / n;
  state.counters["dense_ns_per_sample"] = dense_ns / n;
  state.counters["ratio"] = block_ns / dense_ns;
  state.SetItemsProcessed(state.iterations() * 2 * kSamples);
}
BENCHMARK(BM_PreintegrationBlockStructured);
BENCHMARK(BM_PreintegrationDenseReference);
BENCHMARK(BM_PreintegrationBlockToDenseRatio);

}  // namespace
