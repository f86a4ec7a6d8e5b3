// Timing of the object model: the fit from a primitive and from a scan-like point set, per
// N_o, and the per-iteration work the tracker repeats (placing the Gaussians in the camera
// frame, the increment and its Jacobian).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "hotrack/object_model.h"

namespace {

hotrack::ObjectShapeSpec box() {
  hotrack::ObjectShapeSpec s;
  s.shape = hotrack::ObjectShape::kBox;
  s.size_mm = Eigen::Vector3d(60, 40, 100);
  return s;
}

void BM_FitBox(benchmark::State& state) {
  hotrack::ObjectFitOptions options;
  options.n_gaussians = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto model = hotrack::ObjectModel::fromShape(box(), options);
    benchmark::DoNotOptimize(model);
  }
}
BENCHMARK(BM_FitBox)->Arg(12)->Arg(32)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);

// A scan-like input: `range(1)` points on the surface of the box (faces by area).
std::vector<Eigen::Vector3d> surfacePoints(int count) {
  std::mt19937_64 rng(1);
  auto u = [&rng] { return static_cast<double>(rng() >> 11) / 9007199254740992.0; };
  const Eigen::Vector3d h(30, 20, 50);
  const double areas[3] = {40.0 * 100, 60.0 * 100, 60.0 * 40};
  std::vector<Eigen::Vector3d> out;
  while (static_cast<int>(out.size()) < count) {
    const double pick = u() * 2 * (areas[0] + areas[1] + areas[2]);
    int face = 0;
    double acc = areas[0];
    while (face < 5 && pick >= acc) acc += areas[++face / 2];
    Eigen::Vector3d p((2 * u() - 1) * h.x(), (2 * u() - 1) * h.y(), (2 * u() - 1) * h.z());
    p[face / 2] = (face % 2 ? 1 : -1) * h[face / 2];
    out.push_back(p);
  }
  return out;
}

void BM_FitSurfacePoints(benchmark::State& state) {
  const std::vector<Eigen::Vector3d> points = surfacePoints(static_cast<int>(state.range(1)));
  hotrack::ObjectFitOptions options;
  options.n_gaussians = static_cast<int>(state.range(0));
  for (auto _ : state) {
    auto model =
        hotrack::ObjectModel::fromPoints(points, hotrack::ObjectPointKind::kSurface, options);
    benchmark::DoNotOptimize(model);
  }
}
BENCHMARK(BM_FitSurfacePoints)
    ->Args({32, 6000})
    ->Args({32, 50000})
    ->Args({64, 50000})
    ->Unit(benchmark::kMillisecond);

void BM_GaussiansInCamera(benchmark::State& state) {
  hotrack::ObjectFitOptions options;
  options.n_gaussians = static_cast<int>(state.range(0));
  const auto model = hotrack::ObjectModel::fromShape(box(), options);
  const hotrack::RigidPose pose =
      hotrack::RigidPose::fromAxisAngle(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0, 0, 500));
  std::vector<hotrack::IsotropicGaussian> out;
  for (auto _ : state) {
    model->gaussiansInCamera(pose, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_GaussiansInCamera)->Arg(32)->Arg(64);

void BM_IncrementAndJacobian(benchmark::State& state) {
  hotrack::RigidPose pose;
  const double delta[6] = {0.1, -0.2, 0.3, 1e-3, -2e-3, 3e-3};
  const Eigen::Vector3d p(10, 20, 30);
  for (auto _ : state) {
    benchmark::DoNotOptimize(hotrack::applyIncrement(&pose, delta));
    const hotrack::ObjectPointJacobian j = hotrack::incrementJacobian(pose, p);
    benchmark::DoNotOptimize(j.data());
  }
}
BENCHMARK(BM_IncrementAndJacobian);

}  // namespace

BENCHMARK_MAIN();
