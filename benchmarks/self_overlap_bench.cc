// dataSelfOverlap's sum ∫ M² of one data mixture (energy/self_overlap.h): over all pairs (the
// former implementation, O(n²)) and over the neighbours of a uniform grid only, at about 600,
// 4700 and 12500 Gaussians. The mixtures are centred windows of one generated 640×480 Grasp1
// frame with a person and a table behind the hand (`hotrack synth benchmark --distractors
// person,table` at twice the default resolution), the whole depth image through the quadtree of
// §5 (no segmentation, no thinning), so they hold the hand, the object and the distractors: the
// sizes and σ (up to 10 mm at the back) of a real frame. (The input stage thins its mixtures to
// QuadtreeOptions::max_leaves, 3000 by default; 12500 is a frame with that cap lifted.) Counters:
// "gaussians" (the window's exact count) and, for the grid, "rel_diff" = |grid − all pairs| / all
// pairs (tests require <= 1e-6).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench_support.h"
#include "energy/posed_scene.h"
#include "energy/self_overlap.h"
#include "hotrack/data_mixture.h"
#include "hotrack/sequence.h"
#include "hotrack/synth.h"

namespace {

struct Frame {
  std::vector<float> depth_mm;
  hotrack::CameraIntrinsics camera;
  bool ok = false;
};

// Written once per process into a temporary sequence and read back, as a recording would be.
const Frame& frame640() {
  static const Frame f = [] {
    Frame out;
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("hotrack_self_overlap_bench_" + std::to_string(::getpid())))
                                .string();
    hotrack::BenchmarkOptions options;
    options.frames = 1;
    options.seed = 11;
    options.distractor_person = options.distractor_table = true;
    const double k = 640.0 / options.camera.width;
    options.camera.width = 640;
    options.camera.height = 480;
    options.camera.fx *= k, options.camera.fy *= k, options.camera.cx *= k, options.camera.cy *= k;
    hotrack::RgbdFrame frame;
    if (!hotrack::writeBenchmarkSequence(hotrack::BenchmarkSequence::kGrasp1, dir, options).ok())
      return out;
    auto source = hotrack::ImageSequenceSource::open(dir);
    if (!source.ok() || !(*source)->read(0, &frame).ok()) return out;
    const hotrack::RgbdFrameView view = frame.view();
    out.camera = (*source)->info().camera;
    out.depth_mm.resize(std::size_t(view.depth.width) * std::size_t(view.depth.height));
    for (std::size_t i = 0; i < out.depth_mm.size(); ++i)
      out.depth_mm[i] = float(view.depth.data[i] * view.depth_scale_mm);
    out.ok = true;
    std::filesystem::remove_all(dir);
    return out;
  }();
  return f;
}

// The mixture of the centred window holding `fraction` of the frame's width and height.
void windowMixture(const Frame& f, double fraction, hotrack::DataMixture* m) {
  const int w = f.camera.width, h = f.camera.height;
  const int ww = int(std::lround(fraction * w)), wh = int(std::lround(fraction * h));
  const hotrack::PixelRect roi{(w - ww) / 2, (h - wh) / 2, ww, wh};
  const hotrack::DepthMmView view{f.depth_mm.data(), w, h};
  hotrack::QuadtreeOptions quadtree;
  quadtree.max_leaves = 1000000;  // unthinned: the input stage caps mixtures at 3000 by default
  (void)hotrack::buildDataMixture(view, roi, f.camera, quadtree, nullptr, hotrack::kDataLabelHand,
                                  m);
}

// The window whose mixture comes nearest `target` Gaussians (bisection on its size), per target.
const hotrack::DataMixture& mixtureOf(int target) {
  static std::map<int, hotrack::DataMixture> cache;
  auto it = cache.find(target);
  if (it != cache.end()) return it->second;
  hotrack::DataMixture& m = cache[target];
  const Frame& f = frame640();
  if (!f.ok) return m;
  double lo = 0.0, hi = 1.0;
  for (int step = 0; step < 24; ++step) {
    const double mid = 0.5 * (lo + hi);
    windowMixture(f, mid, &m);
    (m.size() < target ? lo : hi) = mid;
  }
  windowMixture(f, hi, &m);
  return m;
}

void BM_SelfOverlap(benchmark::State& state, int target, bool grid) {
  const hotrack::DataMixture& m = mixtureOf(target);
  if (m.empty()) {
    state.SkipWithError("could not generate the 640x480 frame");
    return;
  }
  const hotrack::internal::GaussianArrays a = hotrack::internal::dataArrays(&m);
  double value = 0;
  for (auto _ : state) {
    value =
        grid ? hotrack::internal::selfOverlapGrid(a) : hotrack::internal::selfOverlapAllPairs(a);
    benchmark::DoNotOptimize(value);
  }
  state.counters["gaussians"] = m.size();
  if (grid) {
    const double all = hotrack::internal::selfOverlapAllPairs(a);
    state.counters["rel_diff"] = std::abs(value - all) / all;
  }
}

void registerAll() {
  for (const int n : {600, 4700, 12500}) {
    for (const bool grid : {false, true}) {
      const std::string name =
          std::string("self_overlap/") + (grid ? "grid/" : "all_pairs/") + std::to_string(n);
      benchmark::RegisterBenchmark(name.c_str(), BM_SelfOverlap, n, grid)
          ->Unit(benchmark::kMillisecond);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (!hotrack_bench::forceTargetFromEnvironment()) return 2;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("kernel_target", hotrack::internal::activeKernelTarget());
  registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
