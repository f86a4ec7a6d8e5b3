// Gradient descent (the paper's, §6) against L-BFGS, each with the model metric and with fixed
// levers (optimizer.h), at 5, 10, 20 and 40 evaluations, minimising E_align on rendered
// hand-and-box frames (support/rendered_scene.h: 320×240, 450 mm) from perturbed starts (10 mm,
// 0.1 rad for hand and box, ±0.2 rad on every joint angle).
//
// Time: one minimize per benchmark iteration, cycling through 10 starts (2 frames × 5 seeds);
// the scenes are rendered and clustered once, outside the timed loop. Counters (computed once
// over all 10 starts, outside the timing): tip_mm, the mean fingertip keypoint error; object_mm,
// the box's translation error; E_ratio, final / start energy. A table after the run puts the
// errors beside the time, for accuracy per millisecond.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hotrack/energy.h"
#include "hotrack/optimizer.h"
#include "support/rendered_scene.h"

namespace {

using namespace hotrack;

struct Case {
  const internal::RenderedOptimScene* scene = nullptr;
  ScenePose start;
  EnergyInputs inputs;
  double start_tip_mm = 0, start_object_mm = 0;
};

struct Cases {
  std::vector<std::unique_ptr<internal::RenderedOptimScene>> scenes;
  std::vector<Case> cases;
  bool ok = false;
};

const Cases& cases() {
  static const Cases all = [] {
    Cases c;
    for (int variant = 0; variant < 2; ++variant) {
      auto scene = internal::makeRenderedOptimScene(variant);
      if (!scene.ok()) {
        std::fprintf(stderr, "scene: %s\n", scene.status().toString().c_str());
        return c;
      }
      c.scenes.push_back(std::move(scene).value());
    }
    for (const auto& scene : c.scenes) {
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        Case k;
        k.scene = scene.get();
        k.start = internal::perturbedStart(scene->truth, seed);
        k.inputs = scene->inputs(k.start);
        k.start_tip_mm =
            internal::meanFingertipError(scene->hand_model, k.start.hand, scene->truth.hand);
        k.start_object_mm = internal::objectTranslationError(k.start, scene->truth);
        c.cases.push_back(k);
      }
    }
    c.ok = true;
    return c;
  }();
  return all;
}

struct Row {
  double ms = 0, tip_mm = 0, object_mm = 0, start_tip_mm = 0, start_object_mm = 0;
  double e_ratio = 0, evaluations = 0;
};
std::map<std::string, Row>& table() {
  static std::map<std::string, Row> rows;
  return rows;
}

// The calling thread's CPU time, ms: steadier than wall time on a loaded machine (the table's
// column; the benchmark's own columns have both).
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * double(t.tv_sec) + 1e-6 * double(t.tv_nsec);
}

std::string rowName(OptimizerKind kind, ParameterScaling scaling, int iterations) {
  char name[64];
  std::snprintf(name, sizeof(name), "%-16s %-6s %3d", optimizerKindName(kind),
                parameterScalingName(scaling), iterations);
  return name;
}

void BM_Minimize(benchmark::State& state) {
  const OptimizerKind kind =
      state.range(0) == 0 ? OptimizerKind::kGradientDescent : OptimizerKind::kLbfgs;
  const ParameterScaling scaling =
      state.range(1) == 0 ? ParameterScaling::kModel : ParameterScaling::kLevers;
  const int iterations = int(state.range(2));
  const Cases& all = cases();
  if (!all.ok) {
    state.SkipWithError("the scenes could not be made");
    return;
  }
  OptimizerOptions options;
  options.kind = kind;
  options.scaling = scaling;
  options.iterations = iterations;
  auto energy = CombinedEnergy::create(EnergyKind::kAlign);
  auto optimizer = Optimizer::create(options);
  if (!energy.ok() || !optimizer.ok()) {
    state.SkipWithError("create failed");
    return;
  }

  // Accuracy over all starts, untimed.
  Row row;
  const double n = double(all.cases.size());
  for (const Case& c : all.cases) {
    ScenePose pose = c.start;
    OptimizerReport report;
    if (!(*optimizer)->minimize(**energy, c.inputs, &pose, &report).ok()) {
      state.SkipWithError("minimize failed");
      return;
    }
    row.tip_mm +=
        internal::meanFingertipError(c.scene->hand_model, pose.hand, c.scene->truth.hand) / n;
    row.object_mm += internal::objectTranslationError(pose, c.scene->truth) / n;
    row.start_tip_mm += c.start_tip_mm / n;
    row.start_object_mm += c.start_object_mm / n;
    row.e_ratio += report.final_energy / report.start_energy / n;
    row.evaluations += report.evaluations / n;
  }

  std::size_t next = 0;
  OptimizerReport report;
  const double t0 = threadCpuMs();
  for (auto _ : state) {
    const Case& c = all.cases[next];
    next = (next + 1) % all.cases.size();
    ScenePose pose = c.start;
    const Status s = (*optimizer)->minimize(**energy, c.inputs, &pose, &report);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(pose);
  }
  row.ms =
      (threadCpuMs() - t0) / double(std::max<benchmark::IterationCount>(state.iterations(), 1));
  table()[rowName(kind, scaling, iterations)] = row;  // the last (longest) run stays

  state.counters["tip_mm"] = row.tip_mm;
  state.counters["object_mm"] = row.object_mm;
  state.counters["E_ratio"] = row.e_ratio;
  state.counters["evaluations"] = row.evaluations;
}
BENCHMARK(BM_Minimize)
    ->ArgNames({"lbfgs", "levers", "iterations"})
    ->ArgsProduct({{0, 1}, {0, 1}, {5, 10, 20, 40}})
    ->Unit(benchmark::kMillisecond);

void printTable() {
  if (table().empty()) return;
  const Row& any = table().begin()->second;
  std::printf("\nE_align from %zu perturbed starts (start: fingertips %.1f mm, box %.1f mm)\n",
              cases().cases.size(), any.start_tip_mm, any.start_object_mm);
  std::printf("%-16s %-6s %3s %9s %8s %9s %8s %17s\n", "optimizer", "metric", "it", "cpu ms",
              "tip mm", "object mm", "E/E0", "tip mm gained/ms");
  for (const auto& [name, row] : table()) {
    std::printf("%s %9.3f %8.2f %9.2f %8.4f %17.1f\n", name.c_str(), row.ms, row.tip_mm,
                row.object_mm, row.e_ratio, (row.start_tip_mm - row.tip_mm) / row.ms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printTable();
  return 0;
}
