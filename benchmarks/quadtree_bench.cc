// The quadtree data mixture (§5) of a 320×240 frame. Goal: at most 0.25 ms on one core.
//  * Scene: the synthetic hand holding a ball (the hand's and the object's mixture, inside the
//    region of interest the segmentation found) — the tracker's case.
//  * FullFrame: every pixel valid on a smooth surface — the most leaves of size 8.
//  * FullFrameNoisy: every pixel valid with depth noise and a depth edge every 20 px — many
//    small leaves, the worst case for the emitting code.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "../tests/segmentation/synthetic_scene.h"
#include "hotrack/data_mixture.h"
#include "hotrack/input_pipeline.h"

namespace {

constexpr int kW = 320, kH = 240;

void BM_QuadtreeScene320x240(benchmark::State& state) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(kW, kH);
  hotrack::InputOptions options;
  hotrack::HsvRange blue;
  blue.h_low = 100, blue.h_high = 125, blue.s_low = 120, blue.v_low = 50;
  options.object.colors = {blue};
  hotrack::InputPipeline pipeline;
  if (!pipeline.segment(scene.view(), scene.camera, options).ok()) state.SkipWithError("segment");
  for (auto _ : state) {
    const hotrack::Status s = pipeline.buildMixtures();
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
  state.counters["hand_gaussians"] = pipeline.handMixture().size();
  state.counters["object_gaussians"] = pipeline.objectMixture().size();
  state.counters["pixels"] =
      pipeline.segmented().handPixelCount() + pipeline.segmented().objectPixelCount();
}
BENCHMARK(BM_QuadtreeScene320x240)->Unit(benchmark::kMicrosecond);

void fullFrame(benchmark::State& state, bool noisy) {
  hotrack::CameraIntrinsics cam;
  cam.width = kW, cam.height = kH, cam.fx = cam.fy = 285, cam.cx = 159.5, cam.cy = 119.5;
  std::vector<float> depth(std::size_t(kW) * kH);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, noisy ? 8.0f : 0.0f);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      float z = 500.0f + 0.3f * x + 0.2f * y + 20.0f * std::sin(0.05f * x);
      if (noisy) z += noise(rng) + ((x / 20 + y / 20) % 2 ? 60.0f : 0.0f);
      depth[std::size_t(y) * kW + x] = z;
    }
  const hotrack::DepthMmView view{depth.data(), kW, kH};
  hotrack::DataMixture mixture;
  for (auto _ : state) {
    const hotrack::Status s = hotrack::buildDataMixture(view, {0, 0, kW, kH}, cam, {}, nullptr,
                                                        hotrack::kDataLabelHand, &mixture);
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
  state.counters["gaussians"] = mixture.size();
}
void BM_QuadtreeFullFrame320x240(benchmark::State& state) { fullFrame(state, false); }
void BM_QuadtreeFullFrameNoisy320x240(benchmark::State& state) { fullFrame(state, true); }
BENCHMARK(BM_QuadtreeFullFrame320x240)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QuadtreeFullFrameNoisy320x240)->Unit(benchmark::kMicrosecond);

void BM_InputPipelineProcess320x240(benchmark::State& state) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(kW, kH);
  hotrack::InputOptions options;
  hotrack::HsvRange blue;
  blue.h_low = 100, blue.h_high = 125, blue.s_low = 120, blue.v_low = 50;
  options.object.colors = {blue};
  hotrack::InputPipeline pipeline;
  for (auto _ : state) {
    const hotrack::Status s = pipeline.process(scene.view(), scene.camera, options);
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_InputPipelineProcess320x240)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
