// The occlusion map and visibility factors f_i, f̂_i (§5, §7 Eq. 11) of a hand (30 Gaussians)
// holding an object (N_o = 16 or 64), seen by a 320×240 camera, at full and half resolution.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "hotrack/visibility.h"

namespace {

// A hand-like layout at ~500 mm: a palm of 6 large Gaussians and 5 fingers of 4–5 small ones;
// the object a ring of Gaussians in front of the palm.
void scene(int object_count, std::vector<hotrack::IsotropicGaussian>* hand,
           std::vector<hotrack::IsotropicGaussian>* object) {
  hand->clear();
  for (int i = 0; i < 6; ++i) {
    hotrack::IsotropicGaussian g;
    g.mean = Eigen::Vector3d(-30.0 + 20.0 * (i % 3), -10.0 + 25.0 * (i / 3), 520.0);
    g.sigma = 18;
    hand->push_back(g);
  }
  for (int f = 0; f < 5; ++f)
    for (int k = 0; k < (f == 0 ? 4 : 5) && hand->size() < 30; ++k) {
      hotrack::IsotropicGaussian g;
      g.mean = Eigen::Vector3d(-45.0 + 22.0 * f, -40.0 - 18.0 * k, 510.0 - 4.0 * k);
      g.sigma = 9;
      hand->push_back(g);
    }
  object->clear();
  for (int i = 0; i < object_count; ++i) {
    const double t = 2 * 3.14159265358979 * i / object_count;
    hotrack::IsotropicGaussian g;
    g.mean = Eigen::Vector3d(35.0 * std::cos(t), -30.0 + 35.0 * std::sin(t),
                             470.0 + 10 * std::sin(3 * t));
    g.sigma = 12;
    object->push_back(g);
  }
}

void run(benchmark::State& state, int object_count, double resolution_scale) {
  hotrack::CameraIntrinsics cam;
  cam.width = 320, cam.height = 240, cam.fx = cam.fy = 285, cam.cx = 159.5, cam.cy = 119.5;
  std::vector<hotrack::IsotropicGaussian> hand, object;
  scene(object_count, &hand, &object);
  hotrack::VisibilityOptions options;
  options.resolution_scale = resolution_scale;
  hotrack::VisibilityMap map;
  for (auto _ : state) {
    const hotrack::Status s =
        map.compute(cam, hand.data(), int(hand.size()), object.data(), int(object.size()), options);
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
  double sum = 0;
  for (float f : map.visibility()) sum += f;
  state.counters["mean_f"] = sum / double(map.visibility().size());
}

void BM_Visibility30Plus16(benchmark::State& state) { run(state, 16, 1.0); }
void BM_Visibility30Plus64(benchmark::State& state) { run(state, 64, 1.0); }
void BM_Visibility30Plus64HalfResolution(benchmark::State& state) { run(state, 64, 0.5); }
BENCHMARK(BM_Visibility30Plus16)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Visibility30Plus64)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Visibility30Plus64HalfResolution)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
