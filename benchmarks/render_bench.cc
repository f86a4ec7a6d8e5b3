// Frames rendered per second at 320×240 on one core: a hand holding a box in front of a wall
// and a table (as in the generated sequences), the scene of the generated benchmark sequences and
// training images (§3, §8). Goal: at least 200 frames/s without noise, so a 10k-image training set
// takes under a minute.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <vector>

#include "hotrack/hand_model.h"
#include "hotrack/render.h"

namespace {

hotrack::CameraIntrinsics camera() {
  hotrack::CameraIntrinsics c;
  c.width = 320;
  c.height = 240;
  c.fx = 224.5;
  c.fy = 230.5;
  c.cx = 160;
  c.cy = 120;
  return c;
}

// Eight poses of a hand holding a box, cycled so that nothing can be hoisted.
std::vector<hotrack::RenderScene> scenes(const hotrack::HandModel* model) {
  std::vector<hotrack::RenderScene> out;
  for (int i = 0; i < 8; ++i) {
    hotrack::RenderScene s;
    s.hand_model = model;
    const double turn = 0.1 * i;
    // Palm toward the camera, turned about the vertical, fingers curled over a box held in
    // front of the palm: the hand fills about a fifth of the image.
    Eigen::Matrix3d frontal;
    frontal << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    s.hand_pose.rotation =
        Eigen::AngleAxisd(0.4 + turn, Eigen::Vector3d::UnitY()).toRotationMatrix() * frontal;
    s.hand_pose.translation = Eigen::Vector3d(-10 + 5 * i, 70, 450);
    for (int f = 1; f < 5; ++f) {
      s.hand_pose.angles[4 * f] = 0.6 + 0.05 * i;
      s.hand_pose.angles[4 * f + 2] = 0.8;
      s.hand_pose.angles[4 * f + 3] = 0.5;
    }
    s.hand_pose.angles[0] = 0.3;
    s.hand_pose.angles[2] = 0.3;
    s.object.shape = hotrack::ObjectShape::kBox;
    s.object.size_mm = Eigen::Vector3d(50, 90, 60);  // against the palm (13 mm half thickness)
    const Eigen::Vector3d palm_centre =
        s.hand_pose.translation + s.hand_pose.rotation * Eigen::Vector3d(0, 50, 43);
    s.cam_from_object.rotation = s.hand_pose.rotation;
    s.cam_from_object.translation = palm_centre;
    s.planes.push_back(hotrack::RenderPlane());  // a wall at 900 mm
    hotrack::RenderPlane table;
    table.normal = Eigen::Vector3d(0, -0.94, -0.34).normalized();
    table.offset_mm = -300;
    s.planes.push_back(table);
    out.push_back(s);
  }
  return out;
}

void run(benchmark::State& state, bool noise) {
  const hotrack::HandModel model;
  const std::vector<hotrack::RenderScene> cases = scenes(&model);
  hotrack::Expected<hotrack::Renderer> renderer = hotrack::Renderer::create(camera());
  if (!renderer.ok()) {
    state.SkipWithError(renderer.status().toString().c_str());
    return;
  }
  hotrack::SensorNoiseOptions options;
  options.focal_length_px = camera().fx;
  hotrack::RgbdFrame frame;
  std::vector<std::uint8_t> labels;
  const hotrack::Status first = renderer->render(cases[0], &frame, &labels);
  if (!first.ok()) {
    state.SkipWithError(first.toString().c_str());
    return;
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const hotrack::Status status = renderer->render(cases[i % cases.size()], &frame, &labels);
    if (noise) benchmark::DoNotOptimize(hotrack::applySensorNoise(options, i, &frame));
    ++i;
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(frame.depthData());
    benchmark::ClobberMemory();
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_RenderHandObject320x240(benchmark::State& state) { run(state, false); }
void BM_RenderHandObjectWithNoise320x240(benchmark::State& state) { run(state, true); }

// The noise model alone, on a rendered frame (copied back each time, not timed).
void BM_SensorNoise320x240(benchmark::State& state) {
  const hotrack::HandModel model;
  const std::vector<hotrack::RenderScene> cases = scenes(&model);
  hotrack::Expected<hotrack::Renderer> renderer = hotrack::Renderer::create(camera());
  hotrack::RgbdFrame clean;
  const hotrack::Status first = renderer->render(cases[0], &clean, nullptr);
  if (!first.ok()) {
    state.SkipWithError(first.toString().c_str());
    return;
  }
  hotrack::SensorNoiseOptions options;
  options.focal_length_px = camera().fx;
  options.color_sigma = state.range(0) ? 3.0 : 0.0;
  hotrack::RgbdFrame frame = clean;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    frame = clean;
    state.ResumeTiming();
    benchmark::DoNotOptimize(hotrack::applySensorNoise(options, seed++, &frame));
    benchmark::ClobberMemory();
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_RenderHandObject320x240)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SensorNoise320x240)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderHandObjectWithNoise320x240)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
