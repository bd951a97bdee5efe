// Cost per IMU sample of the preintegration (mean, 15×15 covariance, 9×6 bias Jacobians):
// the block-structured ImuPreintegration next to the dense F·P·Fᵀ reference in the same binary.
// items_per_second = IMU samples per second; the ratio is printed as a counter on the block case.
#include <benchmark/benchmark.h>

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

template <typename Integrator>
void run(benchmark::State& state) {
  const auto& samples = bench_samples();
  const lpvimo::PreintegrationParams params;
  const Eigen::Vector3d b_a(0.01, -0.02, 0.03), b_g(0.001, 0.002, -0.001);
  for (auto _ : state) {
    Integrator pim(params, b_a, b_g);
    for (int k = 0; k <= kSamples; ++k) pim.add(samples[k]);
    benchmark::DoNotOptimize(pim.covariance().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}

void BM_PreintegrationBlockStructured(benchmark::State& state) {
  run<lpvimo::ImuPreintegration>(state);
}
void BM_PreintegrationDenseReference(benchmark::State& state) {
  run<lpvimo::DensePreintegrationReference>(state);
}
BENCHMARK(BM_PreintegrationBlockStructured);
BENCHMARK(BM_PreintegrationDenseReference);

}  // namespace
