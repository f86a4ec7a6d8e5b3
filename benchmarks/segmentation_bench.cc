// Depth range cut, region of interest and colour segmentation of the object (§3) on a 320×240
// synthetic frame (hand holding a ball, background beyond the far cut), and the colour picker.
#include <benchmark/benchmark.h>

#include "../tests/segmentation/synthetic_scene.h"
#include "hotrack/segmentation.h"

namespace {

constexpr int kW = 320, kH = 240;

hotrack::ObjectSegmentationOptions blueBall(bool morphology) {
  hotrack::ObjectSegmentationOptions o;
  hotrack::HsvRange blue;
  blue.h_low = 100, blue.h_high = 125, blue.s_low = 120, blue.v_low = 50;
  o.colors = {blue};
  if (!morphology) o.open_radius_px = o.close_radius_px = 0;
  return o;
}

void run(benchmark::State& state, const hotrack::ObjectSegmentationOptions& object, bool noisy) {
  hotrack_test::SyntheticScene scene = hotrack_test::makeScene(kW, kH);
  if (noisy) hotrack_test::addNoise(&scene, 10.0, 0.02, 0.01);
  hotrack::SegmentedFrame seg;
  for (auto _ : state) {
    const hotrack::Status s = seg.compute(scene.view(), {}, object);
    benchmark::DoNotOptimize(s);
    benchmark::ClobberMemory();
  }
  state.counters["roi_pixels"] = seg.roi().area();
  state.counters["object_pixels"] = seg.objectPixelCount();
  state.counters["iou"] = hotrack_test::iou(seg.objectMask(), scene.object_mask);
}

void BM_DepthRangeOnly320x240(benchmark::State& state) { run(state, {}, false); }
void BM_Segment320x240(benchmark::State& state) { run(state, blueBall(true), false); }
void BM_SegmentNoisy320x240(benchmark::State& state) { run(state, blueBall(true), true); }
void BM_SegmentNoMorphology320x240(benchmark::State& state) { run(state, blueBall(false), false); }
BENCHMARK(BM_DepthRangeOnly320x240)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Segment320x240)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SegmentNoisy320x240)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SegmentNoMorphology320x240)->Unit(benchmark::kMicrosecond);

void BM_PickHsvRange20x20(benchmark::State& state) {
  const hotrack_test::SyntheticScene scene = hotrack_test::makeScene(kW, kH);
  for (auto _ : state) {
    auto r = hotrack::pickHsvRange(scene.view().color, {160, 125, 20, 20});
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_PickHsvRange20x20)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
