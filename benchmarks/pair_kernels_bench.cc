// The pair kernels of E_a and E_s (energy/pair_kernels.h) against their floor, a plain
// vectorised exp over as many lanes (expSum). Goal: overlapRows with the gradient at most 3x
// expSum (the "pair-kernel-floor-ratio" line printed after the run, at 94 rows × 600 columns).
//  * rows 42 / 94: the object's and the hand's model Gaussians in a typical setup;
//  * columns 256 / 600 / 1024: data Gaussians of a small, typical and large region.
// items_per_second counts (row, column) pairs. HOTRACK_KERNEL_TARGET=AVX2 (or SSE4, …, a name
// of availableKernelTargets) forces a SIMD target; the one used is in the context as
// kernel_target.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench_support.h"
#include "energy/pair_kernels.h"

namespace {

using hotrack::internal::GaussianArrays;

// A mixture as owned arrays; the counts used here are multiples of 16, so no padding.
struct Mixture {
  std::vector<float> x, y, z, sigma2, weight, probability;
  std::vector<std::uint8_t> label;

  Mixture(int n, unsigned seed, bool data) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> box(-100.0f, 100.0f), sigma(2.0f, 20.0f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::uniform_int_distribution<int> data_label(2, 9), model_label(2, 8);
    for (int i = 0; i < n; ++i) {
      x.push_back(box(rng)), y.push_back(box(rng)), z.push_back(500.0f + box(rng));
      const float s = sigma(rng);
      sigma2.push_back(s * s), weight.push_back(1.0f), probability.push_back(unit(rng));
      label.push_back(static_cast<std::uint8_t>(data ? data_label(rng) : model_label(rng)));
    }
  }

  GaussianArrays arrays() const {
    GaussianArrays a;
    a.x = x.data(), a.y = y.data(), a.z = z.data(), a.sigma2 = sigma2.data();
    a.weight = weight.data(), a.label = label.data(), a.probability = probability.data();
    a.count = a.padded = static_cast<int>(x.size());
    return a;
  }
};

enum class Kernel { kOverlapValue, kOverlapGrad, kSemanticGrad, kExpSum };

void runKernel(benchmark::State& state, Kernel kernel) {
  const int rows = static_cast<int>(state.range(0)), cols = static_cast<int>(state.range(1));
  const Mixture model(rows, 1, false), data(cols, 2, true);
  const GaussianArrays r = model.arrays(), c = data.arrays();
  std::vector<double> value(rows), grad(3 * rows);
  // exp arguments of the spread the overlap kernel sees (−d²/2s for far and near pairs).
  std::vector<float> args(static_cast<std::size_t>(rows) * cols);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> arg(-60.0f, 0.0f);
  for (float& a : args) a = arg(rng);
  for (auto _ : state) {
    switch (kernel) {
      case Kernel::kOverlapValue:
        hotrack::internal::overlapRows(r, c, value.data(), nullptr);
        break;
      case Kernel::kOverlapGrad:
        hotrack::internal::overlapRows(r, c, value.data(), grad.data());
        break;
      case Kernel::kSemanticGrad:
        hotrack::internal::semanticRows(r, model.label.data(), c, 300.0f, value.data(),
                                        grad.data());
        break;
      case Kernel::kExpSum:
        value[0] = hotrack::internal::expSum(args.data(), static_cast<int>(args.size()));
        break;
    }
    benchmark::DoNotOptimize(value.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * rows * cols);
}

void BM_OverlapRowsValue(benchmark::State& s) { runKernel(s, Kernel::kOverlapValue); }
void BM_OverlapRowsGrad(benchmark::State& s) { runKernel(s, Kernel::kOverlapGrad); }
void BM_SemanticRowsGrad(benchmark::State& s) { runKernel(s, Kernel::kSemanticGrad); }
void BM_ExpSum(benchmark::State& s) { runKernel(s, Kernel::kExpSum); }

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"rows", "cols"})->Unit(benchmark::kMicrosecond);
  for (const int rows : {42, 94})
    for (const int cols : {256, 600, 1024}) b->Args({rows, cols});
}
BENCHMARK(BM_OverlapRowsValue)->Apply(sizes);
BENCHMARK(BM_OverlapRowsGrad)->Apply(sizes);
BENCHMARK(BM_SemanticRowsGrad)->Apply(sizes);
BENCHMARK(BM_ExpSum)->Apply(sizes);

// Prints overlapRows-with-gradient time / expSum time at 94×600, if both ran.
void printRatio(const char* label, const std::map<std::string, double>& times) {
  const auto grad = times.find("BM_OverlapRowsGrad/rows:94/cols:600");
  const auto floor = times.find("BM_ExpSum/rows:94/cols:600");
  if (grad != times.end() && floor != times.end()) {
    std::printf("%s 94x600: %.2f\n", label, grad->second / floor->second);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (!hotrack_bench::forceTargetFromEnvironment()) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("kernel_target", hotrack::internal::activeKernelTarget());
  hotrack_bench::CapturingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  printRatio("pair-kernel-floor-ratio", reporter.real_ns);
  // The same from CPU time: steadier than wall time when other processes share the cores.
  printRatio("pair-kernel-floor-ratio-cpu", reporter.cpu_ns);
  return 0;
}
