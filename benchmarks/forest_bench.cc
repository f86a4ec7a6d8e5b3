// Forest inference (forest/forest_inference.h, issue 8 item 4) on the foreground pixels of one
// rendered hand image (TrainingImageGenerator, default camera 320×240, image 8 of seed 1):
//  * scalar_reference  classifyPixel, one pixel at a time;
//  * simd_1_thread     ForestEvaluator::classify (the dispatched SIMD target) on this thread;
//  * simd_2_threads    ForestRunner with two threads (this one and its worker);
//  * gather_floor      gatherFloor: the traversal's gathers alone (6 node fields and 2 depths per
//                      step of N lanes) over the very visits of this image, no arithmetic and no
//                      dependencies — what the memory system allows.
// Forests: "random", 3 trees of depth 20 grown with random splits on images 0–7 (see
// support/inference_random_forest.h: paths as long and varied as a trained forest's), and
// "hand_arm", the shipped models/forest/hand_arm.htf when it exists (or the file named by
// HOTRACK_FOREST_MODEL), and "parts_front_turned", the shipped parts_front.htf (or
// HOTRACK_PARTS_MODEL) on every foreground pixel, its offsets turned by the image's forearm frame
// (from its labels) when it is a forearm-frame forest ("parts_front" otherwise).
// Counters: ns_per_visit (wall time / node visits, visits counted as classifyPixel counts them:
// each node of each tree's path, the leaf included), visits_per_pixel, ns_per_pixel. Goal:
// ns_per_visit <= 6. Printed after the run: "forest-floor-ratio <forest>" = simd_1_thread time /
// gather_floor time. HOTRACK_KERNEL_TARGET=AVX2 (or SSE4, …) forces a SIMD target; the one used
// is in the context as kernel_target.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.h"
#include "energy/pair_kernels.h"
#include "forest/forest_frame.h"
#include "forest/forest_inference.h"
#include "forest/forest_io.h"
#include "support/inference_random_forest.h"

namespace {

using namespace hotrack;
using namespace hotrack::internal;

constexpr int kGrowImages = 8;  // images 0–7 grow the random forest
constexpr int kBenchImage = 8;  // image 8 is classified

struct Case {
  std::string name;
  Forest forest;
  ForestEvaluator evaluator;
  ForestDepth depth;        // the setup's, with the frame this case reads in
  std::int64_t visits = 0;  // per classification of all pixels
  // The visits, for the floor: global node, probe pixels (row-major, clamped into the image).
  std::vector<std::int32_t> visit_node, visit_a, visit_b;
};

struct Setup {
  std::vector<float> mm;
  ForestDepth depth;
  std::vector<std::int32_t> xs, ys;
  ProbeFrame forearm;  // of the classified image, from its labels
  std::vector<std::unique_ptr<Case>> cases;
};

int clampedIndex(const ForestDepth& d, int x, int y) {
  x = std::min(std::max(x, 0), d.width - 1);
  y = std::min(std::max(y, 0), d.height - 1);
  return y * d.width + x;
}

// Counts the visits and records them (tree by tree, path by path).
void recordVisits(const Setup& s, Case& c) {
  std::vector<float> probs(std::size_t(c.forest.classes()));
  const ForestDepth& depth = c.depth;
  c.visits = 0;
  for (std::size_t i = 0; i < s.xs.size(); ++i)
    c.visits += classifyPixel(c.forest, depth, s.xs[i], s.ys[i], probs.data());
  for (std::size_t t = 0; t < c.forest.trees.size(); ++t) {
    const DecisionTree& tree = c.forest.trees[t];
    const int base = c.evaluator.nodeBase(int(t));
    for (std::size_t i = 0; i < s.xs.size(); ++i) {
      const int x = s.xs[i], y = s.ys[i];
      const float d = depth.mm[std::size_t(y) * depth.width + x];
      const ProbeScales k = probeScales(depth.fx, depth.fy, d, depth.frame);
      int node = 0;
      for (;;) {
        const std::size_t n = std::size_t(node);
        c.visit_node.push_back(base + node);
        c.visit_a.push_back(clampedIndex(depth, probeX(x, k, tree.ux[n], tree.uy[n]),
                                         probeY(y, k, tree.ux[n], tree.uy[n])));
        c.visit_b.push_back(clampedIndex(depth, probeX(x, k, tree.vx[n], tree.vy[n]),
                                         probeY(y, k, tree.vx[n], tree.vy[n])));
        if (tree.child[n] < 0) break;
        node = tree.child[n] + (splitFeature(tree, node, depth, x, y, d) >= tree.threshold[n]);
      }
    }
  }
}

bool addCase(Setup& s, const std::string& name, Forest forest, ProbeFrame frame = {}) {
  auto c = std::make_unique<Case>();
  c->name = name;
  c->forest = std::move(forest);
  c->depth = s.depth;
  c->depth.frame = frame;
  auto e = ForestEvaluator::create(c->forest);
  if (!e.ok()) {
    std::fprintf(stderr, "forest %s: %s\n", name.c_str(), e.status().toString().c_str());
    return false;
  }
  c->evaluator = std::move(*e);
  recordVisits(s, *c);
  s.cases.push_back(std::move(c));
  return true;
}

std::string modelPath(const char* env_name, const char* file) {
  const char* env = std::getenv(env_name);
  if (env != nullptr && *env != '\0') return env;
  return (std::filesystem::path(__FILE__).parent_path().parent_path() / "models" / "forest" / file)
      .string();
}

bool makeSetup(Setup& s) {
  TrainingSetOptions options;  // default camera 320×240, seed 1
  options.count = kBenchImage + 1;
  auto generator = TrainingImageGenerator::create(options);
  if (!generator.ok()) {
    std::fprintf(stderr, "%s\n", generator.status().toString().c_str());
    return false;
  }
  std::vector<std::vector<float>> grow_mm(kGrowImages);
  std::vector<ForestDepth> grow_depth;
  std::vector<ForestSample> samples;
  std::mt19937 rng(1);
  TrainingImage image;
  for (int i = 0; i <= kBenchImage; ++i) {
    const Status status = generator->generate(i, &image);
    if (!status.ok()) {
      std::fprintf(stderr, "image %d: %s\n", i, status.toString().c_str());
      return false;
    }
    if (i == kBenchImage) {
      s.depth = foregroundDepth(image, options.camera, &s.mm);
      ForearmCentroids centroids;
      for (int k = 0; k < image.frame.width() * image.frame.height(); ++k) {
        const int label = image.labels[std::size_t(k)];
        const int x = k % image.frame.width(), y = k / image.frame.width();
        if (s.mm[std::size_t(k)] <= 0) continue;
        if (label == int(PartLabel::kArm)) centroids.addArm(x, y, 1.0);
        if (label >= int(PartLabel::kPalm) && label < int(PartLabel::kObject))
          centroids.addHand(x, y, 1.0);
      }
      if (const auto frame = centroids.frame()) s.forearm = *frame;
      break;
    }
    grow_depth.push_back(foregroundDepth(image, options.camera, &grow_mm[std::size_t(i)]));
    // 2000 random foreground pixels per image, as the training takes.
    std::vector<int> fg;
    for (int k = 0; k < image.frame.width() * image.frame.height(); ++k)
      if (grow_mm[std::size_t(i)][std::size_t(k)] > 0) fg.push_back(k);
    std::shuffle(fg.begin(), fg.end(), rng);
    if (fg.size() > 2000) fg.resize(2000);
    for (const int k : fg) {
      samples.push_back({i, k % image.frame.width(), k / image.frame.width(),
                         layerClass(ForestLayer::kHandArm, image.labels[std::size_t(k)])});
    }
  }
  for (int k = 0; k < s.depth.width * s.depth.height; ++k) {
    if (s.mm[std::size_t(k)] > 0)
      s.xs.push_back(k % s.depth.width), s.ys.push_back(k / s.depth.width);
  }
  RandomForestOptions grow;
  grow.trees = 3;
  grow.max_depth = 20;
  grow.seed = 1;
  if (!addCase(s, "random", growRandomForest(grow_depth, samples, grow))) return false;
  // The shipped hand_arm forest, and the front part forest on every foreground pixel, its
  // offsets turned by the image's forearm frame when it is a forearm-frame forest (the turned
  // traversal's extra arithmetic).
  for (const auto& [env, file] : {std::pair{"HOTRACK_FOREST_MODEL", "hand_arm.htf"},
                                  std::pair{"HOTRACK_PARTS_MODEL", "parts_front.htf"}}) {
    const std::string path = modelPath(env, file);
    if (!std::filesystem::exists(path)) continue;
    auto forest = loadForest(path);
    if (!forest.ok()) {
      std::fprintf(stderr, "%s\n", forest.status().toString().c_str());
      return false;
    }
    std::string name = std::filesystem::path(file).stem().string();
    if (forest->forearm_frame) name += "_turned";
    const ProbeFrame frame = forest->forearm_frame ? s.forearm : ProbeFrame();
    if (!addCase(s, name, std::move(*forest), frame)) return false;
  }
  return true;
}

Setup& setup() {
  static Setup s;
  return s;
}

enum class Method { kScalar, kSimd, kSimdTwoThreads, kFloor };

void runForest(benchmark::State& state, const Case* c, Method method) {
  const Setup& s = setup();
  const int count = static_cast<int>(s.xs.size());
  std::vector<float> probs(std::size_t(count) * std::size_t(c->forest.classes()));
  ForestInferenceOptions options;
  options.threads = method == Method::kSimdTwoThreads ? 2 : 1;
  auto runner = ForestRunner::create(options);
  // The first call starts the worker: not timed.
  runner.value()->classify(c->evaluator, c->depth, s.xs.data(), s.ys.data(), count, probs.data());
  std::int64_t visits = 0, checksum = 0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    switch (method) {
      case Method::kScalar:
        for (int i = 0; i < count; ++i) {
          visits += classifyPixel(c->forest, c->depth, s.xs[std::size_t(i)], s.ys[std::size_t(i)],
                                  probs.data() + std::size_t(i) * c->forest.classes());
        }
        break;
      case Method::kSimd:
      case Method::kSimdTwoThreads:
        visits += runner.value()->classify(c->evaluator, c->depth, s.xs.data(), s.ys.data(), count,
                                           probs.data());
        break;
      case Method::kFloor:
        checksum += gatherFloor(c->evaluator, c->depth, c->visit_node.data(), c->visit_a.data(),
                                c->visit_b.data(), std::int64_t(c->visit_node.size()));
        visits += std::int64_t(c->visit_node.size());
        break;
    }
    benchmark::DoNotOptimize(probs.data());
    benchmark::DoNotOptimize(checksum);
    benchmark::ClobberMemory();
  }
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
  const double n = static_cast<double>(state.iterations());
  if (method != Method::kFloor && visits != std::int64_t(n) * c->visits) {
    state.SkipWithError("visits differ from classifyPixel's count");
    return;
  }
  state.counters["ns_per_visit"] = ns / static_cast<double>(visits > 0 ? visits : 1);
  state.counters["visits_per_pixel"] = double(c->visits) / count;
  state.counters["ns_per_pixel"] = ns / (n * count);
  state.counters["pixels"] = count;
  state.SetItemsProcessed(state.iterations() * count);
}

std::string benchName(const Case& c, const char* method) {
  return "forest/" + c.name + "/" + method;
}

}  // namespace

int main(int argc, char** argv) {
  if (!hotrack_bench::forceTargetFromEnvironment()) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (!makeSetup(setup())) return 1;
  const struct {
    const char* name;
    Method method;
  } methods[] = {{"scalar_reference", Method::kScalar},
                 {"simd_1_thread", Method::kSimd},
                 {"simd_2_threads", Method::kSimdTwoThreads},
                 {"gather_floor", Method::kFloor}};
  for (const auto& c : setup().cases) {
    for (const auto& m : methods) {
      benchmark::RegisterBenchmark(benchName(*c, m.name).c_str(), runForest, c.get(), m.method)
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  }
  benchmark::AddCustomContext("kernel_target", activeForestTarget());
  benchmark::AddCustomContext("lanes", std::to_string(forestLanes()));
  hotrack_bench::CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  for (const auto& c : setup().cases) {
    // The floor ratio from wall time and, steadier when other processes share the cores, from
    // CPU time (both benchmarks run on this thread alone).
    for (const auto* times : {&reporter.real_ns, &reporter.cpu_ns}) {
      const auto simd = times->find(benchName(*c, "simd_1_thread"));
      const auto floor = times->find(benchName(*c, "gather_floor"));
      if (simd != times->end() && floor != times->end()) {
        std::printf("forest-floor-ratio%s %s: %.2f (simd_1_thread / gather_floor)\n",
                    times == &reporter.cpu_ns ? "-cpu" : "", c->name.c_str(),
                    simd->second / floor->second);
      }
    }
    std::printf("forest-ns-per-visit %s (%lld visits, %.1f per pixel):", c->name.c_str(),
                static_cast<long long>(c->visits), double(c->visits) / setup().xs.size());
    for (const char* m : {"scalar_reference", "simd_1_thread", "simd_2_threads", "gather_floor"}) {
      const auto it = reporter.real_ns.find(benchName(*c, m));
      if (it != reporter.real_ns.end()) std::printf(" %s %.2f", m, it->second / c->visits);
    }
    std::printf(" (goal <= 6)\n");
  }
  return 0;
}
