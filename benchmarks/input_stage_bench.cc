// The input stage of one 320×240 frame (issue 18's cost goal: finding the hand, layer one and
// layer two together at most 1.5 ms on one core): a generated Grasp1 frame with a person behind
// the hand and things on the table (`hotrack synth benchmark --distractors person,table`).
// Reported: the depth cut and colour segmentation alone, with hand finding from the frame alone
// and with the tracker's hint, and the whole stage with the shipped forests on one thread.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "hotrack/forest_classifier.h"
#include "hotrack/input_pipeline.h"
#include "hotrack/sequence.h"
#include "hotrack/synth.h"
#include "hotrack/tracker.h"

namespace {

struct Frame {
  hotrack::RgbdFrame frame;
  hotrack::SequenceInfo info;
  bool ok = false;
};

// Written once per process into a temporary sequence and read back, as a recording would be.
const Frame& distractorFrame() {
  static Frame f = [] {
    Frame out;
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("hotrack_input_bench_" + std::to_string(::getpid())))
                                .string();
    hotrack::BenchmarkOptions options;
    options.frames = 1;
    options.seed = 11;
    options.distractor_person = options.distractor_table = true;
    if (!hotrack::writeBenchmarkSequence(hotrack::BenchmarkSequence::kGrasp1, dir, options).ok())
      return out;
    auto source = hotrack::ImageSequenceSource::open(dir);
    if (!source.ok() || !(*source)->read(0, &out.frame).ok()) return out;
    out.info = (*source)->info();
    out.ok = true;
    std::filesystem::remove_all(dir);
    return out;
  }();
  return f;
}

enum class Finding { kOff, kFrameAlone, kHint };

void segment(benchmark::State& state, Finding finding) {
  const Frame& f = distractorFrame();
  if (!f.ok) {
    state.SkipWithError("could not write the distractor frame");
    return;
  }
  hotrack::InputOptions options = hotrack::TrackerOptions::forSequence(f.info).input;
  options.hand_region.enabled = finding != Finding::kOff;
  hotrack::InputPipeline pipeline;
  hotrack::HandRegionHint hint;
  hint.scale = f.info.hand_scale;
  if (finding == Finding::kHint) {  // the centre the frame alone gives, as the last frame's
    if (!pipeline.segment(f.frame.view(), f.info.camera, options, hint).ok() ||
        !pipeline.handRegion().found) {
      state.SkipWithError("no hand found for the hint");
      return;
    }
    hint.has_centre = true;
    hint.centre_mm = pipeline.handRegion().centre_mm;
  }
  for (auto _ : state) {
    const hotrack::Status s = pipeline.segment(f.frame.view(), f.info.camera, options, hint);
    benchmark::DoNotOptimize(s);
  }
  state.counters["hand_pixels"] = pipeline.handRegion().hand_pixels;
  state.counters["components"] = pipeline.handRegion().components;
}

void BM_SegmentNoHandFinding(benchmark::State& state) { segment(state, Finding::kOff); }
void BM_SegmentFindFromFrameAlone(benchmark::State& state) {
  segment(state, Finding::kFrameAlone);
}
void BM_SegmentFindWithHint(benchmark::State& state) { segment(state, Finding::kHint); }
BENCHMARK(BM_SegmentNoHandFinding)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SegmentFindFromFrameAlone)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SegmentFindWithHint)->Unit(benchmark::kMicrosecond);

// Segment with the hint, then both forest layers over the hand found, on one thread, as in
// the tracker's steady state.
void BM_InputStageWithForestsOneThread(benchmark::State& state) {
  const Frame& f = distractorFrame();
  hotrack::ForestClassifierOptions forest_options;
  forest_options.threads = 1;
  auto forest = hotrack::ForestClassifier::load(forest_options);
  if (!f.ok || !forest.ok()) {
    state.SkipWithError(f.ok ? forest.status().toString().c_str() : "no distractor frame");
    return;
  }
  const hotrack::InputOptions options = hotrack::TrackerOptions::forSequence(f.info).input;
  hotrack::InputPipeline pipeline;
  hotrack::HandRegionHint hint;
  hint.scale = f.info.hand_scale;
  if (!pipeline.segment(f.frame.view(), f.info.camera, options, hint).ok()) {
    state.SkipWithError("segment failed");
    return;
  }
  hint.has_centre = pipeline.handRegion().found;
  hint.centre_mm = pipeline.handRegion().centre_mm;
  hotrack::PartHistograms histograms;
  for (auto _ : state) {
    hotrack::Status s = pipeline.segment(f.frame.view(), f.info.camera, options, hint);
    hotrack::PartClassifierInput in;
    in.frame = f.frame.view();
    in.hand_depth = hotrack::DepthMmView{pipeline.segmented().handDepthMm(), f.info.camera.width,
                                         f.info.camera.height};
    in.object_mask = pipeline.segmented().objectMask();
    in.roi = pipeline.segmented().roi();  // as the tracker gives it
    in.camera = f.info.camera;
    // While tracking, one part forest runs (the viewpoint of the last rotation), not four.
    in.previous_hand_rotation = Eigen::Matrix3d::Identity();
    s = (*forest)->classify(in, &histograms);
    benchmark::DoNotOptimize(s);
  }
  state.counters["classified_pixels"] = double((*forest)->lastPixels());
}
BENCHMARK(BM_InputStageWithForestsOneThread)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
