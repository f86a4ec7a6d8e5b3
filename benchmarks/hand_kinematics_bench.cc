// Forward kinematics of the hand (21 keypoints, 30 Gaussians, 16 bone frames) alone, and with
// the 3×26 Jacobians of all 51 points: the per-iteration model cost of the optimiser (§6).
// Goal: under 5 µs for FK + all Jacobians on one core.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "hotrack/hand_model.h"

namespace {

// Random poses inside the limits (fixed seed), cycled so no result can be hoisted.
std::vector<hotrack::HandPose> poses(const hotrack::HandModel& model) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> normal(0, 1);
  std::vector<hotrack::HandPose> out(64);
  for (hotrack::HandPose& pose : out) {
    pose.translation = Eigen::Vector3d(100 * unit(rng), 100 * unit(rng), 500 + 100 * unit(rng));
    pose.rotation = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng))
                        .normalized()
                        .toRotationMatrix();
    for (int i = 0; i < hotrack::kHandNumAngles; ++i) {
      const hotrack::HandAngleLimit& l = model.limit(i);
      pose.angles[i] = l.lower + (l.upper - l.lower) * unit(rng);
    }
  }
  return out;
}

void run(benchmark::State& state, bool with_jacobians) {
  const hotrack::HandModel model;
  const std::vector<hotrack::HandPose> cases = poses(model);
  hotrack::HandKinematics out;
  std::size_t i = 0;
  for (auto _ : state) {
    const hotrack::Status status = model.evaluate(cases[i++ % cases.size()], &out, with_jacobians);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(out.keypoints.data());
    benchmark::DoNotOptimize(out.jacobianData());
    benchmark::ClobberMemory();
  }
  state.counters["points"] = hotrack::kHandNumPoints;
}

void BM_HandForwardKinematics(benchmark::State& state) { run(state, false); }
void BM_HandForwardKinematicsAndJacobians(benchmark::State& state) { run(state, true); }

BENCHMARK(BM_HandForwardKinematics);
BENCHMARK(BM_HandForwardKinematicsAndJacobians);

}  // namespace

BENCHMARK_MAIN();
